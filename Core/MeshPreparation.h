#pragma once
/// \file MeshPreparation.h
/// Mesh preparation as in the paper: optionally normalise (centre the bounding
/// box at the origin and scale uniformly so its longest side is 1), then scale
/// uniformly or per axis. Samplers work in this "prepared" frame and can map
/// their output back to the input's own units.

#include "TriangleMesh.h"

#include <string>

namespace leaven {

struct PreparationOptions {
  bool normalize = true;      ///< centre and scale so the longest bounding-box side is 1
  Vec3 scale = Vec3::Ones();  ///< per-axis factor applied after normalisation (all > 0)
};

/// Where sampler output is expressed.
enum class OutputFrame {
  Prepared,   ///< the normalised and scaled frame the sampling parameters refer to
  InputUnits  ///< mapped back to the coordinates of the input mesh
};

/// p_prepared = scale .* p_input + translation (a diagonal affine map).
struct AxisAlignedMap {
  Vec3 scale = Vec3::Ones();
  Vec3 translation = Vec3::Zero();

  Vec3 apply(const Vec3& p) const { return scale.cwiseProduct(p) + translation; }
  Vec3 invert(const Vec3& q) const { return (q - translation).cwiseQuotient(scale); }
  bool isUniform() const { return scale.x() == scale.y() && scale.y() == scale.z(); }
};

struct PreparedMesh {
  TriangleMesh mesh;         ///< in the prepared frame
  AxisAlignedMap toPrepared; ///< input frame -> prepared frame
};

/// \throw InvalidInput unless every Scale factor is finite and > 0.
void validateOptions(const PreparationOptions& options);

/// "MinimumDistance 0.02" for a length \p value in the prepared frame, with
/// its value in input units appended when \p toPrepared is not the identity
/// ("MinimumDistance 0.02 (0.5 in input units)"; after a non-uniform scale,
/// the smallest input length it can stand for).
std::string describeLength(const std::string& name, double value, const AxisAlignedMap& toPrepared);

/// \throw InvalidInput for an empty mesh, a zero-size bounding box or a scale
/// factor that is not finite and positive.
PreparedMesh prepareMesh(const TriangleMesh& input, const PreparationOptions& options);

/// Maps points from the prepared frame to \p frame, in place.
void mapToFrame(std::vector<Vec3>& points, const AxisAlignedMap& toPrepared, OutputFrame frame);

} // namespace leaven
