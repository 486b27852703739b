/**
 * @file   vtkLeavenMeshConversion.h
 * @brief  the one place where Leaven filters convert between VTK and the core
 *
 * Internal to the Leaven::Filters module (neither wrapped nor installed):
 * every Leaven filter's RequestData is "convert, call, convert", and all the
 * converting lives here so that the filters agree on it:
 *
 * - ToCoreMesh(): any vtkDataSet -> leaven::TriangleMesh, remembering which
 *   input cell each triangle came from;
 * - MakePreparationOptions() / MakeOutputFrame(): the shared mesh-preparation
 *   properties of vtkLeavenAlgorithm -> core options;
 * - MakeProgress(): a leaven::Progress driving UpdateProgress()/CheckAbort();
 * - SetPointsAndVertices(), Add*(): output points, point arrays, field data;
 * - RunReportingErrors(): turns core exceptions into VTK errors.
 */

#ifndef vtkLeavenMeshConversion_h
#define vtkLeavenMeshConversion_h

#include "mesh/MeshPreparation.h"
#include "mesh/TriangleMesh.h"
#include "sph/ParticleVolume.h"
#include "support/Errors.h"
#include "support/Progress.h"

#include "vtkType.h"

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkDataSet;
class vtkFieldData;
class vtkLeavenAlgorithm;
class vtkPolyData;

namespace leaven
{
namespace filters
{

/// A core mesh made from VTK input, plus what it takes to map results back.
struct InputMesh
{
  TriangleMesh mesh;                 ///< only the points that triangles use, welded, renumbered
  std::vector<vtkIdType> sourceCell; ///< input cell of each triangle of mesh
  vtkIdType vertexCells = 0;         ///< vertex / poly-vertex cells ignored
  vtkIdType lineCells = 0;           ///< line / poly-line cells ignored
  vtkIdType degenerateCells = 0;     ///< polygons and strips with fewer than 3 points, ignored
  vtkIdType fannedPolygons = 0;      ///< polygons ear cutting failed on, fan-triangulated instead
  vtkIdType weldedVertices = 0;      ///< points merged into an earlier one (leaven::cleanMesh())
  vtkIdType collapsedTriangles = 0;  ///< triangles the weld left without area, removed
  vtkIdType duplicateTriangles = 0;  ///< repeats of an earlier triangle, same orientation, removed
  vtkIdType oppositeTriangles =
    0;                           ///< repeats of an earlier triangle, opposite orientation, removed
  bool extractedSurface = false; ///< the input was not polydata; its surface was used
};

/**
 * Converts \p input to a core triangle mesh. Polydata polygons are
 * triangulated (ear cutting, as vtkTriangleFilter does) and strips decomposed;
 * vertex and line cells are ignored with a warning. Any other dataset goes
 * through vtkDataSetSurfaceFilter first, and sourceCell then names the input
 * cell each surface face belongs to. Triangles with a repeated point id (as
 * strips use for stitching) have no area and are dropped. Then the mesh is
 * cleaned (leaven::cleanMesh()): points closer than leaven::kWeldTolerance
 * times the bounding-box diagonal are welded (readers such as ParaView's OBJ
 * reader split a point per face corner), and triangles that repeat an earlier
 * one (either orientation) are removed with a warning.
 * Warnings are reported on \p self, and they and errors begin with \p role
 * ("the input", "obstacle 2"); points are named by their input ids.
 * \throw leaven::InvalidInput for non-finite coordinates or too many points.
 */
InputMesh ToCoreMesh(vtkDataSet* input, vtkAlgorithm* self, const std::string& role = "the input");

/// \p message with "<role>: " in front, unless it begins so already.
inline std::string WithContext(const std::string& role, const char* message)
{
  const std::string text(message);
  return text.compare(0, role.size() + 2, role + ": ") == 0 ? text : role + ": " + text;
}

/**
 * Runs \p body; a leaven::Error it throws is thrown again, of the same type,
 * with its message prefixed by "<role>: " (leaven::Aborted passes unchanged).
 */
template<class Body>
void RunWithContext(const std::string& role, Body&& body)
{
  try
  {
    body();
  }
  catch (const Aborted&)
  {
    throw;
  }
  catch (const LimitExceeded& e)
  {
    throw LimitExceeded(WithContext(role, e.what()));
  }
  catch (const InvalidInput& e)
  {
    throw InvalidInput(WithContext(role, e.what()));
  }
  catch (const OutOfMemory& e)
  {
    throw OutOfMemory(WithContext(role, e.what()));
  }
  catch (const Error& e)
  {
    throw Error(WithContext(role, e.what()));
  }
}

/// NormalizeMesh and Scale of \p self as core options.
PreparationOptions MakePreparationOptions(vtkLeavenAlgorithm* self);
/// OutputFrame of \p self as the core's enum.
leaven::OutputFrame MakeOutputFrame(vtkLeavenAlgorithm* self);

/// MemoryLimit of \p self in bytes for the core options (0 = the default).
/// \throw leaven::InvalidInput for a negative or non-finite MemoryLimit.
std::uint64_t MakeMemoryLimit(vtkLeavenAlgorithm* self);

/// Reports each of \p warnings (from a core validateOptions()) on \p self.
void ReportWarnings(vtkAlgorithm* self, const std::vector<std::string>& warnings);

/// Bytes SetPointsAndVertices() allocates per point: double coordinates and a
/// vertex cell (offset and connectivity).
constexpr std::size_t kPointAndVertexBytes = 3 * sizeof(double) + 2 * sizeof(vtkIdType);

/// \throw leaven::OutOfMemory: "out of memory: could not allocate <what> (<bytes>)".
[[noreturn]] void ThrowAllocationFailure(const char* what, double bytes);

/**
 * Gives \p array \p tuples tuples of \p components values in memory
 * allocated here, not by VTK: a failed VTK allocation aborts the process in
 * this ParaView build, this one throws leaven::OutOfMemory naming \p what and
 * the bytes, so the filter reports an error and an empty output. Returns the
 * first value (uninitialised).
 */
template<class Array>
typename Array::ValueType* AllocateArray(
  Array* array, vtkIdType tuples, int components, const char* what)
{
  using Value = typename Array::ValueType;
  const double count = static_cast<double>(tuples) * components;
  void* memory = count > 0 && count * sizeof(Value) < 9.0e18
                   ? std::malloc(static_cast<std::size_t>(count) * sizeof(Value))
                   : nullptr;
  if (count > 0 && !memory)
  {
    ThrowAllocationFailure(what, count * sizeof(Value));
  }
  array->SetNumberOfComponents(components);
  if (count > 0)
  {
    array->SetArray(
      static_cast<Value*>(memory), static_cast<vtkIdType>(count), 0, Array::VTK_DATA_ARRAY_FREE);
  }
  else
  {
    array->SetNumberOfTuples(0);
  }
  return count > 0 ? static_cast<Value*>(memory) : nullptr;
}

/// A progress that calls self->UpdateProgress() and asks the core to stop
/// (leaven::Aborted) as soon as self->CheckAbort() is true.
Progress MakeProgress(vtkAlgorithm* self);

/// Sets double-precision points and one vertex cell per point on \p output.
void SetPointsAndVertices(vtkPolyData* output, const std::vector<Vec3>& positions);
/// Adds a 3-component float point array and makes it the point normals.
void AddPointNormals(vtkPolyData* output, const char* name, const std::vector<Vec3>& normals);
/// Adds a float point array holding \p value at every point.
void AddConstantPointArray(vtkPolyData* output, const char* name, float value);
/**
 * The two size arrays every sampler writes, in the output frame, with one
 * meaning each: "Radius", the radius of the simulation particle the sampling
 * is meant for, and "Spacing", the guaranteed minimum distance between two
 * centres (spheres of diameter Spacing touch without overlapping).
 */
void AddParticleSizeArrays(vtkPolyData* output, double radius, double spacing);
/// Adds a double point array with one value per point.
void AddPointArray(vtkDataSet* output, const char* name, const std::vector<double>& values);
/**
 * Adds what a simulator reads per particle: the point array "Volume" and, when
 * \p restDensity > 0, "Mass" = restDensity * Volume (both double), with field
 * data saying how they were made: VolumeMethod, VolumeKernel,
 * VolumeSmoothingLength and VolumeSupport (output frame's lengths, 0 for a
 * lattice), VolumeSum, RestDensity, SecondsVolume, and for blue noise
 * VolumeTarget, VolumeRawSum, VolumeFirstLayer and VolumeFirstLayerFactor.
 */
void AddParticleVolumes(vtkPolyData* output, const ParticleVolumes& volumes, double restDensity,
  const AxisAlignedMap& toPrepared, OutputFrame frame);
/// Adds an int point array: for each point, the input cell of core triangle triangles[i].
void AddSourceCellArray(vtkPolyData* output, const char* name,
  const std::vector<std::int32_t>& triangles, const InputMesh& input);

///@{
/// Field-data records: one tuple each, so a saved file says how it was made.
void AddField(vtkFieldData* fd, const char* name, double value);
void AddField(vtkFieldData* fd, const char* name, long long value);
void AddField(vtkFieldData* fd, const char* name, const std::string& value);
void AddField(vtkFieldData* fd, const char* name, const Vec3& value);
/// A 64-bit integer array with one tuple per value (a histogram, for instance).
void AddFieldValues(vtkFieldData* fd, const char* name, const std::vector<long long>& values);
///@}

/// Records the preparation properties of \p self, the map input -> prepared
/// frame and the input's counts (triangles, vertices, welded vertices,
/// duplicate triangles removed), plus the library version.
void RecordPreparation(vtkFieldData* fd, vtkLeavenAlgorithm* self, const AxisAlignedMap& toPrepared,
  const InputMesh& input);

/**
 * Handles an exception thrown while a filter ran: leaven::Aborted empties
 * \p output and returns 1 (an abort is not an error; the executive marks the
 * output as aborted); leaven::Error, std::bad_alloc and other std::exception
 * become vtkErrorMacro messages and return 0.
 */
int ReportException(vtkAlgorithm* self, vtkDataObject* output, std::exception_ptr error);

/// Runs \p body (which returns RequestData's result) and maps exceptions
/// through ReportException().
template<class Body>
int RunReportingErrors(vtkAlgorithm* self, vtkDataObject* output, Body&& body)
{
  try
  {
    return body();
  }
  catch (...)
  {
    return ReportException(self, output, std::current_exception());
  }
}

} // namespace filters
} // namespace leaven

#endif
