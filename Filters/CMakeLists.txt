# Leaven::Filters: the VTK filters around the core.
# vtkLeavenAlgorithm holds the shared mesh input and preparation properties;
# vtkLeavenMeshAlgorithm adds a polydata output (the samplers);
# vtkLeavenVolumeAlgorithm adds the obstacles and cached fields of the volume samplers.
# Internal (not wrapped, not installed): vtkLeavenMeshConversion (VTK <-> core)
# and vtkLeavenFieldCache (the signed distance field kept between runs), which
# every Leaven filter reuses.
set(classes
  vtkLeavenAlgorithm
  vtkLeavenMeshAlgorithm
  vtkLeavenVolumeAlgorithm
  vtkSamplingQuality
  vtkSignedDistanceField
  vtkSurfaceSampler
  vtkVolumeBlueNoiseSampler
  vtkVolumeGridSampler)

set(private_classes
  vtkLeavenFieldCache
  vtkLeavenMeshConversion)

vtk_module_add_module(Leaven::Filters
  CLASSES ${classes}
  PRIVATE_CLASSES ${private_classes})

vtk_module_link(Leaven::Filters PRIVATE Leaven::Core)
vtk_module_definitions(Leaven::Filters PRIVATE "LEAVEN_VERSION=\"${PROJECT_VERSION}\"")
