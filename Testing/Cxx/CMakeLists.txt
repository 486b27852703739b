# C++ tests of the VTK filters (through their VTK interface only): one
# executable a filter, Test<Name>.cxx built as Test<Name>Filter and run as
# the ctest test Filters.Test<Name>.
set(leaven_filter_test_modules VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources)
set(leaven_filter_test_targets)

function (leaven_filter_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LIBRARIES;MODULES")
  set(target Test${name}Filter)
  add_executable(${target} Test${name}.cxx)
  target_link_libraries(${target} PRIVATE Leaven::Filters ${leaven_filter_test_modules} ${arg_LIBRARIES} ${arg_MODULES})
  vtk_module_autoinit(TARGETS ${target} MODULES Leaven::Filters ${arg_MODULES} VTK::FiltersSources)
  add_test(NAME Filters.Test${name} COMMAND ${target})
  set_tests_properties(Filters.Test${name} PROPERTIES LABELS "filters" TIMEOUT 300)
  set(leaven_filter_test_targets ${leaven_filter_test_targets} ${target} PARENT_SCOPE)
endfunction ()

leaven_filter_test(SurfaceSampler)
leaven_filter_test(VolumeBlueNoiseSampler)
leaven_filter_test(VolumeGridSampler)
leaven_filter_test(SamplingQuality)
leaven_filter_test(ParticleVolumeArrays)
# Leaven::Core only for the size of leaven::SdfOptions (the cache-key canary).
leaven_filter_test(SignedDistanceField
  LIBRARIES Leaven::Core
  MODULES VTK::CommonExecutionModel VTK::FiltersCore)

# All of the above, for a build of only these tests (the sanitizer job).
add_custom_target(LeavenFilterTests)
add_dependencies(LeavenFilterTests ${leaven_filter_test_targets})
