      <!-- What a simulator reads per particle (vtkLeavenMeshAlgorithm), shared by the samplers.
           Default equal to leaven::ParticleVolumeOptions. -->
      <DoubleVectorProperty name="RestDensity"
                            command="SetRestDensity"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" max="20000" />
        <Documentation>
          Rest density rho_0 of the material the particles stand for (mass per volume in the
          output's units, for instance 1000 for water in kg and m). Every particle has a Volume
          (the volume it stands for); with a rest density it also gets a Mass, rho_0 times its
          Volume. 0 (the default): no rest density given, no Mass.
        </Documentation>
      </DoubleVectorProperty>
