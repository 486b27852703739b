#include "mesh/MeshPreparation.h"

#include "support/Errors.h"
#include "support/Validation.h"

#include <cmath>
#include <sstream>

namespace leaven {

void validateOptions(const PreparationOptions& options) {
  if (!options.scale.allFinite() || (options.scale.array() <= 0.0).any())
    throw InvalidInput("Scale must be finite and > 0 on every axis, got (" + formatNumber(options.scale.x()) + ", " +
                       formatNumber(options.scale.y()) + ", " + formatNumber(options.scale.z()) + ")");
}

std::string describeLength(const std::string& name, double value, const AxisAlignedMap& toPrepared) {
  std::string text = name + " " + formatNumber(value);
  if (toPrepared.scale != Vec3::Ones())
    text += " (" + formatNumber(value / toPrepared.scale.maxCoeff()) + " in input units)";
  return text;
}

AxisAlignedMap preparationMap(const Box3& box, const PreparationOptions& options) {
  validateOptions(options);
  const double longest = box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
  if (!(longest > 0.0))
    throw InvalidInput("the mesh's bounding box has zero size");
  AxisAlignedMap map;
  Vec3 centre = Vec3::Zero();
  double unit = 1.0;
  if (options.normalize) {
    centre = box.center();
    unit = 1.0 / longest;
  }
  map.scale = options.scale * unit;
  map.translation = -map.scale.cwiseProduct(centre);
  return map;
}

PreparedMesh prepareMesh(const TriangleMesh& input, const PreparationOptions& options) {
  validateOptions(options);
  if (input.triangles.empty())
    throw InvalidInput("the mesh has no triangles");
  const AxisAlignedMap map = preparationMap(input.bounds(), options);
  PreparedMesh prepared{input, map};
  for (Vec3& v : prepared.mesh.vertices)
    v = map.apply(v);
  return prepared;
}

double resolveLength(double value, const Box3& preparedBox, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream message;
    message << name << " must be positive, or 0 for automatic (" << kAutomaticLengthFraction
            << " of the longest bounding-box side); got " << value;
    throw InvalidInput(message.str());
  }
  if (value > 0.0)
    return value;
  const double longest = preparedBox.isEmpty() ? 0.0 : preparedBox.sizes().maxCoeff();
  if (!(longest > 0.0))
    throw InvalidInput(std::string(name) + " is automatic, but the mesh's bounding box has zero size");
  return kAutomaticLengthFraction * longest;
}

Box3 mapBox(const Box3& inputBox, const AxisAlignedMap& toPrepared) {
  // The scale factors are positive, so the corners map to corners in order.
  return Box3(toPrepared.apply(inputBox.min()), toPrepared.apply(inputBox.max()));
}

void mapToFrame(std::vector<Vec3>& points, const AxisAlignedMap& toPrepared, OutputFrame frame) {
  if (frame == OutputFrame::Prepared)
    return;
  for (Vec3& p : points)
    p = toPrepared.invert(p);
}

void validateOutputMapping(const AxisAlignedMap& toPrepared, OutputFrame frame) {
  if (!toPrepared.scale.allFinite() || (toPrepared.scale.array() <= 0.0).any() || !toPrepared.translation.allFinite())
    throw InvalidInput("the preparation map must have finite, positive scale factors");
  requireInRange("OutputFrame", static_cast<long long>(frame), 0, 1);
}

} // namespace leaven
