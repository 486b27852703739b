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
add_test(NAME Python.SamplingQualityPlugin
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestSamplingQualityPlugin.py" "${leaven_plugin}")

# The Python API (leaven.sample_surface, ...): in Debian's Python and in pvpython;
# `import leaven` without (or with a broken) compiled module or ParaView's VTK.
add_test(NAME Python.Api
  COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestPythonApi.py")
add_test(NAME Python.ApiPvpython
  COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestPythonApi.py")
add_test(NAME Python.ImportErrors
  COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestImportErrors.py")

# The Python examples check their own output (exit code); they write into the build tree.
set(leaven_examples "${CMAKE_SOURCE_DIR}/Examples/Python")
add_test(NAME Example.NumpyPython
  COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${leaven_examples}/numpy_example.py"
          "${CMAKE_CURRENT_BINARY_DIR}/numpy_example")
add_test(NAME Example.Pvpython
  COMMAND "${LEAVEN_PVPYTHON}" "${leaven_examples}/pvpython_example.py" "${leaven_plugin}"
          "${CMAKE_CURRENT_BINARY_DIR}/pvpython_example")

set(leaven_python_tests
  Python.SurfaceSamplerPlugin Python.SurfaceSamplerProgress Python.SampleSharedMeshes Python.ImportLeaven
  Python.PluginDefaults Python.SignedDistanceFieldPlugin
  Python.VolumeBlueNoiseSamplerPlugin Python.VolumeGridSamplerPlugin Python.SamplingQualityPlugin
  Python.Api Python.ApiPvpython Python.ImportErrors Example.NumpyPython Example.Pvpython)
set_tests_properties(${leaven_python_tests} PROPERTIES
  ENVIRONMENT "${leaven_env};DISPLAY=;LEAVEN_EXPECTED_PREFIX=${LEAVEN_PYTHONPATH}"
  LABELS "python"
  TIMEOUT 300)
set_tests_properties(Python.SampleSharedMeshes PROPERTIES SKIP_RETURN_CODE 125)
set_tests_properties(Example.NumpyPython Example.Pvpython PROPERTIES LABELS "python;examples")

# Two MPI processes (ParaView is built with MPI): the filters must still see the whole mesh.
find_program(LEAVEN_PVBATCH NAMES pvbatch DOC "ParaView's pvbatch")
find_program(LEAVEN_MPIEXEC NAMES mpiexec DOC "mpiexec of ParaView's MPI")
if (LEAVEN_PVBATCH AND LEAVEN_MPIEXEC)
  add_test(NAME Python.SignedDistanceFieldMpi
    COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np 2 "${LEAVEN_PVBATCH}"
            "${CMAKE_CURRENT_SOURCE_DIR}/TestSignedDistanceFieldMpi.py" "${leaven_plugin}")
  add_test(NAME Python.SignedDistanceFieldMpi3
    COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np 3 "${LEAVEN_PVBATCH}"
            "${CMAKE_CURRENT_SOURCE_DIR}/TestSignedDistanceFieldMpi.py" "${leaven_plugin}")
  foreach (ranks IN ITEMS 2 3)
    add_test(NAME Python.SurfaceSamplerMpi${ranks}
      COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np ${ranks} "${LEAVEN_PVBATCH}"
              "${CMAKE_CURRENT_SOURCE_DIR}/TestSurfaceSamplerMpi.py" "${leaven_plugin}")
    add_test(NAME Python.VolumeBlueNoiseSamplerMpi${ranks}
      COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np ${ranks} "${LEAVEN_PVBATCH}"
              "${CMAKE_CURRENT_SOURCE_DIR}/TestVolumeBlueNoiseSamplerMpi.py" "${leaven_plugin}")
    add_test(NAME Python.VolumeGridSamplerMpi${ranks}
      COMMAND "${LEAVEN_MPIEXEC}" --oversubscribe -np ${ranks} "${LEAVEN_PVBATCH}"
              "${CMAKE_CURRENT_SOURCE_DIR}/TestVolumeGridSamplerMpi.py" "${leaven_plugin}")
  endforeach ()
  find_program(LEAVEN_PVSERVER NAMES pvserver DOC "ParaView's pvserver")
  add_test(NAME Python.VolumeGridSamplerPvserver
    COMMAND "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestVolumeGridSamplerPvserver.py"
            "${leaven_plugin}" "${LEAVEN_MPIEXEC}" "${LEAVEN_PVSERVER}")
  set_tests_properties(Python.SurfaceSamplerMpi2 Python.SurfaceSamplerMpi3
                       Python.VolumeBlueNoiseSamplerMpi2 Python.VolumeBlueNoiseSamplerMpi3 Python.SignedDistanceFieldMpi Python.SignedDistanceFieldMpi3
                       Python.VolumeGridSamplerMpi2 Python.VolumeGridSamplerMpi3 Python.VolumeGridSamplerPvserver PROPERTIES
    ENVIRONMENT "${leaven_env};DISPLAY=;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
    PROCESSORS 2
    LABELS "python;mpi"
    TIMEOUT 300)
endif ()
