# C++ tests of the VTK filters (through their VTK interface only).
add_executable(TestSurfaceSamplerFilter TestSurfaceSampler.cxx)
target_link_libraries(TestSurfaceSamplerFilter PRIVATE
  Leaven::Filters VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources)
vtk_module_autoinit(TARGETS TestSurfaceSamplerFilter
  MODULES Leaven::Filters VTK::FiltersSources)
add_test(NAME Filters.TestSurfaceSampler COMMAND TestSurfaceSamplerFilter)
set_tests_properties(Filters.TestSurfaceSampler PROPERTIES LABELS "filters" TIMEOUT 300)

add_executable(TestVolumeBlueNoiseSamplerFilter TestVolumeBlueNoiseSampler.cxx)
target_link_libraries(TestVolumeBlueNoiseSamplerFilter PRIVATE
  Leaven::Filters VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources)
vtk_module_autoinit(TARGETS TestVolumeBlueNoiseSamplerFilter
  MODULES Leaven::Filters VTK::FiltersSources)
add_test(NAME Filters.TestVolumeBlueNoiseSampler COMMAND TestVolumeBlueNoiseSamplerFilter)
set_tests_properties(Filters.TestVolumeBlueNoiseSampler PROPERTIES LABELS "filters" TIMEOUT 300)

add_executable(TestSignedDistanceFieldFilter TestSignedDistanceField.cxx)
# Leaven::Core only for the size of leaven::SdfOptions (the cache-key canary).
target_link_libraries(TestSignedDistanceFieldFilter PRIVATE
  Leaven::Filters Leaven::Core VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  VTK::FiltersSources)
vtk_module_autoinit(TARGETS TestSignedDistanceFieldFilter
  MODULES Leaven::Filters VTK::FiltersCore VTK::FiltersSources)
add_test(NAME Filters.TestSignedDistanceField COMMAND TestSignedDistanceFieldFilter)
set_tests_properties(Filters.TestSignedDistanceField PROPERTIES LABELS "filters" TIMEOUT 300)

add_executable(TestVolumeGridSamplerFilter TestVolumeGridSampler.cxx)
target_link_libraries(TestVolumeGridSamplerFilter PRIVATE
  Leaven::Filters VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources)
vtk_module_autoinit(TARGETS TestVolumeGridSamplerFilter
  MODULES Leaven::Filters VTK::FiltersSources)
add_test(NAME Filters.TestVolumeGridSampler COMMAND TestVolumeGridSamplerFilter)
set_tests_properties(Filters.TestVolumeGridSampler PROPERTIES LABELS "filters" TIMEOUT 300)

add_executable(TestSamplingQualityFilter TestSamplingQuality.cxx)
target_link_libraries(TestSamplingQualityFilter PRIVATE
  Leaven::Filters VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources)
vtk_module_autoinit(TARGETS TestSamplingQualityFilter
  MODULES Leaven::Filters VTK::FiltersSources)
add_test(NAME Filters.TestSamplingQuality COMMAND TestSamplingQualityFilter)
set_tests_properties(Filters.TestSamplingQuality PROPERTIES LABELS "filters" TIMEOUT 300)

add_executable(TestParticleVolumeArraysFilter TestParticleVolumeArrays.cxx)
target_link_libraries(TestParticleVolumeArraysFilter PRIVATE
  Leaven::Filters VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources)
vtk_module_autoinit(TARGETS TestParticleVolumeArraysFilter
  MODULES Leaven::Filters VTK::FiltersSources)
add_test(NAME Filters.TestParticleVolumeArrays COMMAND TestParticleVolumeArraysFilter)
set_tests_properties(Filters.TestParticleVolumeArrays PROPERTIES LABELS "filters" TIMEOUT 300)

# All of the above, for a build of only these tests (the sanitizer job).
get_property(leaven_filter_test_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
add_custom_target(LeavenFilterTests)
add_dependencies(LeavenFilterTests ${leaven_filter_test_targets})
