cmake_minimum_required(VERSION 3.16)
project(Leaven VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
option(LEAVEN_BUILD_PARAVIEW "Build the VTK module and the ParaView plugin" ON)
option(LEAVEN_BUILD_TESTING "Build the tests" ON)
option(LEAVEN_BUILD_FUZZ "Build the fuzz target LeavenFuzz (libFuzzer with Clang, else a seeded random driver) and its test" OFF)
# Warnings and sanitizers (LEAVEN_WARNINGS, LEAVEN_SANITIZE).
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(LeavenChecks)

# Where the CMake package (find_package(Leaven)) is installed.
set(LEAVEN_CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/leaven")

add_subdirectory(Core)
add_subdirectory(Benchmarks)

# The core: a static library (position independent, so it can go into the
# shared VTK module) and its headers, installed as include/leaven/<layer>/*.h.
install(TARGETS LeavenCore
  EXPORT LeavenTargets
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT development)
install(DIRECTORY Core/
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/leaven"
  COMPONENT development
  FILES_MATCHING PATTERN "*.h"
  PATTERN "SdfFieldData.h" EXCLUDE)

if (LEAVEN_BUILD_PARAVIEW)
  # The plugin's GUI part (help pages, display defaults) needs ParaView's Qt
  # client and Qt5's development and help tools (scripts/install-deps.sh).
  # Without it the component list stays Qt-free: a bare find_package(ParaView)
  # looks for Qt5. One find_package call: VTK's dependencies are found for the
  # components of the first one.
  set(leaven_paraview_components RemotingCore RemotingServerManager WrapClientServer ProcessXML)
  option(LEAVEN_BUILD_GUI "Build the plugin's ParaView GUI part (help, display defaults)" ON)
  if (LEAVEN_BUILD_GUI)
    list(APPEND leaven_paraview_components pqApplicationComponents pqComponents pqCore RemotingViews)
  endif ()
  find_package(ParaView 5.11 REQUIRED COMPONENTS ${leaven_paraview_components})
  if (LEAVEN_BUILD_GUI AND NOT PARAVIEW_USE_QT)
    message(FATAL_ERROR "LEAVEN_BUILD_GUI needs a ParaView built with Qt; configure with -DLEAVEN_BUILD_GUI=OFF")
  endif ()
  # ParaView's own VTK (9.2), with what the module, its Python wrapping and
  # the tests use.
  # The Qt client's libraries link, through VTK, to third-party modules whose
  # own packages ParaView's component search leaves unsearched: request them.
  set(leaven_vtk_gui_components)
  if (LEAVEN_BUILD_GUI)
    set(leaven_vtk_gui_components libxml2 hdf5 netcdf xdmf3)
  endif ()
  find_package(VTK REQUIRED
    COMPONENTS CommonCore CommonDataModel CommonExecutionModel FiltersCore FiltersGeometry
               FiltersSources IOCore IOGeometry IOLegacy IOPLY IOXML ParallelCore Python WrappingPythonCore
               ${leaven_vtk_gui_components})

  # --- VTK module Leaven::Filters (library LeavenFilters) ---------------------
  set(BUILD_SHARED_LIBS ON)
  # Installed libraries find each other relative to their own location.
  set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
  vtk_module_scan(
    MODULE_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    REQUEST_MODULES   Leaven::Filters
    PROVIDES_MODULES  leaven_modules
    HIDE_MODULES_FROM_CACHE ON
    ENABLE_TESTS      OFF)
  vtk_module_build(
    MODULES             ${leaven_modules}
    PACKAGE             Leaven
    INSTALL_EXPORT      LeavenTargets
    HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/leaven"
    CMAKE_DESTINATION   "${LEAVEN_CMAKE_DESTINATION}"
    TEST_DIRECTORY_NAME NONE)

  # --- VTK module Leaven::ServerManager (library LeavenServerManager) --------
  # The plugin's server-manager classes (Plugin/ServerManager/): internal to
  # the plugin, so neither headers nor CMake exports are installed, and not
  # Python-wrapped. Built here rather than through paraview_add_plugin's
  # MODULE_FILES, whose module package would be named Leaven like the one above.
  vtk_module_scan(
    MODULE_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/ServerManager/vtk.module"
    REQUEST_MODULES   Leaven::ServerManager
    PROVIDES_MODULES  leaven_server_manager_modules
    HIDE_MODULES_FROM_CACHE ON
    ENABLE_TESTS      OFF)
  vtk_module_build(
    MODULES             ${leaven_server_manager_modules}
    PACKAGE             LeavenServerManager
    INSTALL_HEADERS     OFF
    CMAKE_DESTINATION   "${LEAVEN_CMAKE_DESTINATION}"
    TEST_DIRECTORY_NAME NONE)

  # --- Python package `leaven` ----------------------------------------------
  vtk_module_python_default_destination(LEAVEN_PYTHON_DESTINATION)
  vtk_module_wrap_python(
    MODULES             ${leaven_modules}
    TARGET              Leaven::PythonModules
    PYTHON_PACKAGE      leaven
    MODULE_DESTINATION  "${LEAVEN_PYTHON_DESTINATION}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    BUILD_STATIC        OFF
    INSTALL_HEADERS     OFF)
  # lib/pythonX.Y/site-packages/leaven/ -> lib/
  set_target_properties(LeavenFiltersPython PROPERTIES
    INSTALL_RPATH "$ORIGIN/../../..")
  # The pure-Python part of the package: __init__.py gets the version, the
  # others are copied as they are.
  set(leaven_python_sources __init__.py _errors.py _inputs.py _options.py _results.py api.py)
  foreach (source IN LISTS leaven_python_sources)
    set(leaven_python_file "${CMAKE_BINARY_DIR}/${LEAVEN_PYTHON_DESTINATION}/leaven/${source}")
    if (source STREQUAL "__init__.py")
      configure_file("Python/leaven/${source}" "${leaven_python_file}" @ONLY)
    else ()
      configure_file("Python/leaven/${source}" "${leaven_python_file}" COPYONLY)
    endif ()
    install(FILES "${leaven_python_file}"
      DESTINATION "${LEAVEN_PYTHON_DESTINATION}/leaven"
      COMPONENT python)
  endforeach ()

  # --- ParaView plugin Leaven (paraview.plugin) ------------------------------
  # The plugin's description is the top-level paraview.plugin; its CMake code
  # (the server-manager XML and paraview_add_plugin) is Plugin/CMakeLists.txt.
  # paraview_plugin_build() builds a plugin by add_subdirectory()ing the folder
  # of the description file it was given, with the binary folder of the same
  # relative name (ParaViewPlugin.cmake, ParaView 5.11; none of its options
  # changes that folder). For the top-level file that would add the top level
  # to itself, which CMake refuses (its binary folder is already in use), so
  # the scan reads the top-level file through the link Plugin/paraview.plugin
  # (-> ../paraview.plugin) and paraview_plugin_build() enters Plugin/.
  set(LEAVEN_PLUGIN_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}")
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS  leaven_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    PLUGINS                   ${leaven_plugins}
    LIBRARY_SUBDIRECTORY      "${LEAVEN_PLUGIN_SUBDIRECTORY}"
    PLUGINS_FILE_NAME         "leaven.plugins.xml"
    DISABLE_XML_DOCUMENTATION OFF)
  # --- Command-line tool leaven (build/bin/leaven, <prefix>/bin/leaven) -------
  add_subdirectory(Apps/leaven)

  # Build-tree locations, for the tests and the scripts.
  set(LEAVEN_PLUGIN_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${LEAVEN_PLUGIN_SUBDIRECTORY}/Leaven")
  set(LEAVEN_PYTHONPATH "${CMAKE_BINARY_DIR}/${LEAVEN_PYTHON_DESTINATION}")
else ()
  install(EXPORT LeavenTargets
    DESTINATION "${LEAVEN_CMAKE_DESTINATION}"
    NAMESPACE   Leaven::
    FILE        Leaven-targets.cmake
    COMPONENT   development)
endif ()

# --- CMake package: find_package(Leaven) -> Leaven::Core, Leaven::Filters ----
include(CMakePackageConfigHelpers)
# TBB_FOUND is local to Core/; the core's link interface says whether it uses TBB.
get_target_property(leaven_core_links LeavenCore INTERFACE_LINK_LIBRARIES)
if ("TBB::tbb" IN_LIST leaven_core_links)
  set(LEAVEN_CORE_USES_TBB ON)
else ()
  set(LEAVEN_CORE_USES_TBB OFF)
endif ()
configure_package_config_file(cmake/LeavenConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/${LEAVEN_CMAKE_DESTINATION}/LeavenConfig.cmake"
  INSTALL_DESTINATION "${LEAVEN_CMAKE_DESTINATION}"
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(
  "${CMAKE_CURRENT_BINARY_DIR}/${LEAVEN_CMAKE_DESTINATION}/LeavenConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/${LEAVEN_CMAKE_DESTINATION}/LeavenConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/${LEAVEN_CMAKE_DESTINATION}/LeavenConfigVersion.cmake"
  DESTINATION "${LEAVEN_CMAKE_DESTINATION}"
  COMPONENT development)

if (LEAVEN_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing/Core)
  if (LEAVEN_BUILD_PARAVIEW)
    add_subdirectory(Testing/Cxx)
    add_subdirectory(Testing/Python)
    add_subdirectory(Testing/Cli)
    if (LEAVEN_BUILD_GUI)
      add_subdirectory(Testing/Gui)
    endif ()
    add_subdirectory(Testing/Install)
  endif ()
endif ()
if (LEAVEN_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(Testing/Fuzz)
endif ()

leaven_apply_warnings()
