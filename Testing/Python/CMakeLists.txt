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

set(leaven_python_env "${leaven_env};DISPLAY=;LEAVEN_EXPECTED_PREFIX=${LEAVEN_PYTHONPATH}")
set(leaven_mpi_env "${leaven_env};DISPLAY=;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# leaven_python_test(NAME INTERPRETER SCRIPT [ARG ...]): a Python test of this
# folder's SCRIPT (a path relative to it, or absolute), label python.
function (leaven_python_test name interpreter script)
  get_filename_component(script "${script}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND "${interpreter}" "${script}" ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${leaven_python_env}" LABELS "python" TIMEOUT 300)
endfunction ()

leaven_python_test(Python.SurfaceSamplerPlugin "${LEAVEN_PVPYTHON}" TestSurfaceSamplerPlugin.py "${leaven_plugin}")
leaven_python_test(Python.SurfaceSamplerProgress "${LEAVEN_PVPYTHON}" TestSurfaceSamplerProgress.py)
leaven_python_test(Python.SampleSharedMeshes "${LEAVEN_PVPYTHON}" TestSampleSharedMeshes.py
  "${leaven_plugin}" "${LEAVEN_SHARED_MESHES}")
set_tests_properties(Python.SampleSharedMeshes PROPERTIES SKIP_RETURN_CODE 125)
leaven_python_test(Python.ImportLeaven "${LEAVEN_SYSTEM_PYTHON}" TestImportLeaven.py)
foreach (plugin_test PluginDefaults SignedDistanceFieldPlugin VolumeBlueNoiseSamplerPlugin VolumeGridSamplerPlugin
         SamplingQualityPlugin)
  leaven_python_test(Python.${plugin_test} "${LEAVEN_PVPYTHON}" Test${plugin_test}.py "${leaven_plugin}")
endforeach ()

# The Python API (leaven.sample_surface, ...): in Debian's Python and in pvpython;
# `import leaven` without (or with a broken) compiled module or ParaView's VTK.
leaven_python_test(Python.Api "${LEAVEN_SYSTEM_PYTHON}" TestPythonApi.py)
leaven_python_test(Python.ApiPvpython "${LEAVEN_PVPYTHON}" TestPythonApi.py)
leaven_python_test(Python.ImportErrors "${LEAVEN_SYSTEM_PYTHON}" TestImportErrors.py)

# The Python examples check their own output (exit code); they write into the build tree.
set(leaven_examples "${CMAKE_SOURCE_DIR}/Examples/Python")
leaven_python_test(Example.NumpyPython "${LEAVEN_SYSTEM_PYTHON}" "${leaven_examples}/numpy_example.py"
  "${CMAKE_CURRENT_BINARY_DIR}/numpy_example")
leaven_python_test(Example.Pvpython "${LEAVEN_PVPYTHON}" "${leaven_examples}/pvpython_example.py" "${leaven_plugin}"
  "${CMAKE_CURRENT_BINARY_DIR}/pvpython_example")
set_tests_properties(Example.NumpyPython Example.Pvpython PROPERTIES LABELS "python;examples")

# MPI (ParaView is built with MPI): pvbatch on 2 and 3 processes, each filter's
# pieces against the serial run; a pvpython client on a 2-process pvserver.
find_program(LEAVEN_PVBATCH NAMES pvbatch DOC "ParaView's pvbatch")
find_program(LEAVEN_MPIEXEC NAMES mpiexec DOC "mpiexec of ParaView's MPI")
if (LEAVEN_PVBATCH AND LEAVEN_MPIEXEC)
  function (leaven_mpi_test name)
    add_test(NAME ${name} COMMAND ${ARGN})
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "${leaven_mpi_env}" PROCESSORS 2 LABELS "python;mpi" TIMEOUT 300)
  endfunction ()
  foreach (filter SignedDistanceField SurfaceSampler VolumeBlueNoiseSampler VolumeGridSampler)
    foreach (ranks IN ITEMS 2 3)
      leaven_mpi_test(Python.${filter}Mpi${ranks}
        "${LEAVEN_MPIEXEC}" --oversubscribe -np ${ranks} "${LEAVEN_PVBATCH}"
        "${CMAKE_CURRENT_SOURCE_DIR}/Test${filter}Mpi.py" "${leaven_plugin}")
    endforeach ()
  endforeach ()
  find_program(LEAVEN_PVSERVER NAMES pvserver DOC "ParaView's pvserver")
  leaven_mpi_test(Python.VolumeGridSamplerPvserver
    "${LEAVEN_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestVolumeGridSamplerPvserver.py"
    "${leaven_plugin}" "${LEAVEN_MPIEXEC}" "${LEAVEN_PVSERVER}")
endif ()
