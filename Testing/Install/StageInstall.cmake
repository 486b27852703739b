# cmake -DBINARY_DIR=<build> -DPREFIX=<stage> -P StageInstall.cmake
# A fresh install of the build tree into PREFIX, then a check of its layout.
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${PREFIX}"
  RESULT_VARIABLE result OUTPUT_QUIET)
if (NOT result EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${result}")
endif ()

set(missing)
foreach (pattern
    "include/leaven/sampling/SurfaceSampler.h"
    "include/leaven/vtkSurfaceSampler.h"
    "include/leaven/vtkSignedDistanceField.h"
    "include/leaven/vtkLeavenAlgorithm.h"
    "include/leaven/vtkLeavenMeshReader.h"
    "include/leaven/vtkLeavenParticleWriter.h"
    "include/leaven/vtkLeavenImageWriter.h"
    "bin/leaven"
    "include/leaven/sdf/SignedDistanceField.h"
    "include/leaven/LeavenFiltersModule.h"
    "lib*/libLeavenCore.a"
    "lib*/libLeavenFilters.so*"
    "lib*/cmake/leaven/LeavenConfig.cmake"
    "lib*/cmake/leaven/Leaven-targets.cmake"
    "lib*/python3*/site-packages/leaven/__init__.py"
    "lib*/python3*/site-packages/leaven/LeavenFilters*.so"
    "lib*/paraview-*/plugins/Leaven/Leaven.so")
  file(GLOB found "${PREFIX}/${pattern}")
  if (NOT found)
    list(APPEND missing "${pattern}")
  endif ()
endforeach ()
foreach (private vtkLeavenMeshConversion.h vtkLeavenFieldCache.h vtkLeavenFileUtilities.h sdf/SdfFieldData.h)
  if (EXISTS "${PREFIX}/include/leaven/${private}")
    list(APPEND missing "(${private} must stay private)")
  endif ()
endforeach ()
if (missing)
  message(FATAL_ERROR "the install lacks: ${missing}")
endif ()
message(STATUS "staged install in ${PREFIX} is complete")
