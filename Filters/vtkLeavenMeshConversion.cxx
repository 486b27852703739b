#include "vtkLeavenMeshConversion.h"

#include "support/Errors.h"
#include "support/Memory.h"
#include "support/Validation.h"

#include "vtkLeavenAlgorithm.h"

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolygon.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"

#include <algorithm>
#include <limits>
#include <new>

#ifndef LEAVEN_VERSION
#define LEAVEN_VERSION "unknown"
#endif

namespace leaven
{
namespace filters
{
namespace
{

/// Collects triangles in input point ids, then renumbers the points they use.
class TriangleCollector
{
public:
  explicit TriangleCollector(vtkPoints* points)
    : Points(points)
  {
    this->Polygon->GetPointIds()->Allocate(16);
    this->Polygon->GetPoints()->SetDataTypeToDouble();
  }

  void Add(vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType cell)
  {
    if (a == b || b == c || a == c)
    {
      return; // no area: a stitching triangle of a strip or a collapsed polygon
    }
    this->Indices.insert(this->Indices.end(), { a, b, c });
    this->Cells.push_back(cell);
  }

  /// Triangulates polygon \p ids (\p n >= 3) of input cell \p cell.
  void AddPolygon(vtkIdType n, const vtkIdType* ids, vtkIdType cell, InputMesh& out)
  {
    if (n == 3)
    {
      this->Add(ids[0], ids[1], ids[2], cell);
      return;
    }
    vtkIdList* polyIds = this->Polygon->GetPointIds();
    vtkPoints* polyPoints = this->Polygon->GetPoints();
    polyIds->SetNumberOfIds(n);
    polyPoints->SetNumberOfPoints(n);
    for (vtkIdType k = 0; k < n; ++k)
    {
      polyIds->SetId(k, ids[k]);
      polyPoints->SetPoint(k, this->Points->GetPoint(ids[k]));
    }
    this->Local->Reset();
    if (this->Polygon->Triangulate(this->Local) && this->Local->GetNumberOfIds() > 0)
    {
      for (vtkIdType t = 0; t + 2 < this->Local->GetNumberOfIds(); t += 3)
      {
        this->Add(ids[this->Local->GetId(t)], ids[this->Local->GetId(t + 1)],
          ids[this->Local->GetId(t + 2)], cell);
      }
      return;
    }
    ++out.fannedPolygons; // degenerate outline: keep whatever area a fan has
    for (vtkIdType k = 1; k + 1 < n; ++k)
    {
      this->Add(ids[0], ids[k], ids[k + 1], cell);
    }
  }

  /// Decomposes a strip so that every triangle keeps the strip's orientation.
  void AddStrip(vtkIdType n, const vtkIdType* ids, vtkIdType cell)
  {
    for (vtkIdType k = 0; k + 2 < n; ++k)
    {
      if (k % 2 == 0)
      {
        this->Add(ids[k], ids[k + 1], ids[k + 2], cell);
      }
      else
      {
        this->Add(ids[k + 1], ids[k], ids[k + 2], cell);
      }
    }
  }

  /// The core mesh of the collected triangles: their points (named by their
  /// input ids in errors), welded and without duplicate triangles (cleanMesh()).
  void Finish(InputMesh& out)
  {
    const vtkIdType numPoints = this->Points ? this->Points->GetNumberOfPoints() : 0;
    std::vector<std::int64_t> remap(static_cast<std::size_t>(numPoints), -1);
    std::vector<double> xyz;
    std::vector<std::int64_t> indices, ids;
    indices.reserve(this->Indices.size());
    double p[3];
    for (vtkIdType id : this->Indices)
    {
      std::int64_t& slot = remap[static_cast<std::size_t>(id)];
      if (slot < 0)
      {
        slot = static_cast<std::int64_t>(ids.size());
        this->Points->GetPoint(id, p);
        xyz.insert(xyz.end(), { p[0], p[1], p[2] });
        ids.push_back(static_cast<std::int64_t>(id));
      }
      indices.push_back(slot);
    }
    const TriangleMesh raw = TriangleMesh::fromArrays(
      xyz.data(), ids.size(), indices.data(), indices.size() / 3, ids.data());
    MeshCleanup cleanup;
    out.mesh = cleanMesh(raw, kWeldTolerance, &cleanup);
    out.sourceCell.resize(cleanup.sourceTriangle.size());
    for (std::size_t t = 0; t < cleanup.sourceTriangle.size(); ++t)
    {
      out.sourceCell[t] = this->Cells[static_cast<std::size_t>(cleanup.sourceTriangle[t])];
    }
    out.weldedVertices = static_cast<vtkIdType>(cleanup.weldedVertices);
    out.collapsedTriangles = static_cast<vtkIdType>(cleanup.collapsedTriangles);
    out.duplicateTriangles = static_cast<vtkIdType>(cleanup.duplicateTriangles);
    out.oppositeTriangles = static_cast<vtkIdType>(cleanup.oppositeTriangles);
  }

private:
  vtkPoints* Points;
  vtkNew<vtkPolygon> Polygon;
  vtkNew<vtkIdList> Local;
  std::vector<vtkIdType> Indices;
  std::vector<vtkIdType> Cells;
};

void ConvertPolyData(vtkPolyData* input, InputMesh& out)
{
  TriangleCollector collector(input->GetPoints());
  const vtkIdType numVerts = input->GetNumberOfVerts();
  const vtkIdType numLines = input->GetNumberOfLines();
  const vtkIdType numPolys = input->GetNumberOfPolys();
  out.vertexCells = numVerts;
  out.lineCells = numLines;

  if (numPolys > 0)
  {
    auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
    vtkIdType cell = numVerts + numLines;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell)
    {
      vtkIdType n;
      const vtkIdType* ids;
      it->GetCurrentCell(n, ids);
      if (n < 3)
      {
        ++out.degenerateCells;
        continue;
      }
      collector.AddPolygon(n, ids, cell, out);
    }
  }
  if (input->GetNumberOfStrips() > 0)
  {
    auto it = vtk::TakeSmartPointer(input->GetStrips()->NewIterator());
    vtkIdType cell = numVerts + numLines + numPolys;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell)
    {
      vtkIdType n;
      const vtkIdType* ids;
      it->GetCurrentCell(n, ids);
      if (n < 3)
      {
        ++out.degenerateCells;
        continue;
      }
      collector.AddStrip(n, ids, cell);
    }
  }
  collector.Finish(out);
}

} // namespace

//------------------------------------------------------------------------------
InputMesh ToCoreMesh(vtkDataSet* input, vtkAlgorithm* self, const std::string& role)
{
  InputMesh out;
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return out;
  }

  RunWithContext(role,
    [&]
    {
      if (auto* polyData = vtkPolyData::SafeDownCast(input))
      {
        ConvertPolyData(polyData, out);
        return;
      }
      out.extractedSurface = true;
      vtkNew<vtkDataSetSurfaceFilter> surface;
      surface->SetInputData(input);
      surface->PassThroughCellIdsOn();
      surface->SetOriginalCellIdsName("vtkLeavenOriginalCellIds");
      surface->SetContainerAlgorithm(self);
      surface->Update();
      vtkPolyData* faces = surface->GetOutput();
      ConvertPolyData(faces, out);
      auto* original =
        vtkIdTypeArray::SafeDownCast(faces->GetCellData()->GetArray("vtkLeavenOriginalCellIds"));
      if (original)
      {
        for (vtkIdType& cell : out.sourceCell)
        {
          cell = original->GetValue(cell);
        }
      }
    });

  if (out.vertexCells > 0 || out.lineCells > 0)
  {
    vtkWarningWithObjectMacro(self, << role << ": ignoring " << out.vertexCells << " vertex and "
                                    << out.lineCells << " line cells: only surfaces are sampled");
  }
  if (out.degenerateCells > 0)
  {
    vtkWarningWithObjectMacro(self, << role << ": ignoring " << out.degenerateCells
                                    << " polygons or strips with fewer than 3 points");
  }
  if (out.fannedPolygons > 0)
  {
    vtkWarningWithObjectMacro(
      self, << role << ": " << out.fannedPolygons
            << " degenerate polygons could not be ear-cut and were fan-triangulated");
  }
  if (out.duplicateTriangles + out.oppositeTriangles > 0)
  {
    vtkWarningWithObjectMacro(
      self, << role << ": " << out.duplicateTriangles + out.oppositeTriangles
            << " triangles repeat an earlier one (the same three points; " << out.oppositeTriangles
            << " of them in the opposite orientation) and were removed, so that "
               "each face counts once in areas, volumes and inside tests");
  }
  if (out.collapsedTriangles > 0)
  {
    vtkWarningWithObjectMacro(
      self, << role << ": " << out.collapsedTriangles
            << " triangles have two corners closer than the weld tolerance (1e-9 "
               "of the bounding-box diagonal) and were removed");
  }
  return out;
}

//------------------------------------------------------------------------------
PreparationOptions MakePreparationOptions(vtkLeavenAlgorithm* self)
{
  PreparationOptions options;
  options.normalize = self->GetNormalizeMesh() != 0;
  const double* scale = self->GetScale();
  options.scale = Vec3(scale[0], scale[1], scale[2]);
  return options;
}

//------------------------------------------------------------------------------
leaven::OutputFrame MakeOutputFrame(vtkLeavenAlgorithm* self)
{
  return self->GetOutputFrame() == vtkLeavenAlgorithm::INPUT_UNITS ? leaven::OutputFrame::InputUnits
                                                                   : leaven::OutputFrame::Prepared;
}

//------------------------------------------------------------------------------
std::uint64_t MakeMemoryLimit(vtkLeavenAlgorithm* self)
{
  const double megabytes = self->GetMemoryLimit();
  requireNonNegative("MemoryLimit (megabytes, 0 = automatic)", megabytes);
  return static_cast<std::uint64_t>(std::min(megabytes * 1e6, 1.8e19));
}

//------------------------------------------------------------------------------
void ReportWarnings(vtkAlgorithm* self, const std::vector<std::string>& warnings)
{
  for (const std::string& warning : warnings)
  {
    vtkWarningWithObjectMacro(self, << warning);
  }
}

//------------------------------------------------------------------------------
void ThrowAllocationFailure(const char* what, double bytes)
{
  throw OutOfMemory("out of memory: could not allocate " + std::string(what) + " (" +
                    formatBytes(bytes) +
                    "), although MemoryLimit allowed it; lower MemoryLimit to what the machine "
                    "has, or coarsen the sampling");
}

//------------------------------------------------------------------------------
Progress MakeProgress(vtkAlgorithm* self)
{
  return Progress(
    [self](double fraction)
    {
      self->UpdateProgress(fraction);
      return !self->CheckAbort();
    });
}

//------------------------------------------------------------------------------
void SetPointsAndVertices(vtkPolyData* output, const std::vector<Vec3>& positions)
{
  const auto n = static_cast<vtkIdType>(positions.size());
  vtkNew<vtkDoubleArray> coordinates;
  double* xyz = AllocateArray(coordinates.Get(), n, 3, "the output points");
  for (vtkIdType i = 0; i < n; ++i)
  {
    const Vec3& p = positions[static_cast<std::size_t>(i)];
    xyz[3 * i] = p.x();
    xyz[3 * i + 1] = p.y();
    xyz[3 * i + 2] = p.z();
  }
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);
  output->SetPoints(points);

  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  vtkIdType* offset = AllocateArray(offsets.Get(), n + 1, 1, "the output's vertex cells");
  vtkIdType* point = AllocateArray(connectivity.Get(), n, 1, "the output's vertex cells");
  for (vtkIdType i = 0; i < n; ++i)
  {
    offset[i] = i;
    point[i] = i;
  }
  offset[n] = n;
  vtkNew<vtkCellArray> vertices;
  vertices->SetData(offsets, connectivity);
  output->SetVerts(vertices);
}

//------------------------------------------------------------------------------
void AddPointNormals(vtkPolyData* output, const char* name, const std::vector<Vec3>& normals)
{
  vtkNew<vtkFloatArray> array;
  array->SetName(name);
  float* values = AllocateArray(array.Get(), static_cast<vtkIdType>(normals.size()), 3, name);
  for (std::size_t i = 0; i < normals.size(); ++i)
  {
    const Vec3& n = normals[i];
    values[3 * i] = static_cast<float>(n.x());
    values[3 * i + 1] = static_cast<float>(n.y());
    values[3 * i + 2] = static_cast<float>(n.z());
  }
  output->GetPointData()->SetNormals(array);
}

//------------------------------------------------------------------------------
void AddConstantPointArray(vtkPolyData* output, const char* name, float value)
{
  vtkNew<vtkFloatArray> array;
  array->SetName(name);
  const vtkIdType n = output->GetNumberOfPoints();
  float* values = AllocateArray(array.Get(), n, 1, name);
  std::fill(values, values + n, value);
  output->GetPointData()->AddArray(array);
}

//------------------------------------------------------------------------------
void AddParticleSizeArrays(vtkPolyData* output, double radius, double spacing)
{
  AddConstantPointArray(output, "Radius", static_cast<float>(radius));
  AddConstantPointArray(output, "Spacing", static_cast<float>(spacing));
}

//------------------------------------------------------------------------------
void AddPointArray(vtkDataSet* output, const char* name, const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  output->GetPointData()->AddArray(array);
}

//------------------------------------------------------------------------------
void AddParticleVolumes(vtkPolyData* output, const ParticleVolumes& volumes, double restDensity,
  const AxisAlignedMap& toPrepared, OutputFrame frame)
{
  // Lengths map back with a uniform scale only (as the Radius array's).
  const double lengthUnit =
    frame == OutputFrame::InputUnits && toPrepared.isUniform() ? 1.0 / toPrepared.scale.x() : 1.0;
  AddPointArray(output, "Volume", volumes.volume);
  if (restDensity > 0.0)
  {
    AddPointArray(output, "Mass", particleMasses(volumes.volume, restDensity));
  }
  vtkFieldData* fd = output->GetFieldData();
  AddField(fd, "VolumeMethod", volumes.method);
  AddField(fd, "VolumeKernel", volumes.kernel.empty() ? std::string("None") : volumes.kernel);
  AddField(fd, "VolumeSmoothingLength", volumes.smoothingLength * lengthUnit);
  AddField(fd, "VolumeSupport", volumes.support * lengthUnit);
  AddField(fd, "VolumeSum", volumes.sum);
  AddField(fd, "RestDensity", restDensity);
  if (volumes.method == "SphNumberDensity")
  {
    AddField(fd, "VolumeTarget", volumes.target);
    AddField(fd, "VolumeRawSum", volumes.rawSum);
    AddField(fd, "VolumeFirstLayer", static_cast<long long>(volumes.boundaryParticles));
    AddField(fd, "VolumeFirstLayerFactor", volumes.scale);
  }
  AddField(fd, "SecondsVolume", volumes.seconds);
}

//------------------------------------------------------------------------------
void AddSourceCellArray(vtkPolyData* output, const char* name,
  const std::vector<std::int32_t>& triangles, const InputMesh& input)
{
  vtkNew<vtkIntArray> array;
  array->SetName(name);
  int* values = AllocateArray(array.Get(), static_cast<vtkIdType>(triangles.size()), 1, name);
  for (std::size_t i = 0; i < triangles.size(); ++i)
  {
    const std::int32_t t = triangles[i];
    const vtkIdType cell = (t >= 0 && static_cast<std::size_t>(t) < input.sourceCell.size())
                             ? input.sourceCell[static_cast<std::size_t>(t)]
                             : -1;
    values[i] = cell <= std::numeric_limits<int>::max() ? static_cast<int>(cell) : -1;
  }
  output->GetPointData()->AddArray(array);
}

//------------------------------------------------------------------------------
void AddField(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

void AddField(vtkFieldData* fd, const char* name, long long value)
{
  vtkNew<vtkTypeInt64Array> array;
  array->SetName(name);
  array->InsertNextValue(static_cast<vtkTypeInt64>(value));
  fd->AddArray(array);
}

void AddField(vtkFieldData* fd, const char* name, const std::string& value)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

void AddField(vtkFieldData* fd, const char* name, const Vec3& value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(3);
  array->InsertNextTuple3(value.x(), value.y(), value.z());
  fd->AddArray(array);
}

void AddFieldValues(vtkFieldData* fd, const char* name, const std::vector<long long>& values)
{
  vtkNew<vtkTypeInt64Array> array;
  array->SetName(name);
  array->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    array->SetValue(static_cast<vtkIdType>(i), static_cast<vtkTypeInt64>(values[i]));
  }
  fd->AddArray(array);
}

//------------------------------------------------------------------------------
void RecordPreparation(vtkFieldData* fd, vtkLeavenAlgorithm* self, const AxisAlignedMap& toPrepared,
  const InputMesh& input)
{
  AddField(fd, "LeavenVersion", std::string(LEAVEN_VERSION));
  AddField(fd, "Filter", std::string(self->GetClassName()));
  AddField(fd, "NormalizeMesh", static_cast<long long>(self->GetNormalizeMesh() ? 1 : 0));
  const double* scale = self->GetScale();
  AddField(fd, "Scale", Vec3(scale[0], scale[1], scale[2]));
  AddField(fd, "OutputFrame", std::string(self->GetOutputFrameAsString()));
  AddField(fd, "LengthUnit", std::string(self->GetLengthUnitAsString()));
  AddField(fd, "MemoryLimit", self->GetMemoryLimit());
  AddField(fd, "MemoryLimitBytes",
    static_cast<long long>(std::min<std::uint64_t>(
      resolveMemoryLimit(MakeMemoryLimit(self)), std::numeric_limits<long long>::max())));
  AddField(fd, "ToPreparedScale", toPrepared.scale);
  AddField(fd, "ToPreparedTranslation", toPrepared.translation);
  AddField(fd, "InputTriangles", static_cast<long long>(input.mesh.triangles.size()));
  AddField(fd, "InputVertices", static_cast<long long>(input.mesh.vertices.size()));
  AddField(fd, "InputSurfaceExtracted", static_cast<long long>(input.extractedSurface ? 1 : 0));
  AddField(fd, "InputWeldedVertices", static_cast<long long>(input.weldedVertices));
  AddField(fd, "InputDuplicateTriangles",
    static_cast<long long>(input.duplicateTriangles + input.oppositeTriangles));
}

//------------------------------------------------------------------------------
int ReportException(vtkAlgorithm* self, vtkDataObject* output, std::exception_ptr error)
{
  try
  {
    std::rethrow_exception(error);
  }
  catch (const leaven::Aborted&)
  {
    if (output)
    {
      output->Initialize();
    }
    return 1;
  }
  catch (const leaven::Error& e)
  {
    vtkErrorWithObjectMacro(self, << e.what());
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorWithObjectMacro(
      self, << "out of memory: an allocation failed although MemoryLimit allowed it; "
               "lower MemoryLimit to what the machine has, or coarsen the sampling");
  }
  catch (const std::exception& e)
  {
    vtkErrorWithObjectMacro(self, << "unexpected error: " << e.what());
  }
  catch (...)
  {
    vtkErrorWithObjectMacro(self, << "unexpected error of unknown type");
  }
  if (output)
  {
    output->Initialize();
  }
  return 0;
}

} // namespace filters
} // namespace leaven
