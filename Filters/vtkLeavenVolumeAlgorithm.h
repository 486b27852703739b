/**
 * @class   vtkLeavenVolumeAlgorithm
 * @brief   base of the Leaven volume samplers: a mesh, optional obstacles and their cached signed
 * distance fields
 *
 * vtkVolumeGridSampler and vtkVolumeBlueNoiseSampler both fill a closed mesh
 * (port 0) with particles, keeping clear of obstacles (port 1, optional and
 * repeatable: closed meshes in the input's own coordinates, mapped through the
 * same preparation). This class holds what they share: the obstacle input and
 * its methods, the volume domain (Radius, SurfaceClearance, Invert,
 * BoxPadding), the signed distance field options (SdfTolerance,
 * SdfMaximumDepth, SdfMaximumDegree), MaximumParticles and NumberOfThreads,
 * and the fields of the mesh and of every obstacle, cached between runs
 * (leaven::filters::FieldCache; GetSdfBuilds() counts the builds).
 *
 * RequestData() checks the input, builds or reuses the fields (reporting
 * progress on the first part of the run) and hands them to the subclass's
 * Sample() with the rest of the progress range.
 */

#ifndef vtkLeavenVolumeAlgorithm_h
#define vtkLeavenVolumeAlgorithm_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkLeavenMeshAlgorithm.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string
#include <vector> // for std::vector

class vtkAlgorithmOutput;
class vtkDataObject;
class vtkFieldData;
class vtkPolyData;

#ifndef __VTK_WRAP__
namespace leaven
{
class Progress;
struct SdfOptions;
namespace filters
{
struct VolumeFields;
}
}
#endif

class LEAVENFILTERS_EXPORT vtkLeavenVolumeAlgorithm : public vtkLeavenMeshAlgorithm
{
public:
  vtkTypeMacro(vtkLeavenVolumeAlgorithm, vtkLeavenMeshAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Particle radius r, in the input's units (with NormalizeMesh: a fraction
   * of the normalised box's longest side); no two particle centres are closer
   * than 2r. 0 (the default) is automatic: 0.02 times the longest side of
   * the prepared mesh's bounding box. Negative values are an error.
   */
  vtkSetMacro(Radius, double);
  vtkGetMacro(Radius, double);
  ///@}

  ///@{
  /**
   * Minimum clearance of a particle centre from the surface (and from the
   * obstacles), in units of r. 1 (default): no particle sphere pokes through;
   * 0: centres inside. Negative or not finite: an error.
   */
  vtkSetMacro(SurfaceClearance, double);
  vtkGetMacro(SurfaceClearance, double);
  ///@}

  ///@{
  /**
   * Sample between the mesh and its bounding box grown by BoxPadding * r
   * instead of inside the mesh. Default off.
   */
  vtkSetMacro(Invert, vtkTypeBool);
  vtkGetMacro(Invert, vtkTypeBool);
  vtkBooleanMacro(Invert, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Invert: growth of the bounding box on each side, in units of r (finite,
   * >= 0, else an error). Default 1.
   */
  vtkSetMacro(BoxPadding, double);
  vtkGetMacro(BoxPadding, double);
  ///@}

  ///@{
  /**
   * Target error of the signed distance field, relative to the bounding-box
   * diagonal; 0 builds no octree (an exact field: every query exact). Changes
   * the speed, not the output; outside [0, 1] an error. Default: the sampler's
   * (grid 0, blue noise 1e-2).
   */
  vtkSetMacro(SdfTolerance, double);
  vtkGetMacro(SdfTolerance, double);
  ///@}

  ///@{
  /**
   * Octree depth limit of the signed distance field, in [0, 16] (else an
   * error). Default 10.
   */
  vtkSetMacro(SdfMaximumDepth, int);
  vtkGetMacro(SdfMaximumDepth, int);
  ///@}

  ///@{
  /**
   * Polynomial degree limit per octree leaf, in [1, 10] (else an error).
   * Default 6.
   */
  vtkSetMacro(SdfMaximumDegree, int);
  vtkGetMacro(SdfMaximumDegree, int);
  ///@}

  ///@{
  /**
   * Refuse to sample (an error, empty output) more particles than this (the
   * blue-noise sampler: when the sampled volume over (2r)^3 exceeds this).
   * At least 1, else an error. Default 250 million.
   */
  vtkSetMacro(MaximumParticles, vtkIdType);
  vtkGetMacro(MaximumParticles, vtkIdType);
  ///@}

  ///@{
  /**
   * Number of threads; 0 (default) uses all available ones. Does not change
   * the output. More than are available: as many as are, with a warning
   * (field data ThreadsUsed); negative: an error.
   */
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Obstacles on input port 1: closed meshes no particle may enter or come
   * closer to than SurfaceClearance * r.
   */
  void AddObstacleConnection(vtkAlgorithmOutput* output);
  void AddObstacleData(vtkDataObject* data);
  void RemoveAllObstacles();
  int GetNumberOfObstacles();
  ///@}

  /**
   * Signed distance fields this filter has built (mesh and obstacles); the
   * cache keeps it unchanged while only sampling parameters change.
   */
  vtkGetMacro(SdfBuilds, vtkIdType);

  /**
   * Signed distance fields built in this process by anyone
   * (leaven::SignedDistanceField::buildCount()).
   */
  static vtkIdType GetProcessSdfBuildCount();

protected:
  /// Two input ports and the domain's and field options' defaults; the
  /// subclass sets MaximumParticles and NumberOfThreads from its core options' defaults.
  vtkLeavenVolumeAlgorithm();
  ~vtkLeavenVolumeAlgorithm() override;

  /// Port 1: optional, repeatable vtkDataSet obstacles.
  int FillInputPortInformation(int port, vtkInformation* info) override;

  /// Checks the input, builds or reuses the fields, then calls Sample().
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

#ifndef __VTK_WRAP__
  /// The core field options these properties stand for.
  leaven::SdfOptions MakeSdfOptions();

  /// Radius (resolved when automatic, against the mesh of \p fields),
  /// SurfaceClearance, Invert and BoxPadding into a sampler's core options
  /// (they carry the leaven::VolumeDomainOptions fields). Without \p fields
  /// (checking options before any input is read), an automatic Radius stands
  /// as 1 once its sign is checked.
  template<class Options>
  void CopyDomainOptions(Options& options, const leaven::filters::VolumeFields* fields) const
  {
    options.radius = fields ? this->ResolveRadius(*fields) : this->CheckedRadius();
    options.surfaceClearance = this->SurfaceClearance;
    options.invert = this->Invert != 0;
    options.boxPadding = this->BoxPadding;
  }

  /// The radius r in the prepared frame: Radius, or the automatic one.
  double ResolveRadius(const leaven::filters::VolumeFields& fields) const;
  /// Radius, or 1 when automatic. \throw leaven::InvalidInput when negative or not finite.
  double CheckedRadius() const;

  /**
   * The subclass's work: sample the mesh's field (obstacles and frame map in
   * \p fields) into \p output, reporting on \p progress. Runs inside
   * leaven::filters::RunReportingErrors().
   */
  virtual int Sample(const leaven::filters::VolumeFields& fields, vtkPolyData* output,
    const leaven::Progress& progress) = 0;

  /// True for a sampler that samples its piece of space when the pipeline
  /// asks for pieces (VolumeFields::piece of pieces); false (the default):
  /// piece 0 samples everything, the other pieces stay empty.
  virtual bool SamplesInPieces() const
  {
    return false;
  }

  /// The subclass's core validateOptions() on its options: \throw
  /// leaven::InvalidInput for one out of range; returns the warnings.
  /// RequestData() calls it before reading any input.
  virtual std::vector<std::string> ValidateOptions() = 0;

  /// Field data: SurfaceClearance, Invert, BoxPadding, SdfTolerance ...
  /// NumberOfThreads, ThreadsUsed, Obstacles.
  void AddFieldOptionFields(vtkFieldData* fd, const leaven::filters::VolumeFields& fields);
  /// Field data: SdfRebuilt, SdfBuilds, SdfLeaves, SdfCoefficients, SecondsSdf.
  void AddFieldResultFields(vtkFieldData* fd, const leaven::filters::VolumeFields& fields);
#endif

  double Radius;
  double SurfaceClearance;
  vtkTypeBool Invert;
  double BoxPadding;
  double SdfTolerance;
  int SdfMaximumDepth;
  int SdfMaximumDegree;
  vtkIdType MaximumParticles = 0; // set by the subclass
  int NumberOfThreads = 0;        // set by the subclass
  vtkIdType SdfBuilds = 0;

private:
  vtkLeavenVolumeAlgorithm(const vtkLeavenVolumeAlgorithm&) = delete;
  void operator=(const vtkLeavenVolumeAlgorithm&) = delete;

  struct Caches;
  std::unique_ptr<Caches> FieldCaches;
};

#endif
