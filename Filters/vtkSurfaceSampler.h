/**
 * @class   vtkSurfaceSampler
 * @brief   Poisson-disk sampling of a triangle surface into particles
 *
 * vtkSurfaceSampler wraps leaven::sampleSurface(): it places samples on the
 * input surface so that no two are closer than MinimumDistance (d), and, with
 * FillGaps on, so that every surface point lies within d of a sample.
 *
 * Input: any vtkPolyData (polygons are triangulated and strips decomposed;
 * vertex and line cells are ignored with a warning) or any other vtkDataSet,
 * whose surface is extracted first. The mesh is prepared as set by the
 * vtkLeavenMeshAlgorithm properties (NormalizeMesh, Scale), and
 * MinimumDistance is measured in that prepared frame: the input's units by
 * default, a fraction of the longest bounding-box side with NormalizeMesh.
 *
 * Output: a vtkPolyData with one vertex cell per sample, double-precision
 * points in the chosen OutputFrame, and point arrays
 * - "Radius" (float): the radius of the boundary particle these samples are
 *   meant for, d (the paper's rule for walls: spacing = particle radius);
 * - "Spacing" (float): the guaranteed minimum distance between samples, d;
 *   both in the output frame (in input units after a non-uniform Scale: d
 *   over the largest factor, a lower bound of the spacing);
 * - "Normals" (float, the point normals): unit normal of the sample's triangle,
 *   in the output frame;
 * - "TriangleId" (int): the input cell the sample lies on, in the input's own
 *   cell numbering (for non-polydata input, the cell whose face it is).
 * Field data records every parameter and the sampler's statistics.
 *
 * In pieces (ParaView under MPI: UPDATE_PIECE_NUMBER of
 * UPDATE_NUMBER_OF_PIECES) every process reads the whole mesh and samples its
 * slab of whole Poisson-grid brick layers along z, the slabs balanced by the
 * surface area in them; after each of the 27 phases of each trial, and of
 * each fill round, the processes hand each other the samples placed near
 * their slabs (vtkMultiProcessController::GetGlobalController()). The pieces
 * concatenated in piece order are the one-piece output bit for bit, positions
 * and every array (Volume is computed with the neighbouring pieces' samples),
 * for any number of processes and threads. Field data adds Piece,
 * NumberOfPieces, Distributed, SlabFirstLayer, SlabLayers, Peers and the
 * exchange's ExchangeSteps, ExchangeBuffers, ExchangeBytes (sent) and
 * GhostSamples (received). Pieces without one process each (a streaming
 * pipeline in one process) are sampled whole and cut to their slab.
 *
 * An input without any triangle gives an empty output and a warning. Invalid
 * parameters (for instance a non-positive Scale) are reported as errors.
 * The output depends on Seed but not on NumberOfThreads.
 *
 * Progress is reported through UpdateProgress() (ProgressEvent). Setting
 * AbortExecute, for instance from a ProgressEvent observer, stops the run at
 * the next report: the output is empty and its information carries
 * vtkAlgorithm::ABORTED. VTK 9.2 leaves AbortExecute set; clear it before the
 * next run.
 */

#ifndef vtkSurfaceSampler_h
#define vtkSurfaceSampler_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkLeavenMeshAlgorithm.h"

#ifndef __VTK_WRAP__
namespace leaven
{
struct SurfaceOptions;
}
#endif

class LEAVENFILTERS_EXPORT vtkSurfaceSampler : public vtkLeavenMeshAlgorithm
{
public:
  static vtkSurfaceSampler* New();
  vtkTypeMacro(vtkSurfaceSampler, vtkLeavenMeshAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How the distance between two samples is measured.
  enum DistanceNorms
  {
    EUCLIDEAN = 0, ///< straight-line distance
    GEODESIC = 1   ///< Bowers et al.'s approximation from the two face normals
  };

  ///@{
  /**
   * Minimum distance d between samples, in the input's units (with
   * NormalizeMesh: a fraction of the normalised box's longest side); also the
   * particle radius written out. 0 (the default) is automatic: 0.02 times the
   * longest side of the prepared mesh's bounding box. Negative is an error.
   */
  vtkSetMacro(MinimumDistance, double);
  vtkGetMacro(MinimumDistance, double);
  ///@}

  ///@{
  /**
   * Candidate density rho_S: the sampler draws rho_S * area / (pi d^2)
   * candidates. Higher is closer to maximal before the fill pass, and slower.
   * Finite and > 0, else an error. Default 40.
   */
  vtkSetMacro(Density, double);
  vtkGetMacro(Density, double);
  ///@}

  ///@{
  /**
   * Number of candidates tried per grid cell (at least 1, else an error).
   * Default 10.
   */
  vtkSetMacro(Trials, int);
  vtkGetMacro(Trials, int);
  ///@}

  ///@{
  /**
   * EUCLIDEAN (default) or GEODESIC distance between samples (another value
   * is an error).
   */
  vtkSetMacro(DistanceNorm, int);
  vtkGetMacro(DistanceNorm, int);
  void SetDistanceNormToEuclidean() { this->SetDistanceNorm(EUCLIDEAN); }
  void SetDistanceNormToGeodesic() { this->SetDistanceNorm(GEODESIC); }
  const char* GetDistanceNormAsString() const;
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
   * After the trials, fill every remaining gap so that the sampling is
   * maximal (every surface point within d of a sample). Default on.
   */
  vtkSetMacro(FillGaps, vtkTypeBool);
  vtkGetMacro(FillGaps, vtkTypeBool);
  vtkBooleanMacro(FillGaps, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Number of threads; 0 (default) uses all available ones. More than are
   * available: as many as are, with a warning (field data ThreadsUsed);
   * negative: an error.
   */
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkSurfaceSampler();
  ~vtkSurfaceSampler() override;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

#ifndef __VTK_WRAP__
  /// The core options these properties stand for.
  leaven::SurfaceOptions MakeOptions();
#endif

  double MinimumDistance;
  double Density;
  int Trials;
  int DistanceNorm;
  int Seed;
  vtkTypeBool FillGaps;
  int NumberOfThreads;

private:
  vtkSurfaceSampler(const vtkSurfaceSampler&) = delete;
  void operator=(const vtkSurfaceSampler&) = delete;
};

#endif
