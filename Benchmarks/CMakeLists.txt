# Benchmark programs (not tests): each prints a table of figures. They read the
# optional folder of real meshes given on the command line, by default the one
# beside the source tree, and print a note when it is absent.
set(LEAVEN_SHARED_MESHES_DEFAULT "${CMAKE_SOURCE_DIR}/../shared/meshes")

function(leaven_add_benchmark name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE Leaven::Core)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE LEAVEN_SHARED_MESHES="${LEAVEN_SHARED_MESHES_DEFAULT}")
endfunction()

leaven_add_benchmark(leaven-benchmark-surface BenchmarkSurface.cxx)
leaven_add_benchmark(leaven-benchmark-bluenoise BenchmarkBlueNoise.cxx)
leaven_add_benchmark(leaven-benchmark-grid BenchmarkGrid.cxx)
leaven_add_benchmark(leaven-benchmark-sdf BenchmarkSdf.cxx)
leaven_add_benchmark(leaven-benchmark-quality BenchmarkQuality.cxx)
