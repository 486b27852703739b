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
# @LEAVEN_PARTICLE_PROPERTIES@; the two volume samplers' inputs and Radius
# (VolumeInputProperties.xml) and their domain properties of
# vtkLeavenVolumeAlgorithm (VolumeDomainProperties.xml).
set(leaven_shared_xmls
  MeshPreparationProperties:LEAVEN_MESH_PREPARATION_PROPERTIES
  ParticleProperties:LEAVEN_PARTICLE_PROPERTIES
  VolumeInputProperties:LEAVEN_VOLUME_INPUT_PROPERTIES
  VolumeDomainProperties:LEAVEN_VOLUME_DOMAIN_PROPERTIES)
foreach (shared IN LISTS leaven_shared_xmls)
  string(REPLACE ":" ";" shared "${shared}")
  list(GET shared 0 shared_file)
  list(GET shared 1 shared_variable)
  file(READ "${CMAKE_CURRENT_SOURCE_DIR}/${shared_file}.xml" "${shared_variable}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${shared_file}.xml")
endforeach ()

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

# Leaven::ServerManager (ServerManager/, built at the top level) holds the
# classes the XML names besides the filters (the length domain);
# paraview_add_plugin wraps it, with Leaven::Filters, for the client-server
# interpreter through which the XML instantiates them.
#
# With ParaView's Qt GUI (LEAVEN_BUILD_GUI, on when ParaView has it), the
# plugin also carries its help (XML_DOCUMENTATION: every proxy's and
# property's <Documentation>, compiled to a Qt help file; the top level's
# paraview_plugin_build has DISABLE_XML_DOCUMENTATION off to match) and an
# auto-start component, Gui/pqLeavenDisplayDefaults, that shows the outputs as
# particles. The Qt part runs only in the paraview GUI: pvpython, pvbatch and
# pvserver load the same plugin and never instantiate it.
set(leaven_gui_sources)
set(leaven_gui_interfaces)
if (LEAVEN_BUILD_GUI)
  paraview_plugin_add_auto_start(
    CLASS_NAME pqLeavenDisplayDefaults
    INTERFACES leaven_auto_start_interfaces
    SOURCES    leaven_auto_start_sources)
  list(APPEND leaven_gui_interfaces ${leaven_auto_start_interfaces})
  list(APPEND leaven_gui_sources
    ${leaven_auto_start_sources}
    Gui/pqLeavenDisplayDefaults.cxx
    Gui/pqLeavenDisplayDefaults.h)
  # The plugin target is mostly generated code: only its own source gets the
  # warnings (cmake/LeavenChecks.cmake).
  set_source_files_properties(Gui/pqLeavenDisplayDefaults.cxx PROPERTIES COMPILE_OPTIONS "${LEAVEN_WARNING_FLAGS}")
  set(leaven_xml_documentation ON)
else ()
  set(leaven_xml_documentation OFF)
endif ()

paraview_add_plugin(Leaven
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES Leaven::Filters Leaven::ServerManager
  SERVER_MANAGER_XML ${leaven_server_manager_xml}
  UI_INTERFACES ${leaven_gui_interfaces}
  SOURCES ${leaven_gui_sources}
  XML_DOCUMENTATION ${leaven_xml_documentation})

if (LEAVEN_BUILD_GUI)
  # ParaView 5.11's help rules never rerun when only the XML's text changes:
  # the pages' rule lists the XML files under a misspelt variable, and the help
  # file's rule only orders itself after the pages. Add the dependencies.
  set(leaven_help_dir "${CMAKE_CURRENT_BINARY_DIR}/paraview_help")
  add_custom_command(
    OUTPUT "${leaven_help_dir}/Leaven_doc.xslt"
    DEPENDS ${leaven_server_manager_xml}
    APPEND)
  add_custom_command(
    OUTPUT "${leaven_help_dir}/Leaven.qch"
    DEPENDS "${leaven_help_dir}/Leaven_doc.xslt"
    APPEND)
  target_include_directories(Leaven PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Gui")
  target_link_libraries(Leaven PRIVATE
    ParaView::pqApplicationComponents ParaView::pqCore ParaView::RemotingViews)
endif ()
