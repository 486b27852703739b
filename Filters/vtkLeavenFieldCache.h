/**
 * @file   vtkLeavenFieldCache.h
 * @brief  the signed distance field a Leaven filter keeps between runs
 *
 * Internal to the Leaven::Filters module (neither wrapped nor installed).
 * Building the hp-adaptive signed distance field is by far the most expensive
 * step of the filters that use one (Signed Distance Field, the volume
 * samplers), while what users change most often (a resolution, a radius, a
 * seed, Invert, the output frame) only reads the field. A FieldCache keeps
 * the field built from one input and hands it out again for as long as
 *
 * - the input data object is the same and its MTime has not changed,
 * - the preparation is the same (NormalizeMesh and Scale, or the explicit map
 *   an obstacle is placed with), and
 * - the field options are the same (every leaven::SdfOptions member but the
 *   thread count, which does not change the field).
 *
 * When the input's MTime changed (an upstream filter ran again) the mesh is
 * converted and prepared again, and the field is still kept if the prepared
 * mesh hashes the same (leaven::hashMesh) with the same options: the costly
 * build is skipped whenever the geometry did not really change.
 *
 * A build that failed (an invalid mesh, a memory budget) is remembered with
 * its key: asking again with the same key throws the same error at once,
 * without converting or building again, until the input, the preparation or
 * a field option changes. (An abort is not remembered: the next request
 * builds.)
 *
 * One FieldCache holds one field; a filter with several mesh inputs (a mesh
 * and obstacles) keeps one per input connection.
 */

#ifndef vtkLeavenFieldCache_h
#define vtkLeavenFieldCache_h

#include "mesh/MeshPreparation.h"
#include "sdf/SignedDistanceField.h"
#include "support/Progress.h"
#include "vtkLeavenMeshConversion.h"

#include "vtkType.h"

#include <cstddef>
#include <exception>
#include <memory>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataSet;

namespace leaven
{
namespace filters
{

/// A field and what it was made from.
struct CachedField
{
  /// The field, in the prepared frame; null when the input has no triangle.
  std::shared_ptr<const SignedDistanceField> field;
  InputMesh input;           ///< the converted input (counts for field data, source cells)
  Box3 bounds;               ///< bounding box of the input's triangles, in the input's coordinates
  AxisAlignedMap toPrepared; ///< input -> prepared frame
  bool rebuilt = false;      ///< true when the last Get*() call built the field
  double seconds = 0.0;      ///< wall time of the last Get*() call that converted the input
};

/// What a volume sampler samples (vtkLeavenVolumeAlgorithm::Sample()): the
/// mesh's field and the obstacles' fields, mapped into its prepared frame.
struct VolumeFields
{
  const CachedField* mesh = nullptr; ///< never null, never with a null field
  std::vector<std::shared_ptr<const SignedDistanceField>> obstacles;
  bool rebuilt = false;    ///< some field was built in this run
  double secondsSdf = 0.0; ///< field builds only, not cache hits
  int piece = 0;           ///< the piece requested downstream (a sampler that samples in pieces)
  int pieces = 1;
};

/// True when fields built with \p a and \p b are the same: every option but the thread count
/// agrees.
bool SameField(const SdfOptions& a, const SdfOptions& b);

class FieldCache
{
public:
  /**
   * The field of \p input prepared with \p preparation (leaven::prepareMesh).
   * Builds it when the cached one does not match (see the file comment),
   * reporting on \p progress; converter warnings go to \p self, beginning with
   * \p role (see ToCoreMesh()). An input without triangles gives a
   * CachedField with a null field (and empties the cache). \throw
   * leaven::InvalidInput, leaven::Aborted as the core does; the cache is then
   * empty, and the failure is remembered (see the file comment).
   */
  const CachedField& Get(vtkDataSet* input, vtkAlgorithm* self,
    const PreparationOptions& preparation, const SdfOptions& options, const Progress& progress = {},
    const std::string& role = "the input");

  /**
   * The field of \p input mapped by \p toPrepared instead of being prepared
   * on its own: an obstacle placed in another mesh's prepared frame.
   */
  const CachedField& GetMapped(vtkDataSet* input, vtkAlgorithm* self,
    const AxisAlignedMap& toPrepared, const SdfOptions& options, const Progress& progress = {},
    const std::string& role = "the input");

  /// The current entry (a null field before the first Get*()).
  const CachedField& Current() const { return this->Entry; }

  /// True when Get() with these arguments would hand out the cached field without converting the
  /// input.
  bool Holds(
    vtkDataSet* input, const PreparationOptions& preparation, const SdfOptions& options) const;

  /// True when Get() with these arguments would throw the remembered failure.
  bool Fails(
    vtkDataSet* input, const PreparationOptions& preparation, const SdfOptions& options) const;

  /// Fields this cache has built.
  std::size_t GetBuildCount() const { return this->Builds; }

  /// Builds (and conversions) this cache has tried, failed ones included.
  std::size_t GetAttemptCount() const { return this->Attempts; }

  /// Forgets the field.
  void Clear();

private:
  struct Key
  {
    const void* object = nullptr;
    vtkMTimeType mtime = 0;
    bool mapped = false;            // toPrepared given (GetMapped) rather than computed
    PreparationOptions preparation; // when !mapped
    AxisAlignedMap toPrepared;      // when mapped
    SdfOptions options;
  };
  static bool SamePreparation(const Key& a, const Key& b);
  static bool SameKey(const Key& a, const Key& b);
  const CachedField& Update(vtkDataSet* input, vtkAlgorithm* self, const Key& key,
    const Progress& progress, const std::string& role);
  const CachedField& Build(vtkDataSet* input, vtkAlgorithm* self, const Key& key,
    const Progress& progress, const std::string& role);

  Key CachedKey;
  CachedField Entry;
  std::size_t Builds = 0;
  std::size_t Attempts = 0;
  Key FailedKey;              // the key of the last failed build
  std::exception_ptr Failure; // its error; null when none is remembered
};

} // namespace filters
} // namespace leaven

#endif
