# The Leaven ParaView plugin: client-server wrapping of Leaven::Filters (built
# at the top level) plus the server-manager XML of its filters. The plugin's
# description is the top-level paraview.plugin (Plugin/paraview.plugin is a
# link to it; the top-level CMakeLists.txt says why).
#
# Shared XML blocks: every Leaven filter takes a mesh and prepares it the same
# way, so the properties of vtkLeavenAlgorithm are written once, in
# MeshPreparationProperties.xml, and pasted into each filter's XML where it says
# @LEAVEN_MESH_PREPARATION_PROPERTIES@; the samplers' particle properties of
# vtkLeavenMeshAlgorithm (RestDensity) likewise, in ParticleProperties.xml at
# @LEAVEN_PARTICLE_PROPERTIES@.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/MeshPreparationProperties.xml" LEAVEN_MESH_PREPARATION_PROPERTIES)
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/ParticleProperties.xml" LEAVEN_PARTICLE_PROPERTIES)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/MeshPreparationProperties.xml"
  "${CMAKE_CURRENT_SOURCE_DIR}/ParticleProperties.xml")

set(leaven_filter_xmls
  SamplingQuality
  SignedDistanceField
  SurfaceSampler
  VolumeBlueNoiseSampler
  VolumeGridSampler)

set(leaven_server_manager_xml)
foreach (xml IN LISTS leaven_filter_xmls)
  configure_file("${xml}.xml.in" "${CMAKE_CURRENT_BINARY_DIR}/${xml}.xml" @ONLY)
  list(APPEND leaven_server_manager_xml "${CMAKE_CURRENT_BINARY_DIR}/${xml}.xml")
endforeach ()

paraview_add_plugin(Leaven
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES Leaven::Filters
  SERVER_MANAGER_XML ${leaven_server_manager_xml}
  XML_DOCUMENTATION OFF)
