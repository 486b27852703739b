#include "vtkLeavenFieldCache.h"

#include "vtkDataSet.h"

#include <chrono>
#include <new>
#include <utility>

namespace leaven
{
namespace filters
{

//------------------------------------------------------------------------------
bool SameField(const SdfOptions& a, const SdfOptions& b)
{
  // Every member of SdfOptions but `threads`: keep this list complete when
  // the options grow, or a changed option would not rebuild the field.
  return a.tolerance == b.tolerance && a.maximumDepth == b.maximumDepth &&
         a.maximumDegree == b.maximumDegree && a.padding == b.padding &&
         a.maximumCoefficients == b.maximumCoefficients && a.memoryLimit == b.memoryLimit &&
         a.initialDegree == b.initialDegree && a.farFieldSlope == b.farFieldSlope &&
         a.sign == b.sign && a.windingNumberBeta == b.windingNumberBeta &&
         a.continuity == b.continuity && a.continuityPenalty == b.continuityPenalty &&
         a.continuityGradientWeight == b.continuityGradientWeight &&
         a.boundSafety == b.boundSafety && a.boundRefinement == b.boundRefinement;
}

//------------------------------------------------------------------------------
bool FieldCache::SamePreparation(const Key& a, const Key& b)
{
  if (a.mapped != b.mapped)
  {
    return false;
  }
  if (a.mapped)
  {
    return a.toPrepared.scale == b.toPrepared.scale &&
           a.toPrepared.translation == b.toPrepared.translation;
  }
  return a.preparation.normalize == b.preparation.normalize &&
         a.preparation.scale == b.preparation.scale;
}

//------------------------------------------------------------------------------
bool FieldCache::SameKey(const Key& a, const Key& b)
{
  return a.object == b.object && a.mtime == b.mtime && SamePreparation(a, b) &&
         SameField(a.options, b.options);
}

//------------------------------------------------------------------------------
bool FieldCache::Holds(
  vtkDataSet* input, const PreparationOptions& preparation, const SdfOptions& options) const
{
  Key key;
  key.preparation = preparation;
  return this->Entry.field && input && this->CachedKey.object == input &&
         this->CachedKey.mtime == input->GetMTime() && SamePreparation(key, this->CachedKey) &&
         SameField(options, this->CachedKey.options);
}

//------------------------------------------------------------------------------
bool FieldCache::Fails(
  vtkDataSet* input, const PreparationOptions& preparation, const SdfOptions& options) const
{
  Key key;
  key.object = input;
  key.mtime = input ? input->GetMTime() : 0;
  key.preparation = preparation;
  key.options = options;
  return this->Failure && input && SameKey(key, this->FailedKey);
}

//------------------------------------------------------------------------------
const CachedField& FieldCache::Get(vtkDataSet* input, vtkAlgorithm* self,
  const PreparationOptions& preparation, const SdfOptions& options, const Progress& progress,
  const std::string& role)
{
  Key key;
  key.object = input;
  key.mtime = input ? input->GetMTime() : 0;
  key.preparation = preparation;
  key.options = options;
  return this->Update(input, self, key, progress, role);
}

//------------------------------------------------------------------------------
const CachedField& FieldCache::GetMapped(vtkDataSet* input, vtkAlgorithm* self,
  const AxisAlignedMap& toPrepared, const SdfOptions& options, const Progress& progress,
  const std::string& role)
{
  Key key;
  key.object = input;
  key.mtime = input ? input->GetMTime() : 0;
  key.mapped = true;
  key.toPrepared = toPrepared;
  key.options = options;
  return this->Update(input, self, key, progress, role);
}

//------------------------------------------------------------------------------
void FieldCache::Clear()
{
  this->Entry = CachedField();
  this->CachedKey = Key();
}

//------------------------------------------------------------------------------
const CachedField& FieldCache::Update(vtkDataSet* input, vtkAlgorithm* self, const Key& key,
  const Progress& progress, const std::string& role)
{
  const bool sameOptions = this->Entry.field && SameField(key.options, this->CachedKey.options);
  if (sameOptions && input && key.object == this->CachedKey.object &&
      key.mtime == this->CachedKey.mtime && SamePreparation(key, this->CachedKey))
  {
    this->Entry.rebuilt = false;
    return this->Entry;
  }
  if (this->Failure && input && SameKey(key, this->FailedKey))
  {
    std::rethrow_exception(this->Failure); // nothing changed since it failed
  }
  this->Failure = nullptr;
  try
  {
    return this->Build(input, self, key, progress, role);
  }
  catch (const Aborted&)
  {
    throw; // an abort is no failure: the next request builds
  }
  catch (const Error&)
  {
    this->FailedKey = key;
    this->Failure = std::current_exception();
    throw;
  }
  catch (const std::bad_alloc&)
  {
    this->FailedKey = key;
    this->Failure = std::current_exception();
    throw;
  }
}

//------------------------------------------------------------------------------
const CachedField& FieldCache::Build(vtkDataSet* input, vtkAlgorithm* self, const Key& key,
  const Progress& progress, const std::string& role)
{
  ++this->Attempts;
  const bool sameOptions = this->Entry.field && SameField(key.options, this->CachedKey.options);
  const auto start = std::chrono::steady_clock::now();
  InputMesh mesh = ToCoreMesh(input, self, role);
  if (mesh.mesh.triangles.empty())
  {
    this->Clear();
    this->Entry.input = std::move(mesh);
    return this->Entry;
  }
  PreparedMesh prepared;
  if (key.mapped)
  {
    prepared.mesh = mesh.mesh;
    prepared.toPrepared = key.toPrepared;
    for (Vec3& v : prepared.mesh.vertices)
    {
      v = key.toPrepared.apply(v);
    }
  }
  else
  {
    prepared = prepareMesh(mesh.mesh, key.preparation);
  }

  // The same geometry and options give the same field, whatever changed the MTime.
  const bool sameGeometry = sameOptions && hashMesh(prepared.mesh) == this->Entry.field->meshHash();
  if (!sameGeometry)
  {
    this->Clear(); // release the old field before building the new one; stays empty on a throw
    this->Entry.field =
      std::make_shared<const SignedDistanceField>(prepared.mesh, key.options, progress);
    ++this->Builds;
  }
  this->Entry.rebuilt = !sameGeometry;
  this->Entry.bounds = mesh.mesh.bounds();
  this->Entry.input = std::move(mesh);
  this->Entry.toPrepared = prepared.toPrepared;
  this->Entry.seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  this->CachedKey = key;
  return this->Entry;
}

} // namespace filters
} // namespace leaven
