#pragma once
/// \file MeshPreparation.h
/// Mesh preparation as in the paper: optionally normalise (centre the bounding
/// box at the origin and scale uniformly so its longest side is 1), then scale
/// uniformly or per axis. Samplers work in this "prepared" frame and can map
/// their output back to the input's own units.
///
/// By default nothing is normalised and the output is in the input's units, so
/// lengths are the input's; normalisation is the paper's workflow (section 4:
/// lengths as fractions of the longest side, Table 1's d = r = 0.02).

#include "mesh/TriangleMesh.h"

#include <string>

namespace leaven {

struct PreparationOptions {
  bool normalize = false;    ///< centre and scale so the longest bounding-box side is 1
  Vec3 scale = Vec3::Ones(); ///< per-axis factor applied after normalisation (all > 0)
};

/// The paper's preparation (section 4, Table 1): normalise, then scale
/// uniformly by \p scale (bunny 2, squirrel 3, armadillo 6, dragon 12).
inline PreparationOptions normalisedPreparation(double scale = 1.0) {
  PreparationOptions options;
  options.normalize = true;
  options.scale = Vec3::Constant(scale);
  return options;
}

/// Where sampler output is expressed.
enum class OutputFrame {
  Prepared,  ///< the normalised and scaled frame the sampling parameters refer to
  InputUnits ///< mapped back to the coordinates of the input mesh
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

/// A sampler's length option set to 0 means "automatic": this fraction of the
/// longest side of the prepared mesh's bounding box (0.02 after normalisation,
/// the paper's Table 1 setting).
constexpr double kAutomaticLengthFraction = 0.02;

/// \p value when it is positive; kAutomaticLengthFraction times the longest
/// side of \p preparedBox when it is 0 (automatic).
/// \throw InvalidInput naming \p name when \p value is negative or not finite.
double resolveLength(double value, const Box3& preparedBox, const char* name);

/// Bounding box of the image of \p inputBox under \p toPrepared.
Box3 mapBox(const Box3& inputBox, const AxisAlignedMap& toPrepared);

/// The map prepareMesh() applies to a mesh whose bounding box is \p box.
/// \throw InvalidInput for a zero-size box or a bad scale factor.
AxisAlignedMap preparationMap(const Box3& box, const PreparationOptions& options);

/// \throw InvalidInput for an empty mesh, a zero-size bounding box or a scale
/// factor that is not finite and positive.
PreparedMesh prepareMesh(const TriangleMesh& input, const PreparationOptions& options);

/// Checks a volume sampler's output mapping: \throw InvalidInput unless
/// \p toPrepared has finite, positive scale factors and a finite translation,
/// or naming OutputFrame when \p frame is not one of the enumeration's values.
void validateOutputMapping(const AxisAlignedMap& toPrepared, OutputFrame frame);

/// Maps points from the prepared frame to \p frame, in place.
void mapToFrame(std::vector<Vec3>& points, const AxisAlignedMap& toPrepared, OutputFrame frame);

} // namespace leaven
