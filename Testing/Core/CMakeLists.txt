# Core unit tests (GoogleTest, no VTK). LEAVEN_SHARED_MESHES points at the
# optional folder of real meshes; tests that need it skip when it is absent.
find_package(GTest REQUIRED)
include(GoogleTest)

set(LEAVEN_SHARED_MESHES "${CMAKE_SOURCE_DIR}/../shared/meshes" CACHE PATH "Optional folder of real test meshes")

add_executable(LeavenCoreTests
  TestMeshFoundation.cxx
  TestParticleVolume.cxx
  TestSamplingQuality.cxx
  TestSignedDistanceField.cxx
  TestSphDensity.cxx
  TestSphRelaxation.cxx
  TestSurfaceSampler.cxx
  TestVolumeBlueNoiseSampler.cxx
  TestVolumeDomain.cxx
  TestVolumeGridSampler.cxx
)
target_link_libraries(LeavenCoreTests PRIVATE Leaven::Core GTest::gtest_main)
target_compile_definitions(LeavenCoreTests PRIVATE LEAVEN_SHARED_MESHES="${LEAVEN_SHARED_MESHES}")
gtest_discover_tests(LeavenCoreTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# The C++ formatting (.clang-format, scripts/check-format.sh), where clang-format is installed.
find_program(LEAVEN_CLANG_FORMAT NAMES clang-format clang-format-14 DOC "clang-format, for the format check")
if (LEAVEN_CLANG_FORMAT)
  add_test(NAME Format.Check COMMAND bash "${CMAKE_SOURCE_DIR}/scripts/check-format.sh")
  set_tests_properties(Format.Check PROPERTIES LABELS "format" ENVIRONMENT "LEAVEN_CLANG_FORMAT=${LEAVEN_CLANG_FORMAT}")
endif ()

# The layering of Core/ (its folders, in order) read from the #include lines.
find_package(Python3 COMPONENTS Interpreter QUIET)
if (Python3_Interpreter_FOUND)
  add_test(NAME Core.Layers
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/CheckCoreLayers.py" "${CMAKE_SOURCE_DIR}/Core")
  set_tests_properties(Core.Layers PROPERTIES LABELS "core")
endif ()
