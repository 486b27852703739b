# Tests of the command-line tool `leaven` and of the file I/O it shares with the
# Python API (label cli). None needs the shared meshes: the meshes are made here.
find_package(CGAL 5.4 REQUIRED) # its PLY reader reads back what the particle writer wrote

add_executable(TestLeavenFileIO TestLeavenFileIO.cxx)
target_link_libraries(TestLeavenFileIO PRIVATE
  Leaven::Filters CGAL::CGAL
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersSources
  VTK::IOGeometry VTK::IOLegacy VTK::IOPLY VTK::IOXML)
vtk_module_autoinit(TARGETS TestLeavenFileIO
  MODULES Leaven::Filters VTK::FiltersCore VTK::FiltersSources VTK::IOGeometry VTK::IOLegacy
          VTK::IOPLY VTK::IOXML)
add_test(NAME Cli.FileIO
  COMMAND TestLeavenFileIO "${CMAKE_CURRENT_BINARY_DIR}/fileio")

# The program itself, driven by Debian's Python 3 (it sees ParaView's vtkmodules,
# used to make the meshes and read the outputs back, and the built `leaven` package,
# whose filters give the defaults and the reference results).
set(leaven_cli "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/leaven")
set(cli_cases Help Surface Grid BlueNoise Sdf Readers Formats Obstacles Errors Quality)
foreach (case IN LISTS cli_cases)
  add_test(NAME Cli.${case}
    COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestLeavenCli.py"
            "${leaven_cli}" "${CMAKE_CURRENT_BINARY_DIR}/cli-${case}" ${case})
  list(APPEND cli_tests Cli.${case})
endforeach ()

# The example script, on a mesh from Debian's libcgal-demo package.
add_test(NAME Cli.ExampleScript
  COMMAND bash "${CMAKE_SOURCE_DIR}/Examples/CLI/sample.sh" "" "${CMAKE_CURRENT_BINARY_DIR}/example")
set_tests_properties(Cli.ExampleScript PROPERTIES
  ENVIRONMENT "LEAVEN=${leaven_cli}"
  PASS_REGULAR_EXPRESSION "sample.sh: all checks passed")

set_tests_properties(Cli.FileIO ${cli_tests} Cli.ExampleScript PROPERTIES
  LABELS "cli"
  TIMEOUT 300)
set_tests_properties(${cli_tests} PROPERTIES
  ENVIRONMENT "PYTHONPATH=${LEAVEN_PYTHONPATH};DISPLAY=")
