      <!-- Mesh preparation (vtkLeavenAlgorithm), shared by every Leaven filter.
           Defaults equal leaven::PreparationOptions / the filter's core options. -->
      <IntVectorProperty name="NormalizeMesh"
                         command="SetNormalizeMesh"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          The paper's workflow: centre the mesh's bounding box at the origin and scale it
          uniformly so that its longest side is 1 before anything else. Lengths such as a
          minimum distance or a radius are then fractions of that side, whatever the units of
          the input (the paper's Table 1 uses 0.02). When you turn this on, set those lengths
          again as fractions: the default value was computed in the input's units. Off (the
          default): lengths are in the input's units (times Scale).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Scale"
                            command="SetScale"
                            number_of_elements="3"
                            default_values="1 1 1">
        <DoubleRangeDomain name="range" min="0.000001 0.000001 0.000001" />
        <Documentation>
          Per-axis scale factors applied after normalisation, so that for instance a mesh
          can be sampled as if stretched along one axis. Every factor must be positive.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OutputFrame"
                         command="SetOutputFrame"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Prepared" />
          <Entry value="1" text="Input Units" />
        </EnumerationDomain>
        <Documentation>
          Where the output is expressed. Input Units (the default): mapped back onto the input
          mesh's coordinates, so the output overlays the input, with radii and distances
          scaled accordingly (when Scale is uniform). Prepared: the normalised and scaled frame
          the filter's lengths refer to.
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Mesh Preparation (Normalize Mesh: lengths relative to the longest side)">
        <Property name="NormalizeMesh" />
        <Property name="Scale" />
        <Property name="OutputFrame" />
      </PropertyGroup>
