<!-- Where the volume samplers' particles may go (vtkLeavenVolumeAlgorithm), shared by both; pasted in by Plugin/CMakeLists.txt. -->
      <DoubleVectorProperty name="SurfaceClearance"
                            command="SetSurfaceClearance"
                            number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="0" max="3" />
        <Documentation>
          Minimum distance of a particle centre from the surface (and from the obstacles), in
          units of r. 1: no particle sphere pokes through the surface (touching is allowed).
          0: a particle is kept when its centre is inside.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="Invert"
                         command="SetInvert"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Fill the space between the mesh and its bounding box grown by Box Padding times r instead
          of the inside of the mesh (for instance fluid around an object). The clearance then
          also applies to the box's walls.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="BoxPadding"
                            command="SetBoxPadding"
                            number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="0" max="50" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Invert" value="1" />
        </Hints>
        <Documentation>
          With Invert: how far the box reaches beyond the mesh's bounding box on each side, in
          units of r.
        </Documentation>
      </DoubleVectorProperty>
