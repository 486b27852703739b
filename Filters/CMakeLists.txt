# Leaven::Filters: the VTK filters around the core.
# vtkLeavenAlgorithm holds the shared mesh input and preparation properties;
# vtkLeavenMeshAlgorithm adds a polydata output (the samplers);
# vtkLeavenVolumeAlgorithm adds the obstacles and cached fields of the volume samplers.
# File I/O shared by the command line and the Python API: vtkLeavenMeshReader
# (surfaces by extension), vtkLeavenParticleWriter (.vtp .vtk .ply .csv .xyz)
# and vtkLeavenImageWriter (.vti .vtk), all writing through a temporary file.
# Internal (not wrapped, not installed): vtkLeavenMeshConversion (VTK <-> core),
# vtkLeavenFieldCache (the signed distance field kept between runs), which
# every Leaven filter reuses, and vtkLeavenFileUtilities (what the reader and
# writers share).
set(classes
  vtkLeavenAlgorithm
  vtkLeavenImageWriter
  vtkLeavenMeshAlgorithm
  vtkLeavenMeshReader
  vtkLeavenParticleWriter
  vtkLeavenVolumeAlgorithm
  vtkSamplingQuality
  vtkSignedDistanceField
  vtkSurfaceSampler
  vtkVolumeBlueNoiseSampler
  vtkVolumeGridSampler)

set(private_classes
  vtkLeavenFieldCache
  vtkLeavenFileUtilities
  vtkLeavenMeshConversion
  vtkLeavenPieceExchange)

vtk_module_add_module(Leaven::Filters
  CLASSES ${classes}
  PRIVATE_CLASSES ${private_classes})

vtk_module_link(Leaven::Filters PRIVATE Leaven::Core)
vtk_module_definitions(Leaven::Filters PRIVATE "LEAVEN_VERSION=\"${PROJECT_VERSION}\"")
