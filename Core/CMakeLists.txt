# Leaven core: plain C++17 on CGAL, Eigen and oneTBB. No VTK here.
find_package(CGAL 5.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB QUIET)

add_library(LeavenCore STATIC
  MeshDistance.cxx
  Memory.cxx
  MeshIO.cxx
  MeshPreparation.cxx
  ParticleVolume.cxx
  PointGrid.cxx
  PoissonGrid.cxx
  SamplingQuality.cxx
  SdfContinuity.cxx
  SdfSign.cxx
  Shapes.cxx
  SignedDistanceField.cxx
  SphDensity.cxx
  SphRelaxation.cxx
  SurfaceSampler.cxx
  TriangleMesh.cxx
  Validation.cxx
  VolumeBlueNoiseSampler.cxx
  VolumeDomain.cxx
  LatticeSlabs.cxx
  VolumeGridSampler.cxx
  WindingNumber.cxx
)
add_library(Leaven::Core ALIAS LeavenCore)
set_target_properties(LeavenCore PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME Core)
target_compile_features(LeavenCore PUBLIC cxx_std_17)
target_include_directories(LeavenCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/leaven>)
target_link_libraries(LeavenCore PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
if (LEAVEN_SANITIZE MATCHES "thread")
  # ThreadSanitizer cannot see into TBB's library (not instrumented) and
  # reports its task hand-offs as races: Parallel.h's std::thread backend.
  find_package(Threads REQUIRED)
  target_link_libraries(LeavenCore PUBLIC Threads::Threads)
  target_compile_definitions(LeavenCore PUBLIC LEAVEN_PARALLEL_STD_THREADS)
elseif (TBB_FOUND)
  target_link_libraries(LeavenCore PUBLIC TBB::tbb)
  target_compile_definitions(LeavenCore PUBLIC LEAVEN_HAVE_TBB)
endif ()
