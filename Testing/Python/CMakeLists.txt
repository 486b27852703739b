# Python tests: pvpython with the built plugin, and Debian's plain Python 3
# (not a pyenv one on PATH: it does not see ParaView's modules).
find_program(LEAVEN_PVPYTHON NAMES pvpython DOC "ParaView's pvpython")
if (NOT LEAVEN_PVPYTHON)
  message(FATAL_ERROR "pvpython not found: install python3-paraview (scripts/install-deps.sh)")
endif ()
set(LEAVEN_SYSTEM_PYTHON "${Python3_EXECUTABLE}" CACHE FILEPATH
  "A Python 3 that sees ParaView's vtkmodules (Debian's /usr/bin/python3)")

set(leaven_plugin "${LEAVEN_PLUGIN_DIR}/Leaven.so")
set(leaven_env "PYTHONPATH=${LEAVEN_PYTHONPATH}")
set(LEAVEN_SHARED_MESHES "${CMAKE_SOURCE_DIR}/../shared/meshes" CACHE PATH "Optional folder of real test meshes")

add_test(NAME Python.SurfaceSamplerPlugin
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestSurfaceSamplerPlugin.py" "${leaven_plugin}")
add_test(NAME Python.SurfaceSamplerProgress
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestSurfaceSamplerProgress.py")
add_test(NAME Python.SampleSharedMeshes
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestSampleSharedMeshes.py"
          "${leaven_plugin}" "${LEAVEN_SHARED_MESHES}")
add_test(NAME Python.ImportLeaven
  COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestImportLeaven.py")
add_test(NAME Python.PluginDefaults
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestPluginDefaults.py" "${leaven_plugin}")
add_test(NAME Python.SignedDistanceFieldPlugin
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestSignedDistanceFieldPlugin.py" "${leaven_plugin}")
add_test(NAME Python.VolumeBlueNoiseSamplerPlugin
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestVolumeBlueNoiseSamplerPlugin.py" "${leaven_plugin}")
add_test(NAME Python.VolumeGridSamplerPlugin
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestVolumeGridSamplerPlugin.py" "${leaven_plugin}")

set(leaven_python_tests
  Python.SurfaceSamplerPlugin Python.SurfaceSamplerProgress Python.SampleSharedMeshes Python.ImportLeaven
  Python.PluginDefaults Python.SignedDistanceFieldPlugin
  Python.VolumeBlueNoiseSamplerPlugin Python.VolumeGridSamplerPlugin)
set_tests_properties(${leaven_python_tests} PROPERTIES
  ENVIRONMENT "${leaven_env};DISPLAY=;LEAVEN_EXPECTED_PREFIX=${LEAVEN_PYTHONPATH}"
  LABELS "python"
  TIMEOUT 300)
set_tests_properties(Python.SampleSharedMeshes PROPERTIES SKIP_RETURN_CODE 125)

# Two MPI processes (ParaView is built with MPI): the filters must still see the whole mesh.
find_program(LEAVEN_PVBATCH NAMES pvbatch DOC "ParaView's pvbatch")
find_program(LEAVEN_MPIEXEC NAMES mpiexec DOC "mpiexec of ParaView's MPI")
if (LEAVEN_PVBATCH AND LEAVEN_MPIEXEC)
  add_test(NAME Python.SurfaceSamplerMpi
    COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np 2 "${LEAVEN_PVBATCH}"
            "${CMAKE_CURRENT_SOURCE_DIR}/TestSurfaceSamplerMpi.py" "${leaven_plugin}")
  add_test(NAME Python.SignedDistanceFieldMpi
    COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np 2 "${LEAVEN_PVBATCH}"
            "${CMAKE_CURRENT_SOURCE_DIR}/TestSignedDistanceFieldMpi.py" "${leaven_plugin}")
  add_test(NAME Python.SignedDistanceFieldMpi3
    COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np 3 "${LEAVEN_PVBATCH}"
            "${CMAKE_CURRENT_SOURCE_DIR}/TestSignedDistanceFieldMpi.py" "${leaven_plugin}")
  set_tests_properties(Python.SurfaceSamplerMpi Python.SignedDistanceFieldMpi Python.SignedDistanceFieldMpi3 PROPERTIES
    ENVIRONMENT "${leaven_env};DISPLAY=;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
    PROCESSORS 2
    LABELS "python;mpi"
    TIMEOUT 300)
endif ()

# The Qt GUI itself, when it and xvfb-run are installed (it needs an X server).
# The display search starts away from xvfb-run's default 99, which other jobs
# on the machine are likely to race for.
find_program(LEAVEN_PARAVIEW_GUI NAMES paraview DOC "ParaView's Qt GUI")
find_program(LEAVEN_XVFB_RUN NAMES xvfb-run DOC "xvfb-run, for the GUI test")
if (LEAVEN_PARAVIEW_GUI AND LEAVEN_XVFB_RUN)
  add_test(NAME Gui.PluginAutoload
    COMMAND "${LEAVEN_XVFB_RUN}" -a -n 371 -s "-screen 0 1024x768x24"
            "${LEAVEN_PARAVIEW_GUI}" "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestPluginInGui.py" --exit)
  set_tests_properties(Gui.PluginAutoload PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=${LEAVEN_PLUGIN_DIR}"
    PASS_REGULAR_EXPRESSION "LEAVEN-GUI-OK"
    FAIL_REGULAR_EXPRESSION "LEAVEN-GUI-FAILED|Traceback"
    LABELS "gui"
    TIMEOUT 180)
endif ()
