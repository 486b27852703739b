/// \file SdfFile.cxx
/// SignedDistanceField::save() and load(): the field in a binary file, so that
/// a build is paid once per mesh and set of options.
///
/// Format (native byte order, little-endian on the supported machines):
////   magic[8] version:u32 meshHash:u64
////   options, stats (fixed fields), bounds, domain, orientation
////   octree: root size, counts, depth; nodes; degrees; bounds; coefficients
////   magic[8] again as a trailer.

#include "sdf/SdfFieldData.h"
#include "support/Errors.h"

#include <cstring>
#include <istream>
#include <ostream>
#include <vector>

namespace leaven {

using namespace sdf;

namespace {

constexpr char kMagic[8] = {'L', 'V', 'N', 'S', 'D', 'F', '\r', '\n'};
constexpr std::uint32_t kFormatVersion = 2; // 2: exact fields, signJumpsOffSurface

template <class T> void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T> void putVector(std::ostream& out, const std::vector<T>& v) {
  put<std::uint64_t>(out, v.size());
  if (!v.empty())
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T> T get(std::istream& in) {
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(T)))
    throw InvalidInput("SDF file: truncated");
  return v;
}
template <class T> std::vector<T> getVector(std::istream& in, std::uint64_t limit) {
  const auto n = get<std::uint64_t>(in);
  if (n > limit)
    throw InvalidInput("SDF file: corrupt array length");
  std::vector<T> v(n);
  if (n && !in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw InvalidInput("SDF file: truncated");
  return v;
}
void putBox(std::ostream& out, const Box3& b) {
  for (int a = 0; a < 3; ++a)
    put(out, b.min()[a]);
  for (int a = 0; a < 3; ++a)
    put(out, b.max()[a]);
}
Box3 getBox(std::istream& in) {
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a)
    lo[a] = get<double>(in);
  for (int a = 0; a < 3; ++a)
    hi[a] = get<double>(in);
  return Box3(lo, hi);
}

} // namespace

void SignedDistanceField::save(std::ostream& out) const {
  const Impl& d = *impl_;
  out.write(kMagic, sizeof kMagic);
  put(out, kFormatVersion);
  put(out, d.hash);
  const SdfOptions& o = d.options;
  put(out, o.tolerance);
  put<std::int32_t>(out, o.maximumDepth);
  put<std::int32_t>(out, o.maximumDegree);
  put(out, o.padding);
  put<std::uint64_t>(out, o.maximumCoefficients);
  put<std::int32_t>(out, o.threads);
  put<std::int32_t>(out, o.initialDegree);
  put(out, o.farFieldSlope);
  put<std::int32_t>(out, static_cast<std::int32_t>(o.sign));
  put(out, o.windingNumberBeta);
  put<std::uint8_t>(out, o.continuity);
  put(out, o.continuityPenalty);
  put(out, o.continuityGradientWeight);
  put(out, o.boundSafety);
  put(out, o.boundRefinement);
  const SdfStats& s = d.stats;
  for (std::uint64_t v : {s.leaves, s.coefficients, s.bytes, s.suspectTriangles, s.distanceQueries, s.windingQueries,
                          s.pRefinements, s.hRefinements, s.trimmedLeaves, s.leavesAboveTarget, s.unboundedLeaves})
    put(out, v);
  putVector<std::uint64_t>(out, std::vector<std::uint64_t>(s.degreeHistogram.begin(), s.degreeHistogram.end()));
  put<std::int32_t>(out, s.depthReached);
  put<std::int32_t>(out, static_cast<std::int32_t>(s.sign));
  put<std::uint8_t>(out, s.budgetReached);
  put<std::int32_t>(out, s.continuityIterations);
  for (double v : {s.buildSeconds, s.jumpBefore, s.jumpAfter, s.maximumFiniteBound, s.secondsRefinement,
                   s.secondsContinuity, s.secondsBounds})
    put(out, v);
  putBox(out, d.bounds);
  putBox(out, d.domain);
  put(out, d.orientation);
  put<std::uint8_t>(out, d.exactOnly);
  put<std::uint8_t>(out, s.signJumpsOffSurface);
  const Octree& t = d.tree;
  for (int a = 0; a < 3; ++a)
    put(out, t.origin[a]);
  put(out, t.rootSize);
  for (int a = 0; a < 3; ++a)
    put<std::int32_t>(out, t.rootCount[a]);
  put<std::int32_t>(out, t.depthReached);
  putVector(out, t.nodes);
  putVector(out, t.degree);
  putVector(out, t.bound);
  putVector(out, t.coefficients);
  out.write(kMagic, sizeof kMagic);
  if (!out)
    throw InvalidInput("SDF file: write failed");
}

SignedDistanceField SignedDistanceField::load(std::istream& in, const TriangleMesh& mesh) {
  char magic[sizeof kMagic];
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw InvalidInput("SDF file: not a Leaven signed distance field (bad magic)");
  const auto version = get<std::uint32_t>(in);
  if (version != kFormatVersion)
    throw InvalidInput("SDF file: format version " + std::to_string(version) + ", expected " +
                       std::to_string(kFormatVersion));
  const auto hash = get<std::uint64_t>(in);
  if (hash != hashMesh(mesh))
    throw InvalidInput("SDF file: built for another mesh (hash mismatch)");

  SignedDistanceField field;
  Impl& d = *field.impl_;
  d.hash = hash;
  SdfOptions& o = d.options;
  o.tolerance = get<double>(in);
  o.maximumDepth = get<std::int32_t>(in);
  o.maximumDegree = get<std::int32_t>(in);
  o.padding = get<double>(in);
  o.maximumCoefficients = get<std::uint64_t>(in);
  o.threads = get<std::int32_t>(in);
  o.initialDegree = get<std::int32_t>(in);
  o.farFieldSlope = get<double>(in);
  o.sign = static_cast<SignChoice>(get<std::int32_t>(in));
  o.windingNumberBeta = get<double>(in);
  o.continuity = get<std::uint8_t>(in) != 0;
  o.continuityPenalty = get<double>(in);
  o.continuityGradientWeight = get<double>(in);
  o.boundSafety = get<double>(in);
  o.boundRefinement = get<double>(in);
  validateOptions(o);
  SdfStats& s = d.stats;
  for (std::size_t* v :
       {&s.leaves, &s.coefficients, &s.bytes, &s.suspectTriangles, &s.distanceQueries, &s.windingQueries,
        &s.pRefinements, &s.hRefinements, &s.trimmedLeaves, &s.leavesAboveTarget, &s.unboundedLeaves})
    *v = get<std::uint64_t>(in);
  const auto histogram = getVector<std::uint64_t>(in, kMaxDegree + 1);
  s.degreeHistogram.assign(histogram.begin(), histogram.end());
  s.depthReached = get<std::int32_t>(in);
  const auto sign = get<std::int32_t>(in);
  if (sign != static_cast<std::int32_t>(SignMethod::PseudoNormal) &&
      sign != static_cast<std::int32_t>(SignMethod::WindingNumber))
    throw InvalidInput("SDF file: unknown sign method");
  s.sign = static_cast<SignMethod>(sign);
  s.budgetReached = get<std::uint8_t>(in) != 0;
  s.continuityIterations = get<std::int32_t>(in);
  for (double* v : {&s.buildSeconds, &s.jumpBefore, &s.jumpAfter, &s.maximumFiniteBound, &s.secondsRefinement,
                    &s.secondsContinuity, &s.secondsBounds})
    *v = get<double>(in);
  d.bounds = getBox(in);
  d.domain = getBox(in);
  d.orientation = get<double>(in);
  d.exactOnly = get<std::uint8_t>(in) != 0;
  s.signJumpsOffSurface = get<std::uint8_t>(in) != 0;
  if (d.exactOnly != (o.tolerance == 0.0))
    throw InvalidInput("SDF file: corrupt exact-field flag");
  Octree& t = d.tree;
  for (int a = 0; a < 3; ++a)
    t.origin[a] = get<double>(in);
  t.rootSize = get<double>(in);
  for (int a = 0; a < 3; ++a) {
    t.rootCount[a] = get<std::int32_t>(in);
    if (!d.exactOnly && (t.rootCount[a] < 1 || t.rootCount[a] > kMaxRootsPerAxis))
      throw InvalidInput("SDF file: corrupt root grid");
  }
  t.depthReached = get<std::int32_t>(in);
  s.rootCellSize = t.rootSize;
  s.rootCells = t.rootCount;
  constexpr std::uint64_t limit = std::uint64_t(1) << 40;
  t.nodes = getVector<std::int32_t>(in, limit);
  t.degree = getVector<std::uint8_t>(in, limit);
  t.bound = getVector<double>(in, limit);
  t.coefficients = getVector<double>(in, limit);
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw InvalidInput("SDF file: missing trailer (truncated or corrupt)");

  if (d.exactOnly) { // no octree
    if (!t.nodes.empty() || !t.degree.empty() || !t.bound.empty() || !t.coefficients.empty())
      throw InvalidInput("SDF file: corrupt tree");
    d.prepareOracles(mesh);
    return field;
  }
  // Consistency of the tree: every node index and coefficient range in bounds.
  const std::size_t leaves = t.degree.size();
  const std::size_t roots = static_cast<std::size_t>(t.rootCount[0]) * t.rootCount[1] * t.rootCount[2];
  if (t.bound.size() != 8 * leaves || t.nodes.size() < roots)
    throw InvalidInput("SDF file: corrupt tree");
  for (std::int32_t v : t.nodes)
    if ((v >= 0 && static_cast<std::size_t>(v) + 8 > t.nodes.size()) ||
        (v < 0 && static_cast<std::size_t>(-1 - static_cast<std::int64_t>(v)) >= leaves))
      throw InvalidInput("SDF file: corrupt tree");
  t.offset.resize(leaves + 1);
  std::uint64_t offset = 0;
  for (std::size_t l = 0; l < leaves; ++l) {
    if (t.degree[l] > kMaxDegree)
      throw InvalidInput("SDF file: corrupt degree");
    t.offset[l] = offset;
    offset += coefficientCount(t.degree[l]);
  }
  t.offset[leaves] = offset;
  if (offset != t.coefficients.size())
    throw InvalidInput("SDF file: coefficient count does not match the degrees");
  d.prepareOracles(mesh);
  return field;
}

} // namespace leaven
