#pragma once
/// \file VolumeDomain.h
/// Where volume particles of radius r may go, decided exactly: inside the mesh
/// (or, inverted, between the mesh and a padded box) with a clearance from the
/// surface, and clear of every obstacle. The SDF only accelerates: a point whose
/// SDF value lies within the SDF's error bound of a threshold is decided with
/// the exact distance and the robust sign.
///
/// Shared by the grid and the blue-noise volume samplers.

#include "sdf/SignedDistanceField.h"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace leaven {

struct VolumeDomainOptions {
  double radius = 0.02;          ///< particle radius r (prepared frame)
  double surfaceClearance = 1.0; ///< keep SDF < -surfaceClearance * r (0: centre inside)
  bool invert = false;           ///< sample between the mesh and the padded box instead
  double boxPadding = 1.0;       ///< invert: bounding box grown by boxPadding * r on each side
  /// Closed meshes (in the same prepared frame) no particle may enter or come
  /// closer to than surfaceClearance * r.
  std::vector<std::shared_ptr<const SignedDistanceField>> obstacles;
};

/// \throw InvalidInput naming Radius (finite, > 0), SurfaceClearance or
/// BoxPadding (finite, >= 0), a null obstacle, or more than 62 obstacles.
void validateOptions(const VolumeDomainOptions& options);

class VolumeDomain {
public:
  /// Keeps a reference to \p field (which must outlive the domain) and shares
  /// the obstacles. Copies share one exact-query counter.
  /// \pre the meshes are closed: the robust sign is then constant away from the
  /// surface, which block classification relies on (1-Lipschitz signed distance).
  /// For a field whose sign may change away from the surface (an open mesh:
  /// SdfStats::signJumpsOffSurface) classify() only uses the field's bounds,
  /// and (normal mode) points outside the mesh bounds do not pass.
  /// \throw InvalidInput for a non-positive radius, a negative clearance or
  /// padding, a null obstacle, or more than 62 obstacles.
  VolumeDomain(const SignedDistanceField& field, const VolumeDomainOptions& options);

  /// Sides already computed by one caller, for its next nearby queries. A
  /// closed surface's side is constant in any ball the surface does not
  /// enter, so a point in such a ball around a point of known side takes that
  /// side without a robust-sign evaluation (a winding number, or a closest
  /// point). It also keeps the last closest point, to start nearby exact
  /// queries from. The answers are the same with or without a memo. Not shared
  /// between threads: one per task, kept over coherent (nearby) queries.
  class SideMemo {
  private:
    friend class VolumeDomain;
    struct Entry {
      const SignedDistanceField* field = nullptr;
      Vec3 centre = Vec3::Zero();
      double radius2 = -1.0; ///< squared radius of the surface-free ball
      bool inside = false;
    };
    std::array<Entry, 8> entries_{}; // a ring, most recent at next_ - 1
    int next_ = 0;
    /// The last closest point found on a field's mesh: a start for the next
    /// nearby exact query (a tight first bound, no search for a start).
    const SignedDistanceField* hintField_ = nullptr;
    Vec3 hintPoint_ = Vec3::Zero();
    MeshDistance::Closest hint_;
  };

  /// Exact decision for one point.
  bool contains(const Vec3& p) const;
  bool contains(const Vec3& p, SideMemo& memo) const;

  enum class Region { Inside, Outside, Mixed };
  /// Conservative classification of a box: Inside means every point of it
  /// passes, Outside means none does, Mixed means undecided. From the SDF at
  /// the box centre (value, error bound, half diagonal: the signed distance
  /// of a closed mesh is 1-Lipschitz) and, when that cannot decide but the
  /// exact value could, one exact query at the centre.
  Region classify(const Box3& box) const;
  Region classify(const Box3& box, SideMemo& memo) const;

  /// The box cells are laid over: the mesh bounds (normal) or the padded box (invert).
  const Box3& samplingBox() const;
  /// Invert: where the padded box's walls leave the clearance (samplingBox()
  /// shrunk by clearance(); equal to it when the clearance is 0).
  const Box3& wallBox() const;
  const VolumeDomainOptions& options() const;
  const SignedDistanceField& field() const;

  /// Exact-distance fallbacks taken so far (for statistics).
  std::size_t exactQueries() const;

  /// \name Constraint-wise queries, for hierarchical callers
  /// A point passes when it passes every constraint: the walls of the padded
  /// box (invert only), the mesh, and each obstacle. A caller that has shown a
  /// box passes some constraints everywhere hands the remaining ones down to
  /// the box's children, so they are not queried again.
  ///@{
  using ConstraintMask = std::uint64_t;
  /// Every constraint of this domain (at most 62 obstacles).
  ConstraintMask allConstraints() const;
  /// classify() for the constraints in \p pending only; on return \p pending
  /// holds those the box is Mixed for (empty when Inside; unspecified when Outside).
  Region classify(const Box3& box, ConstraintMask& pending, SideMemo* memo = nullptr) const;
  /// contains() for the constraints in \p pending only.
  bool contains(const Vec3& p, ConstraintMask pending, SideMemo* memo = nullptr) const;
  ///@}

  /// The clearance actually enforced, in the prepared frame:
  /// surfaceClearance * r * (1 - 1e-9). A sphere that touches the surface
  /// counts as clear; the relative 1e-9 absorbs the rounding of lattice
  /// positions, so that e.g. a box whose sides are multiples of 2r is filled
  /// exactly. 0 when surfaceClearance is 0 (the centre-inside rule).
  double clearance() const;
  /// Volume of the sampled region without obstacles: the mesh's enclosed
  /// volume, or (invert) the padded box's minus the mesh's. O(T), computed once.
  double volume() const;

private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

} // namespace leaven
