# Install tests: `cmake --install` into build/stage, then use that install the
# way a user would: a plain VTK C++ application that find_package(Leaven)s
# (Examples/SampleSurface), `import leaven` and the numpy example from Debian's
# Python 3, the plugin auto-loaded through PV_PLUGIN_PATH, and the installed
# `leaven` command running Examples/CLI/sample.sh.
set(stage "${CMAKE_BINARY_DIR}/stage")

add_test(NAME Install.Stage
  COMMAND "${CMAKE_COMMAND}" "-DBINARY_DIR=${CMAKE_BINARY_DIR}" "-DPREFIX=${stage}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/StageInstall.cmake")
set_tests_properties(Install.Stage PROPERTIES FIXTURES_SETUP LeavenStage)

add_test(NAME Install.SampleSurfaceExample
  COMMAND "${CMAKE_COMMAND}"
          "-DSOURCE_DIR=${CMAKE_SOURCE_DIR}/Examples/SampleSurface"
          "-DBINARY_DIR=${CMAKE_BINARY_DIR}/stage-example"
          "-DPREFIX=${stage}"
          "-DGENERATOR=${CMAKE_GENERATOR}"
          "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/RunExample.cmake")

add_test(NAME Install.ImportLeaven
  COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${CMAKE_SOURCE_DIR}/Testing/Python/TestImportLeaven.py")
set_tests_properties(Install.ImportLeaven PROPERTIES
  ENVIRONMENT "PYTHONPATH=${stage}/${LEAVEN_PYTHON_DESTINATION};LEAVEN_EXPECTED_PREFIX=${stage};DISPLAY=")

# The plain-Python example on the install: the package's Python files are installed with it.
add_test(NAME Install.NumpyExample
  COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${CMAKE_SOURCE_DIR}/Examples/Python/numpy_example.py"
          "${CMAKE_BINARY_DIR}/stage-numpy-example")
set_tests_properties(Install.NumpyExample PROPERTIES
  ENVIRONMENT "PYTHONPATH=${stage}/${LEAVEN_PYTHON_DESTINATION};DISPLAY=")

add_test(NAME Install.PluginAutoload
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestInstalledPlugin.py" "${stage}")
set_tests_properties(Install.PluginAutoload PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=${stage}/${CMAKE_INSTALL_LIBDIR}/${LEAVEN_PLUGIN_SUBDIRECTORY}/Leaven;DISPLAY=")

add_test(NAME Install.LeavenCli
  COMMAND bash "${CMAKE_SOURCE_DIR}/Examples/CLI/sample.sh" "" "${CMAKE_BINARY_DIR}/stage-cli")
set_tests_properties(Install.LeavenCli PROPERTIES
  ENVIRONMENT "LEAVEN=${stage}/${CMAKE_INSTALL_BINDIR}/leaven"
  PASS_REGULAR_EXPRESSION "sample.sh: all checks passed")

set_tests_properties(Install.SampleSurfaceExample Install.ImportLeaven Install.NumpyExample
  Install.PluginAutoload Install.LeavenCli PROPERTIES FIXTURES_REQUIRED LeavenStage)
set_tests_properties(Install.Stage Install.SampleSurfaceExample Install.ImportLeaven Install.NumpyExample
  Install.PluginAutoload Install.LeavenCli PROPERTIES LABELS "install" TIMEOUT 600 RESOURCE_LOCK LeavenStage)
