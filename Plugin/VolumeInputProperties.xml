<!-- The volume samplers' inputs (the mesh and the obstacles) and Radius, shared by both; pasted in by Plugin/CMakeLists.txt. -->
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet" />
        </DataTypeDomain>
        <Documentation>
          The closed surface to fill: polygonal data, or any dataset whose outer surface is used.
        </Documentation>
      </InputProperty>

      <InputProperty name="Obstacles"
                     port_index="1"
                     command="AddInputConnection"
                     clean_command="RemoveAllObstacles"
                     multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet" />
        </DataTypeDomain>
        <!-- No <Optional/> hint, although the port is optional (the filter runs
             without obstacles): ParaView's GUI shows no widget for input ports
             on the Properties panel, and asks for every input in its input
             dialog (pqChangeInputDialog) when a filter is created only if the
             filter has more than one port without that hint. So Apply on the
             mesh opens the dialog, where obstacles can be picked or left out;
             Change Input... changes them later. -->
        <Documentation>
          Optional closed meshes (for instance a rigid body) in the same coordinates as the
          input: no particle lies inside one or closer to it than Surface Clearance times r.
          In the GUI, the input dialog that opens when the filter is created asks for them
          (select none for no obstacle); Change Input... (right-click in the Pipeline
          Browser) changes them later.
        </Documentation>
      </InputProperty>

      <DoubleVectorProperty name="Radius"
                            command="SetRadius"
                            number_of_elements="1"
                            default_values="0">
        <!-- 0.02 of the prepared mesh's longest side once the input's bounds are
             known, else 0 (automatic): Plugin/ServerManager/vtkSMLeavenLengthDomain. -->
        <LeavenLengthDomain name="bounds" scale_factor="0.02">
          <RequiredProperties>
            <Property name="Input" function="Input" />
            <Property name="NormalizeMesh" function="NormalizeMesh" />
            <Property name="Scale" function="Scale" />
          </RequiredProperties>
        </LeavenLengthDomain>
        <Documentation>
          Particle radius r, in the input's units: 0.02 times the longest side of the input's
          bounding box by default (0 also means that). With Normalize Mesh on, a fraction of the
          normalised box's longest side instead (0.02 is the paper's Table 1 setting). No two
          particle centres are closer than 2r (the output's Spacing), so the particle spheres
          never overlap. The number of particles grows as 1/r^3.
        </Documentation>
      </DoubleVectorProperty>
