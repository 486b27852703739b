/**
 * @class   vtkVolumeGridSampler
 * @brief   fills the inside of a closed triangle mesh with particles on a lattice
 *
 * vtkVolumeGridSampler wraps leaven::sampleVolumeGrid(), the paper's grid
 * volume sampling (Algorithm 2) made exact: particles of radius Radius (r) sit
 * on a lattice whose nearest-neighbour distance is exactly 2r, and a lattice
 * point is kept exactly when its clearance passes: inside the mesh and at
 * least SurfaceClearance * r from its surface (touching counts), decided
 * with exact point-triangle distances near the surface and the robust sign
 * elsewhere. By default (SdfTolerance 0) no hp-adaptive field is built at
 * all: the signed distance "field" is only its exact oracles (the distance
 * tree, the pseudonormals or the winding number). A positive SdfTolerance
 * builds the octree, whose values then settle some sides; the output is the
 * same either way.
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
 * in the OutputFrame, ordered by lattice index), point arrays "Radius" (float,
 * r in the output frame) and, with ComputeSignedDistance, "SignedDistance"
 * (float, the exact signed distance to the mesh at the particle, negative
 * inside; in the output frame when its map is uniform), and field data with every parameter, the
 * particle count, the sampled volume, the volume per particle of the lattice and the implied
 * density ratio count * volumePerParticle / volume, the lattice's cell and anchor, query counts and
 * timings. For an open mesh (its sign may change away from the surface: inside follows the
 * generalized winding number) every lattice point is decided on its own, which is slower;
 * PointByPoint records it.
 *
 * The signed distance fields (mesh and obstacles) are cached
 * (leaven::filters::FieldCache): they are built again only when an input
 * changes (its MTime, and then only if the prepared mesh is not the same), or
 * the preparation or a field option (SdfTolerance, SdfMaximumDepth,
 * SdfMaximumDegree) changes; not when Radius, Lattice, SurfaceClearance,
 * Invert, BoxPadding, LatticeOrigin, ComputeSignedDistance, MaximumParticles,
 * OutputFrame or NumberOfThreads do. GetSdfBuilds() counts the builds.
 *
 * An object thinner than the lattice needs gives an empty output and a
 * warning; invalid parameters (a non-positive Scale, too many particles) are
 * errors. The output does not depend on NumberOfThreads. Progress is reported
 * as ProgressEvent; setting AbortExecute stops the run at the next report with
 * an empty output (VTK 9.2 leaves the flag set: clear it before the next run).
 */

#ifndef vtkVolumeGridSampler_h
#define vtkVolumeGridSampler_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkLeavenVolumeAlgorithm.h"

#ifndef __VTK_WRAP__
namespace leaven
{
struct VolumeGridOptions;
}
#endif

class LEAVENFILTERS_EXPORT vtkVolumeGridSampler : public vtkLeavenVolumeAlgorithm
{
public:
  static vtkVolumeGridSampler* New();
  vtkTypeMacro(vtkVolumeGridSampler, vtkLeavenVolumeAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Lattices whose nearest-neighbour distance is 2r.
  enum Lattices
  {
    SIMPLE_CUBIC = 0,          ///< spacing 2r, the paper's grid
    BODY_CENTERED_CUBIC = 1,   ///< 2 points per cube of side 4r / sqrt(3)
    FACE_CENTERED_CUBIC = 2,   ///< 4 points per cube of side 2 sqrt(2) r (densest)
    HEXAGONAL_CLOSE_PACKED = 3 ///< ABAB layers along z (densest)
  };

  /// Where the lattice is anchored.
  enum LatticeOrigins
  {
    BOUNDING_BOX = 0, ///< at the sampling box's minimum corner
    WORLD = 1         ///< at the prepared frame's origin (shared by objects sampled separately)
  };

  ///@{
  /**
   * The lattice (another value is an error). Default SIMPLE_CUBIC.
   */
  vtkSetMacro(Lattice, int);
  vtkGetMacro(Lattice, int);
  void SetLatticeToSimpleCubic() { this->SetLattice(SIMPLE_CUBIC); }
  void SetLatticeToBodyCenteredCubic() { this->SetLattice(BODY_CENTERED_CUBIC); }
  void SetLatticeToFaceCenteredCubic() { this->SetLattice(FACE_CENTERED_CUBIC); }
  void SetLatticeToHexagonalClosePacked() { this->SetLattice(HEXAGONAL_CLOSE_PACKED); }
  const char* GetLatticeAsString() const;
  ///@}

  ///@{
  /**
   * BOUNDING_BOX (default) or WORLD anchoring of the lattice (another value
   * is an error).
   */
  vtkSetMacro(LatticeOrigin, int);
  vtkGetMacro(LatticeOrigin, int);
  void SetLatticeOriginToBoundingBox() { this->SetLatticeOrigin(BOUNDING_BOX); }
  void SetLatticeOriginToWorld() { this->SetLatticeOrigin(WORLD); }
  const char* GetLatticeOriginAsString() const;
  ///@}

  ///@{
  /**
   * Add the point array "SignedDistance": each particle's exact signed
   * distance to the mesh. The particles do not depend on it; computing it
   * searches the exact distance of every particle, which takes longer than
   * the sampling. Default off.
   */
  vtkSetMacro(ComputeSignedDistance, vtkTypeBool);
  vtkGetMacro(ComputeSignedDistance, vtkTypeBool);
  vtkBooleanMacro(ComputeSignedDistance, vtkTypeBool);
  ///@}

  // SdfTolerance (here 0 by default: no octree), SdfMaximumDepth, SdfMaximumDegree,
  // MaximumParticles, NumberOfThreads, the obstacles and GetSdfBuilds(): see
  // vtkLeavenVolumeAlgorithm.

protected:
  vtkVolumeGridSampler();
  ~vtkVolumeGridSampler() override;

#ifndef __VTK_WRAP__
  /// The core sampling options these properties stand for, on \p fields
  /// (the resolved radius, the obstacles and the frame map); without them
  /// (null: checking options before any input is read) an automatic radius
  /// stands as 1.
  leaven::VolumeGridOptions MakeOptions(const leaven::filters::VolumeFields* fields);
  /// Samples the mesh's field (see vtkLeavenVolumeAlgorithm::Sample()).
  int Sample(const leaven::filters::VolumeFields& fields, vtkPolyData* output,
    const leaven::Progress& progress) override;
  std::vector<std::string> ValidateOptions() override;
#endif
  /// In pieces (distributed under MPI): each samples a slab of lattice
  /// planes along z; in piece order they are the one-piece output.
  bool SamplesInPieces() const override
  {
    return true;
  }

  int Lattice;
  int LatticeOrigin;
  vtkTypeBool ComputeSignedDistance;

private:
  vtkVolumeGridSampler(const vtkVolumeGridSampler&) = delete;
  void operator=(const vtkVolumeGridSampler&) = delete;
};

#endif
