/**
 * @class   vtkSamplingQuality
 * @brief   measures a particle set: spacing, SPH density and, with its mesh, distance and gaps
 *
 * vtkSamplingQuality wraps leaven::measureSamplingQuality(). Input port 0 is
 * any particle set (vtkPointSet: a sampler's output, or particles from
 * anywhere); the optional port 1 ("Mesh") is the surface they sample or fill,
 * in the same coordinates (the samplers' Input Units output overlays its
 * input). The output is the input with these point arrays added (double):
 *
 * - "SpacingRatio": the distance to the nearest other particle over the
 *   spacing s (>= 1 where the spacing holds; NaN for a lone particle);
 * - "Density": the SPH density with the measure the blue-noise sampler
 *   reports (leaven/SphDensity.h: cubic spline, h = s, support 2s, mass
 *   rho_0 s^3, the particle itself included); relative to rho_0 when
 *   RestDensity is 0;
 * - with a mesh, "SignedDistance" (the exact distance to the mesh, negative
 *   inside; it replaces the grid sampler's, which is the field's approximate
 *   value) and "Clearance" (|SignedDistance| over the particle radius: the
 *   input's "Radius" array when it is constant, else s / 2).
 *
 * The spacing is the Spacing property, or when it is 0 the input's "Spacing"
 * point array (which the samplers write; it must be constant; a float
 * array's value is taken at the lower end of its rounding, a relative 6e-8,
 * so that a set exactly at its spacing reads a ratio of at least 1). Field data
 * records the parameters (Quality*) and the summaries: MinimumSpacingRatio,
 * MeanSpacingRatio, DensityParticles, DensityMean, DensitySpread (standard
 * deviation / mean) and DensityInteriorDepth; with a mesh also ParticleSet
 * (what the set samples: Surface, Volume or InvertedVolume, see ParticleSet),
 * Probes, LargestGap and LargestGapRatio (the largest distance from a random
 * probe to its nearest particle, and over s: at most 1 for a maximal set),
 * FractionInside, FractionInDomain and MaximumSurfaceDistance. The density
 * statistics cover, with a mesh and a volume set, the particles at least 2s
 * (the kernel's support) from the surface, else all particles.
 *
 * The mesh's signed distance field is built once (as the volume samplers'
 * fields, coarse: it only accelerates exact decisions) and kept while the mesh
 * does not change. The output does not depend on NumberOfThreads. In a
 * parallel pipeline each process measures its own piece of particles against
 * the whole mesh (the samplers give each process its slab).
 */

#ifndef vtkSamplingQuality_h
#define vtkSamplingQuality_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkPointSetAlgorithm.h"

#include <memory> // for std::unique_ptr

class vtkAlgorithmOutput;
class vtkDataObject;

class LEAVENFILTERS_EXPORT vtkSamplingQuality : public vtkPointSetAlgorithm
{
public:
  static vtkSamplingQuality* New();
  vtkTypeMacro(vtkSamplingQuality, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// What the particle set samples: where the gap probes go.
  enum ParticleSets
  {
    AUTOMATIC = 0, ///< Surface when most particles lie on the mesh, else Volume or InvertedVolume
    SURFACE = 1,   ///< the mesh's surface: probes on it
    VOLUME = 2,    ///< the inside of the mesh: probes where a centre may go
    INVERTED_VOLUME = 3 ///< the outside, in the particles' box: probes there
  };

  ///@{
  /**
   * The mesh the particles sample or fill (port 1, optional), in the same
   * coordinates as the particles.
   */
  void SetMeshConnection(vtkAlgorithmOutput* output);
  void SetMeshData(vtkDataObject* mesh);
  ///@}

  ///@{
  /**
   * The intended minimum distance s between particle centres (2r for volume
   * particles, d for surface ones). 0 (default): the input's "Spacing" point
   * array, which must then exist and be constant.
   */
  vtkSetClampMacro(Spacing, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Spacing, double);
  ///@}

  ///@{
  /**
   * rho_0 of the Density array. 0 (default): densities relative to rho_0.
   */
  vtkSetClampMacro(RestDensity, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(RestDensity, double);
  ///@}

  ///@{
  /**
   * Random probes for the largest gap (with a mesh). Default 100000.
   */
  vtkSetClampMacro(NumberOfProbes, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(NumberOfProbes, vtkIdType);
  ///@}

  ///@{
  /**
   * Seed of the probes. Default 0.
   */
  vtkSetClampMacro(Seed, int, 0, VTK_INT_MAX);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /**
   * AUTOMATIC (default), SURFACE, VOLUME or INVERTED_VOLUME.
   */
  vtkSetClampMacro(ParticleSet, int, AUTOMATIC, INVERTED_VOLUME);
  vtkGetMacro(ParticleSet, int);
  const char* GetParticleSetAsString() const;
  ///@}

  ///@{
  /**
   * Volume probes lie at least SurfaceClearance * r from the surface (the
   * volume samplers' rule; r from the input's "Radius" array, else s / 2).
   * Default 1.
   */
  vtkSetClampMacro(SurfaceClearance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SurfaceClearance, double);
  ///@}

  ///@{
  /**
   * Number of threads; 0 (default) uses all available ones.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  /// Signed distance fields this filter has built for its mesh.
  vtkIdType GetSdfBuilds() const;

protected:
  vtkSamplingQuality();
  ~vtkSamplingQuality() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int ComputeInputUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  double Spacing;
  double RestDensity;
  vtkIdType NumberOfProbes;
  int Seed;
  int ParticleSet;
  double SurfaceClearance;
  int NumberOfThreads;

private:
  vtkSamplingQuality(const vtkSamplingQuality&) = delete;
  void operator=(const vtkSamplingQuality&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
