/**
 * @class   vtkVolumeBlueNoiseSampler
 * @brief   fills the inside of a closed triangle mesh with blue-noise particles
 *
 * vtkVolumeBlueNoiseSampler wraps leaven::sampleVolumeBlueNoise(), the paper's
 * blue-noise volume sampling: cells of side 2r / sqrt(3) over the sampling
 * box, Density (rho_V) candidates per cell drawn uniformly in it, kept where
 * the volume domain allows (inside the mesh and at least SurfaceClearance * r
 * from its surface, decided exactly on the hp-adaptive signed distance field
 * with a fall-back to the exact distance), then Trials rounds of dart
 * throwing with minimum distance 2r, so no two particles of radius Radius (r)
 * overlap. Beyond the paper, Maximal fills every remaining gap (every point of
 * the domain is then within 2r of a particle) and Relax moves the particles
 * toward uniform SPH density while keeping the clearance and the 2r spacing.
 *
 * Inputs:
 * - port 0: the closed mesh (any vtkPolyData, or any vtkDataSet whose surface
 *   is used), prepared as set by the vtkLeavenAlgorithm properties
 *   (NormalizeMesh, Scale); Radius and BoxPadding are in that prepared frame.
 * - port 1 (optional, repeatable): obstacles, closed meshes in the input's own
 *   coordinates (they are mapped through the same preparation). No particle
 *   lies inside one or closer to it than SurfaceClearance * r.
 *
 * Output: a vtkPolyData with one vertex per particle (double-precision points
 * in the OutputFrame, in cell order), the point array "Radius" (float, r in
 * the output frame), and field data with every parameter, the preparation and
 * the sampler's statistics: cells, counts after the trials and after the fill,
 * fill rounds, sampled volume, lattice ratio (count / (volume / (2r)^3)), with
 * Relax or ComputeDensityStatistics the SPH density of the interior particles
 * before and after relaxation (mean and relative spread) and the volume and
 * mass per particle that start them at rest density, the minimum distance
 * after relaxation and the particles the fill added after it, timings and the
 * signed distance field builds (see the README).
 *
 * The signed distance fields (mesh and obstacles) are cached
 * (leaven::filters::FieldCache): they are built again only when an input
 * changes (its MTime, and then only if the prepared mesh is not the same), or
 * the preparation or a field option (SdfTolerance, SdfMaximumDepth,
 * SdfMaximumDegree) changes; not when Radius, Density, Trials, Seed,
 * SurfaceClearance, Invert, BoxPadding, Maximal, Relax, RelaxIterations,
 * ComputeDensityStatistics, RestDensity, MaximumParticles, OutputFrame or
 * NumberOfThreads do.
 * GetSdfBuilds() counts the builds.
 *
 * The output depends on Seed but not on NumberOfThreads. An object too thin
 * for any particle gives an empty output and a warning; invalid parameters
 * (a non-positive Scale, too many particles) are errors. Progress is reported
 * as ProgressEvent; setting AbortExecute stops the run at the next report with
 * an empty output (VTK 9.2 leaves the flag set: clear it before the next run).
 */

#ifndef vtkVolumeBlueNoiseSampler_h
#define vtkVolumeBlueNoiseSampler_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkLeavenVolumeAlgorithm.h"

#ifndef __VTK_WRAP__
namespace leaven
{
struct VolumeBlueNoiseOptions;
}
#endif

class LEAVENFILTERS_EXPORT vtkVolumeBlueNoiseSampler : public vtkLeavenVolumeAlgorithm
{
public:
  static vtkVolumeBlueNoiseSampler* New();
  vtkTypeMacro(vtkVolumeBlueNoiseSampler, vtkLeavenVolumeAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * rho_V: candidates per cell (of side 2r / sqrt(3)), drawn lazily. The
   * paper recommends rho_V = Trials. Finite and > 0, else an error. Default 10.
   */
  vtkSetMacro(Density, double);
  vtkGetMacro(Density, double);
  ///@}

  ///@{
  /**
   * Dart-throwing rounds: each cell tries up to this many of its candidates
   * (at least 1, else an error). Default 10.
   */
  vtkSetMacro(Trials, int);
  vtkGetMacro(Trials, int);
  ///@}

  ///@{
  /**
   * Random seed (>= 0, else an error). The same seed gives the same output,
   * whatever the number of threads. Default 0.
   */
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /**
   * After the trials, fill every gap so that the packing is maximal (every
   * point of the domain within 2r of a particle). Default on.
   */
  vtkSetMacro(Maximal, vtkTypeBool);
  vtkGetMacro(Maximal, vtkTypeBool);
  vtkBooleanMacro(Maximal, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Move the particles toward uniform SPH density (cubic spline, h = 2r,
   * support 4r; the position-based density constraints of the interior
   * particles, see SphRelaxation.h), keeping every particle inside with its
   * clearance and no pair closer than 2r; with Maximal, the fill runs again
   * after each of three relaxation rounds, so the result is maximal. Reports
   * the density statistics. Default off.
   */
  vtkSetMacro(Relax, vtkTypeBool);
  vtkGetMacro(Relax, vtkTypeBool);
  vtkBooleanMacro(Relax, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Relax: number of iterations (>= 0, else an error). Default 30.
   */
  vtkSetMacro(RelaxIterations, int);
  vtkGetMacro(RelaxIterations, int);
  ///@}

  ///@{
  /**
   * Measure the SPH density of the interior particles (deeper than 4r) and
   * report it as field data (DensityMean*, DensitySpread*, RestVolume,
   * SuggestedMass). Relax reports them whatever this says; without either
   * they are not computed (NaN, and InteriorParticles 0). Default off.
   */
  vtkSetMacro(ComputeDensityStatistics, vtkTypeBool);
  vtkGetMacro(ComputeDensityStatistics, vtkTypeBool);
  vtkBooleanMacro(ComputeDensityStatistics, vtkTypeBool);
  ///@}

  // SdfTolerance, SdfMaximumDepth, SdfMaximumDegree, MaximumParticles,
  // NumberOfThreads, the obstacles and GetSdfBuilds(): see vtkLeavenVolumeAlgorithm.

protected:
  vtkVolumeBlueNoiseSampler();
  ~vtkVolumeBlueNoiseSampler() override;

#ifndef __VTK_WRAP__
  /// The core sampling options these properties stand for, on \p fields
  /// (the resolved radius, the obstacles and the frame map); without them
  /// (null: checking options before any input is read) an automatic radius
  /// stands as 1.
  leaven::VolumeBlueNoiseOptions MakeOptions(const leaven::filters::VolumeFields* fields);
  /// Samples the mesh's field (see vtkLeavenVolumeAlgorithm::Sample()).
  int Sample(const leaven::filters::VolumeFields& fields, vtkPolyData* output,
    const leaven::Progress& progress) override;
  std::vector<std::string> ValidateOptions() override;
  /// In pieces (distributed under MPI): each samples a slab of brick layers
  /// along z; in piece order they are the one-piece output (see the core's
  /// VolumeBlueNoiseOptions::piece; with Relax each process samples
  /// everything and keeps its slab).
  bool SamplesInPieces() const override
  {
    return true;
  }
#endif

  double Density;
  int Trials;
  int Seed;
  vtkTypeBool Maximal;
  vtkTypeBool Relax;
  int RelaxIterations;
  vtkTypeBool ComputeDensityStatistics;

private:
  vtkVolumeBlueNoiseSampler(const vtkVolumeBlueNoiseSampler&) = delete;
  void operator=(const vtkVolumeBlueNoiseSampler&) = delete;
};

#endif
