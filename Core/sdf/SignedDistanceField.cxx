/// \file SignedDistanceField.cxx
/// The field's construction (options, sign rule, oracles, then the octree of
/// SdfBuilder.cxx unless the field is exact) and its queries. The file format
/// is in SdfFile.cxx, the data both share in SdfFieldData.h.

#include "sdf/SignedDistanceField.h"

#include "sdf/SdfFieldData.h"
#include "support/Errors.h"
#include "support/Parallel.h"
#include "support/Stopwatch.h"
#include "support/Validation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace leaven {

using namespace sdf;

namespace {
std::atomic<std::size_t> gBuildCount{0};
} // namespace

std::vector<std::string> validateOptions(const SdfOptions& o, const std::string& prefix) {
  std::vector<std::string> warnings;
  const std::string internal = "SdfOptions::";
  requireInInterval(prefix + "Tolerance", o.tolerance, 0.0, 1.0); // 0: an exact field, no octree
  requireInRange(prefix + "MaximumDepth", o.maximumDepth, 0, kMaxDepth);
  requireInRange(prefix + "MaximumDegree", o.maximumDegree, 1, kMaxDegree);
  requireInRange(internal + "initialDegree", o.initialDegree, 1, o.maximumDegree);
  requireNonNegative(prefix + "Padding", o.padding);
  requireAtLeast(internal + "maximumCoefficients",
                 static_cast<long long>(std::min<std::size_t>(o.maximumCoefficients, std::size_t(1) << 62)), 1);
  requireNonNegative(internal + "farFieldSlope", o.farFieldSlope);
  requireInRange(internal + "sign", static_cast<long long>(o.sign), 0, 2);
  requirePositive(internal + "windingNumberBeta", o.windingNumberBeta);
  requirePositive(internal + "continuityPenalty", o.continuityPenalty);
  requireNonNegative(internal + "continuityGradientWeight", o.continuityGradientWeight);
  requireNonNegative(internal + "boundRefinement", o.boundRefinement);
  requireInInterval(internal + "boundSafety", o.boundSafety, 1.0, std::numeric_limits<double>::max());
  checkThreads("NumberOfThreads", o.threads, warnings);
  return warnings;
}

SignedDistanceField::SignedDistanceField() : impl_(std::make_unique<Impl>()) {}

SignedDistanceField::SignedDistanceField(const TriangleMesh& mesh, const SdfOptions& options, const Progress& progress)
    : impl_(std::make_unique<Impl>()) {
  const auto start = Clock::now();
  validateOptions(options);
  if (mesh.triangles.empty())
    throw InvalidInput("the mesh has no triangles");
  Impl& d = *impl_;
  d.options = options;
  d.hash = hashMesh(mesh);
  d.bounds = mesh.bounds();
  const MeshReport report = validateMesh(mesh);
  const bool exactOnly = options.tolerance == 0.0; // an exact field's build is these checks and the oracles
  progress.report(exactOnly ? 0.5 : 0.02);
  switch (options.sign) {
  case SignChoice::Automatic:
    d.stats.sign = report.isCleanClosed() ? SignMethod::PseudoNormal : SignMethod::WindingNumber;
    break;
  case SignChoice::PseudoNormal:
    d.stats.sign = SignMethod::PseudoNormal;
    break;
  case SignChoice::WindingNumber:
    d.stats.sign = SignMethod::WindingNumber;
    break;
  }
  d.orientation = report.signedVolume < 0.0 ? -1.0 : 1.0;
  d.exactOnly = exactOnly;
  d.prepareOracles(mesh); // throws InvalidInput when no triangle has an area
  gBuildCount.fetch_add(1, std::memory_order_relaxed);
  progress.report(exactOnly ? 0.95 : 0.04);

  if (d.exactOnly) {
    d.domain = paddedBox(d.bounds, options.padding);
    d.tree.origin = d.domain.min();
    d.tree.rootSize = 0.0;
    d.tree.rootCount = {0, 0, 0};
    d.stats.signJumpsOffSurface = d.stats.sign == SignMethod::WindingNumber && report.unbalancedEdges > 0;
  } else {
    const SuspectTriangles suspect = findSuspectTriangles(mesh, report); // only the octree's sign shortcuts need them
    d.stats.suspectTriangles = suspect.count;
    withThreads(options.threads, [&] { buildOctree(d, suspect, progress); });
  }

  SdfStats& st = d.stats;
  const Octree& t = d.tree;
  st.leaves = t.leafCount();
  st.coefficients = t.coefficients.size();
  st.bytes = t.nodes.size() * sizeof(std::int32_t) +
             st.leaves * (sizeof(std::uint8_t) + sizeof(std::uint64_t) + 8 * sizeof(double)) +
             st.coefficients * sizeof(double);
  st.degreeHistogram.assign(options.maximumDegree + 1, 0);
  for (std::uint8_t p : t.degree)
    ++st.degreeHistogram[p];
  st.depthReached = t.depthReached;
  st.rootCellSize = t.rootSize;
  st.rootCells = t.rootCount;
  for (std::size_t l = 0; l < st.leaves; ++l) {
    const double b = *std::max_element(t.bound.begin() + 8 * l, t.bound.begin() + 8 * l + 8);
    if (std::isinf(b))
      ++st.unboundedLeaves;
    else
      st.maximumFiniteBound = std::max(st.maximumFiniteBound, b);
  }
  if (!d.exactOnly)
    st.signJumpsOffSurface = st.unboundedLeaves > 0;
  st.buildSeconds = secondsSince(start);
  progress.report(1.0);
}

SignedDistanceField::~SignedDistanceField() = default;
SignedDistanceField::SignedDistanceField(SignedDistanceField&&) noexcept = default;
SignedDistanceField& SignedDistanceField::operator=(SignedDistanceField&&) noexcept = default;

double SignedDistanceField::value(const Vec3& p) const {
  return impl_->evaluate(p, nullptr, nullptr);
}
double SignedDistanceField::value(const Vec3& p, Vec3& gradient) const {
  return impl_->evaluate(p, &gradient, nullptr);
}
double SignedDistanceField::valueAndBound(const Vec3& p, double& bound) const {
  return impl_->evaluate(p, nullptr, &bound);
}

double SignedDistanceField::errorBound(const Vec3& p) const {
  const Impl& d = *impl_;
  if (!p.allFinite())
    return std::numeric_limits<double>::infinity();
  if (d.exactOnly || !containsPoint(d.domain, p))
    return 0.0;
  Vec3 xi;
  double size;
  const std::int32_t leaf = d.tree.locate(p, xi, size);
  return d.tree.bound[8 * static_cast<std::size_t>(leaf) + Octree::octant(xi)];
}

void SignedDistanceField::values(const std::vector<Vec3>& points, std::vector<double>& out) const {
  out.resize(points.size());
  withThreads(impl_->options.threads, [&] {
    parallelFor(
        0, points.size(),
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i)
            out[i] = impl_->evaluate(points[i], nullptr, nullptr);
        },
        1024);
  });
}

double SignedDistanceField::exactSignedDistance(const Vec3& p) const {
  if (!p.allFinite())
    return std::numeric_limits<double>::quiet_NaN();
  return impl_->signedFrom(p, impl_->distance->closest(p), nullptr);
}

bool SignedDistanceField::exactInside(const Vec3& p) const {
  const Impl& d = *impl_;
  if (!p.allFinite())
    return false;
  if (d.stats.sign == SignMethod::WindingNumber)
    return d.windingInside(p);
  return d.pseudoInside(p, d.distance->closest(p));
}

bool SignedDistanceField::exactInside(const Vec3& p, const MeshDistance::Closest& c) const {
  return p.allFinite() && impl_->inside(p, c);
}

bool SignedDistanceField::exactInside(const Vec3& p, double surfaceFree, double& holdsWithin) const {
  const Impl& d = *impl_;
  holdsWithin = 0.0;
  if (!p.allFinite())
    return false;
  if (d.stats.sign == SignMethod::PseudoNormal) {
    holdsWithin = surfaceFree;
    return d.pseudoInside(p, d.distance->closest(p));
  }
  const bool inside = d.windingInside(p);
  if (d.winding->unbalancedEdges() == 0) {
    holdsWithin = surfaceFree;
    return inside;
  }
  // |w(q) - w(p)| <= |q - p| * gradientBound over a surface-free ball; keep w
  // on p's side of 1/2 with kWindingSlack to spare for the approximation.
  constexpr double kWindingSlack = 0.05;
  const double w = d.orientation * (*d.winding)(p);
  const double margin = std::abs(w - 0.5) - kWindingSlack;
  if (!(surfaceFree > 0.0) || !(margin > 0.0) || (w >= 0.5) != inside)
    return inside;
  const double gradient = d.winding->gradientBound(p, surfaceFree);
  holdsWithin = gradient * surfaceFree <= margin ? surfaceFree : margin / gradient;
  return inside;
}

const Box3& SignedDistanceField::domain() const {
  return impl_->domain;
}
const Box3& SignedDistanceField::meshBounds() const {
  return impl_->bounds;
}
const SdfStats& SignedDistanceField::stats() const {
  return impl_->stats;
}
const SdfOptions& SignedDistanceField::options() const {
  return impl_->options;
}
const MeshDistance& SignedDistanceField::exact() const {
  return *impl_->distance;
}
std::uint64_t SignedDistanceField::meshHash() const {
  return impl_->hash;
}
bool SignedDistanceField::isExact() const {
  return impl_->exactOnly;
}
double SignedDistanceField::orientation() const {
  return impl_->orientation;
}
const sdf::PseudoNormals* SignedDistanceField::pseudoNormals() const {
  return impl_->pseudo.get();
}
std::size_t SignedDistanceField::buildCount() {
  return gBuildCount.load();
}

void sampleOnGrid(const SignedDistanceField& field, const GridPoints& grid, double valueFactor,
                  const Vec3& gradientFactor, double* values, double* gradients, const Progress& progress) {
  const std::int64_t nx = grid.count[0], ny = grid.count[1], nz = grid.count[2];
  parallelForWithProgress(
      static_cast<std::size_t>(nx * ny * nz),
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t id = begin; id < end; ++id) {
          const auto n = static_cast<std::int64_t>(id);
          const Vec3 p = grid.origin + grid.spacing * Vec3(static_cast<double>(grid.first[0] + n % nx),
                                                           static_cast<double>(grid.first[1] + (n / nx) % ny),
                                                           static_cast<double>(grid.first[2] + n / (nx * ny)));
          Vec3 df;
          const double value = field.value(p, df);
          values[id] = valueFactor * value;
          const Vec3 dg = valueFactor * df.cwiseProduct(gradientFactor);
          gradients[3 * id] = dg.x();
          gradients[3 * id + 1] = dg.y();
          gradients[3 * id + 2] = dg.z();
        }
      },
      progress, 256);
}

} // namespace leaven
