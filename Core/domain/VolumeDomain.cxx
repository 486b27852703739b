#include "domain/VolumeDomain.h"

#include "support/Errors.h"
#include "support/Validation.h"

#include <atomic>
#include <cmath>
#include <string>

namespace leaven {

namespace {

using Mask = VolumeDomain::ConstraintMask;

constexpr Mask kWalls = 1;       // invert: the padded box's walls
constexpr int kFirstMeshBit = 1; // bit 1: the mesh; bits 2..63: obstacles
constexpr std::size_t kMaximumObstacles = 62;
/// A sphere touching the surface counts as clear; this relative slack absorbs
/// the rounding of lattice positions and of the distance computation.
constexpr double kTouchSlack = 1e-9;

enum class Verdict { Pass, Fail, Undecided };

/// One closed surface a point must be inside of (the mesh, normal mode) or
/// outside of (the mesh inverted, an obstacle), with the clearance.
struct SurfaceConstraint {
  const SignedDistanceField* field = nullptr;
  bool wantInside = true;
  /// wantInside: a passing point lies in the mesh bounds shrunk by the
  /// clearance (a ray to the nearest bounding face leaves the mesh first).
  /// !wantInside: a point outside the bounds grown by the clearance passes.
  Box3 box;
  /// The field found no sign change away from the surface: the signed
  /// distance is 1-Lipschitz, so one exact query can decide a box.
  bool lipschitz = true;
};

} // namespace

struct VolumeDomain::Impl {
  const SignedDistanceField* field = nullptr;
  VolumeDomainOptions options;
  Box3 samplingBox;
  Box3 wallPass;                           // invert: where the walls' clearance is met
  std::vector<SurfaceConstraint> surfaces; // [0] the mesh, then the obstacles
  double t = 0.0;                          // enforced clearance; 0 with signOnly
  bool signOnly = false;
  double volume = 0.0;
  mutable std::atomic<std::size_t> exactQueries{0};

  /// The signed distance over a box lies in [lo, hi]; what does that decide?
  Verdict verdict(bool wantInside, double lo, double hi) const {
    if (wantInside) {
      if (signOnly ? hi < 0.0 : hi <= -t)
        return Verdict::Pass;
      if (signOnly ? lo > 0.0 : lo > -t)
        return Verdict::Fail;
    } else {
      if (signOnly ? lo > 0.0 : lo >= t)
        return Verdict::Pass;
      if (signOnly ? hi < 0.0 : hi < t)
        return Verdict::Fail;
    }
    return Verdict::Undecided;
  }

  /// Cheap box-only decision (no distance query).
  Verdict boxVerdict(const SurfaceConstraint& s, const Box3& box) const {
    if (s.wantInside)
      return intersects(s.box, box) ? Verdict::Undecided : Verdict::Fail;
    // An open mesh's inside (winding number >= 1/2) may bulge out of its bounds.
    return !s.lipschitz || intersects(s.box, box) ? Verdict::Undecided : Verdict::Pass;
  }

  /// The memo's entry whose surface-free ball holds p, if any.
  const SideMemo::Entry* memoSide(const SurfaceConstraint& s, const Vec3& p, const SideMemo* memo) const {
    if (memo)
      for (const SideMemo::Entry& e : memo->entries_)
        if (e.field == s.field && (p - e.centre).squaredNorm() < e.radius2)
          return &e;
    return nullptr;
  }

  /// The robust side of p, through \p memo: \p clear is the radius of a
  /// ball around p the surface does not enter, \p c p's closest point if
  /// known. A closed surface's side holds in all of that ball; an open one's
  /// as far as the winding number's gradient bound shows
  /// (SignedDistanceField::exactInside()). \p holds, if given, receives the
  /// radius of a ball around p over which the side is known to hold, found
  /// afresh (not from the memo, so that it does not depend on the memo).
  bool sideOf(const SurfaceConstraint& s, const Vec3& p, double clear, const MeshDistance::Closest* c, SideMemo* memo,
              double* holds = nullptr) const {
    using Entry = SideMemo::Entry;
    if (const Entry* e = holds ? nullptr : memoSide(s, p, memo))
      return e->inside;
    double within = clear;
    bool inside = false;
    if (s.lipschitz)
      inside = c ? s.field->exactInside(p, *c) : s.field->exactInside(p);
    else if (memo || holds)
      inside = s.field->exactInside(p, clear, within);
    else
      inside = s.field->exactInside(p);
    if (holds)
      *holds = within;
    if (memo && within > 0.0) {
      const double r = within * (1.0 - kTouchSlack); // a hair inside: rounding of the distance
      memo->entries_[memo->next_] = Entry{s.field, p, r * r, inside};
      memo->next_ = (memo->next_ + 1) % static_cast<int>(memo->entries_.size());
    }
    return inside;
  }

  /// The memo's last closest point on s's mesh when it was found near p
  /// (within a few clearances), else nullptr.
  const MeshDistance::Closest* hintFor(const SurfaceConstraint& s, const Vec3& p, const SideMemo* memo) const {
    if (!memo || memo->hintField_ != s.field ||
        !((p - memo->hintPoint_).squaredNorm() < kHintReach * kHintReach * t * t))
      return nullptr;
    return &memo->hint_;
  }
  MeshDistance::Closest closest(const SurfaceConstraint& s, const Vec3& p, SideMemo* memo) const {
    const MeshDistance::Closest* hint = hintFor(s, p, memo);
    const MeshDistance::Closest c = hint ? s.field->exact().closest(p, *hint) : s.field->exact().closest(p);
    if (memo) {
      memo->hintField_ = s.field;
      memo->hintPoint_ = p;
      memo->hint_ = c;
    }
    return c;
  }
  static constexpr double kHintReach = 8.0; ///< in clearances

  /// Decision from the SDF at the box centre, its error bound and the box's
  /// half diagonal (the signed distance of a closed mesh is 1-Lipschitz).
  Verdict fieldVerdict(const SurfaceConstraint& s, const Vec3& centre, double halfDiagonal, SideMemo* memo) const {
    // An open surface's signed distance may jump inside a box (across a
    // hole): there the field's value decides points only.
    if (!s.lipschitz && halfDiagonal > 0.0)
      return openVerdict(s, centre, halfDiagonal, memo);
    double e = 0.0;
    const double v = s.field->valueAndBound(centre, e); // e may be +infinity: undecided
    const double slack = e + halfDiagonal;
    const Verdict byField = verdict(s.wantInside, v - slack, v + slack);
    if (byField != Verdict::Undecided || !(halfDiagonal > 0.0))
      return byField;
    // The exact signed distance at the centre decides the box unless the
    // threshold lies within the half diagonal of it; skip the query when the
    // field already shows that it does.
    const double threshold = signOnly ? 0.0 : (s.wantInside ? -t : t);
    if (std::abs(v - threshold) + e < halfDiagonal)
      return Verdict::Undecided;
    exactQueries.fetch_add(1, std::memory_order_relaxed);
    const MeshDistance::Closest c = closest(s, centre, memo);
    const double u = std::sqrt(c.squaredDistance);
    if (!signOnly && u + halfDiagonal < t)
      return Verdict::Fail; // all of the box is closer than the clearance, on either side
    const double d = sideOf(s, centre, u, &c, memo) ? -u : u;
    return verdict(s.wantInside, d - halfDiagonal, d + halfDiagonal);
  }

  /// fieldVerdict() for a surface whose sign may change off it (an open
  /// mesh): the exact distance at the centre bounds the distance over the
  /// box (1-Lipschitz), and the side is the centre's wherever it is shown to
  /// hold over the whole box, a box the surface does not enter.
  Verdict openVerdict(const SurfaceConstraint& s, const Vec3& centre, double halfDiagonal, SideMemo* memo) const {
    exactQueries.fetch_add(1, std::memory_order_relaxed);
    const MeshDistance::Closest c = closest(s, centre, memo);
    const double u = std::sqrt(c.squaredDistance);
    if (!signOnly && u + halfDiagonal < t)
      return Verdict::Fail; // all of the box is closer than the clearance, on either side
    if (!(u > halfDiagonal))
      return Verdict::Undecided; // the surface may cross the box
    double holds = 0.0;
    const bool inside = sideOf(s, centre, u, &c, memo, &holds);
    if (holds < halfDiagonal)
      return Verdict::Undecided;
    const double d = inside ? -u : u;
    return verdict(s.wantInside, d - halfDiagonal, d + halfDiagonal);
  }

  /// The exact decision for a point: exact distance, robust sign.
  /// A triangle closer than the clearance fails the point whatever its side,
  /// which a bounded sphere query tells more cheaply than a closest point;
  /// otherwise the side decides: from the field where its bound keeps the
  /// value clear of zero, else from the robust sign.
  bool exactPass(const SurfaceConstraint& s, const Vec3& p, SideMemo* memo) const {
    exactQueries.fetch_add(1, std::memory_order_relaxed);
    if (signOnly)
      return s.field->exactInside(p) == s.wantInside;
    const MeshDistance::Closest* hint = hintFor(s, p, memo);
    if (hint ? s.field->exact().anyWithin(p, t, *hint) : s.field->exact().anyWithin(p, t))
      return false;
    double e = 0.0;
    const double v = s.field->valueAndBound(p, e);
    if (std::abs(v) > e)
      return (v < 0.0) == s.wantInside;
    // No triangle within t of p. The pseudonormal sign needs p's closest point;
    // found from the memo's, it also serves as the next hint.
    if (s.field->stats().sign == SignMethod::PseudoNormal && !memoSide(s, p, memo)) {
      const MeshDistance::Closest c = closest(s, p, memo);
      return sideOf(s, p, t, &c, memo) == s.wantInside;
    }
    return sideOf(s, p, t, nullptr, memo) == s.wantInside;
  }
};

void validateOptions(const VolumeDomainOptions& options) {
  requirePositive("Radius", options.radius);
  requireNonNegative("SurfaceClearance", options.surfaceClearance);
  requireNonNegative("BoxPadding", options.boxPadding);
  if (options.obstacles.size() > kMaximumObstacles)
    throw InvalidInput("at most " + std::to_string(kMaximumObstacles) + " obstacles are supported (got " +
                       std::to_string(options.obstacles.size()) + "); merge them into fewer meshes");
  for (const auto& o : options.obstacles)
    if (!o)
      throw InvalidInput("an obstacle's signed distance field is missing (null)");
}

VolumeDomain::VolumeDomain(const SignedDistanceField& field, const VolumeDomainOptions& options)
    : impl_(std::make_shared<Impl>()) {
  validateOptions(options);

  Impl& d = *impl_;
  d.field = &field;
  d.options = options;
  d.signOnly = options.surfaceClearance == 0.0;
  d.t = d.signOnly ? 0.0 : options.surfaceClearance * options.radius * (1.0 - kTouchSlack);

  const Box3& bounds = field.meshBounds();
  d.samplingBox = options.invert ? grown(bounds, options.boxPadding * options.radius) : bounds;
  d.wallPass = grown(d.samplingBox, -d.t);

  // Inside a closed mesh, a point at least t from the surface is at least t
  // from the bounding faces; an open mesh's inside is only cut to its bounds
  // (the sampling box).
  const bool closed = !field.stats().signJumpsOffSurface;
  d.surfaces.push_back({&field, !options.invert, grown(bounds, options.invert ? d.t : (closed ? -d.t : 0.0)), closed});
  for (const auto& o : options.obstacles)
    d.surfaces.push_back({o.get(), false, grown(o->meshBounds(), d.t), !o->stats().signJumpsOffSurface});

  const double meshVolume = field.exact().mesh().enclosedVolume();
  d.volume = options.invert ? d.samplingBox.volume() - meshVolume : meshVolume;
}

VolumeDomain::ConstraintMask VolumeDomain::allConstraints() const {
  const Mask surfaces = impl_->surfaces.size() >= 63 ? ~Mask(0) >> 1 : ((Mask(1) << impl_->surfaces.size()) - 1);
  return (surfaces << kFirstMeshBit) | (impl_->options.invert ? kWalls : 0);
}

bool VolumeDomain::contains(const Vec3& p) const {
  return contains(p, allConstraints());
}
bool VolumeDomain::contains(const Vec3& p, SideMemo& memo) const {
  return contains(p, allConstraints(), &memo);
}

bool VolumeDomain::contains(const Vec3& p, ConstraintMask pending, SideMemo* memo) const {
  const Impl& d = *impl_;
  if ((pending & kWalls) && !containsPoint(d.wallPass, p))
    return false;
  pending &= ~kWalls;
  // Box tests, then SDF values, then (only if still needed) exact queries.
  for (std::size_t i = 0; i < d.surfaces.size(); ++i) {
    const Mask bit = Mask(1) << (kFirstMeshBit + i);
    if (!(pending & bit))
      continue;
    const Verdict v = d.boxVerdict(d.surfaces[i], Box3(p, p));
    if (v == Verdict::Fail)
      return false;
    if (v == Verdict::Pass)
      pending &= ~bit;
  }
  for (std::size_t i = 0; i < d.surfaces.size(); ++i) {
    const Mask bit = Mask(1) << (kFirstMeshBit + i);
    if (!(pending & bit))
      continue;
    const Verdict v = d.fieldVerdict(d.surfaces[i], p, 0.0, memo);
    if (v == Verdict::Fail)
      return false;
    if (v == Verdict::Pass)
      pending &= ~bit;
  }
  for (std::size_t i = 0; i < d.surfaces.size(); ++i)
    if ((pending & (Mask(1) << (kFirstMeshBit + i))) && !d.exactPass(d.surfaces[i], p, memo))
      return false;
  return true;
}

VolumeDomain::Region VolumeDomain::classify(const Box3& box) const {
  ConstraintMask pending = allConstraints();
  return classify(box, pending);
}

VolumeDomain::Region VolumeDomain::classify(const Box3& box, SideMemo& memo) const {
  ConstraintMask pending = allConstraints();
  return classify(box, pending, &memo);
}

VolumeDomain::Region VolumeDomain::classify(const Box3& box, ConstraintMask& pending, SideMemo* memo) const {
  const Impl& d = *impl_;
  if (pending & kWalls) {
    if (containsBox(d.wallPass, box))
      pending &= ~kWalls;
    else if (!intersects(d.wallPass, box))
      return Region::Outside;
  }
  for (std::size_t i = 0; i < d.surfaces.size(); ++i) {
    const Mask bit = Mask(1) << (kFirstMeshBit + i);
    if (!(pending & bit))
      continue;
    const Verdict v = d.boxVerdict(d.surfaces[i], box);
    if (v == Verdict::Fail)
      return Region::Outside;
    if (v == Verdict::Pass)
      pending &= ~bit;
  }
  const Vec3 centre = box.center();
  const double halfDiagonal = 0.5 * box.diagonal().norm();
  for (std::size_t i = 0; i < d.surfaces.size(); ++i) {
    const Mask bit = Mask(1) << (kFirstMeshBit + i);
    if (!(pending & bit))
      continue;
    const Verdict v = d.fieldVerdict(d.surfaces[i], centre, halfDiagonal, memo);
    if (v == Verdict::Fail)
      return Region::Outside;
    if (v == Verdict::Pass)
      pending &= ~bit;
  }
  return pending ? Region::Mixed : Region::Inside;
}

const Box3& VolumeDomain::samplingBox() const {
  return impl_->samplingBox;
}
const Box3& VolumeDomain::wallBox() const {
  return impl_->wallPass;
}
const VolumeDomainOptions& VolumeDomain::options() const {
  return impl_->options;
}
const SignedDistanceField& VolumeDomain::field() const {
  return *impl_->field;
}
std::size_t VolumeDomain::exactQueries() const {
  return impl_->exactQueries.load(std::memory_order_relaxed);
}
double VolumeDomain::clearance() const {
  return impl_->t;
}
double VolumeDomain::volume() const {
  return impl_->volume;
}

} // namespace leaven
