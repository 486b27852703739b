# Leaven core: plain C++17 on CGAL, Eigen and oneTBB. No VTK here.
find_package(CGAL 5.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB QUIET)

# One folder a layer, each using only the ones before it (docs/ARCHITECTURE.md):
# support, mesh, distance (exact queries), sdf (the field), domain (where a
# particle may go), sph, sampling (the samplers), quality (their measures).
add_library(LeavenCore STATIC
  support/Memory.cxx
  support/PointGrid.cxx
  support/Validation.cxx
  mesh/MeshIO.cxx
  mesh/MeshPreparation.cxx
  mesh/Shapes.cxx
  mesh/TriangleMesh.cxx
  distance/MeshDistance.cxx
  distance/SdfSign.cxx
  distance/WindingNumber.cxx
  sdf/SdfBuilder.cxx
  sdf/SdfContinuity.cxx
  sdf/SdfFile.cxx
  sdf/SignedDistanceField.cxx
  domain/VolumeDomain.cxx
  sph/ParticleVolume.cxx
  sph/SphDensity.cxx
  sph/SphRelaxation.cxx
  sampling/GridClassification.cxx
  sampling/GridSurfaces.cxx
  sampling/LatticeSlabs.cxx
  sampling/PoissonGrid.cxx
  sampling/SurfaceSampler.cxx
  sampling/VolumeBlueNoiseSampler.cxx
  sampling/VolumeGridSampler.cxx
  quality/SamplingQuality.cxx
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
