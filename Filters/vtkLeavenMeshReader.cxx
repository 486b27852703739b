#include "vtkLeavenMeshReader.h"

#include "mesh/MeshIO.h"
#include "support/Errors.h"
#include "vtkLeavenFileUtilities.h"

#include "vtkCellArray.h"
#include "vtkDataSet.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkErrorCode.h"
#include "vtkGenericDataObjectReader.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkObjectFactory.h"
#include "vtkPLYReader.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSTLReader.h"
#include "vtkSmartPointer.h"
#include "vtkXMLPolyDataReader.h"

#include <exception>

vtkStandardNewMacro(vtkLeavenMeshReader);

namespace
{
namespace lf = leaven::filters;

/// A failure to report: the message, without the file name prefix.
struct ReadError
{
  std::string Message;
};

/// Runs \p reader. \throw ReadError with the reader's first error.
vtkSmartPointer<vtkDataObject> RunReader(vtkAlgorithm* reader, const char* format)
{
  const lf::RunResult result = lf::RunCollectingErrors(reader,
    [reader]()
    {
      reader->Update();
      return 1;
    });
  if (!result.Ok)
  {
    throw ReadError{ std::string("not a readable ") + format + " file" +
                     (result.Message.empty() ? std::string() : ": " + result.Message) };
  }
  return reader->GetOutputDataObject(0);
}

vtkSmartPointer<vtkPolyData> ToPolyData(const leaven::TriangleMesh& mesh)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
  {
    const leaven::Vec3& p = mesh.vertices[i];
    points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
  }
  vtkNew<vtkCellArray> triangles;
  triangles->AllocateExact(static_cast<vtkIdType>(mesh.triangles.size()),
    3 * static_cast<vtkIdType>(mesh.triangles.size()));
  for (const auto& t : mesh.triangles)
  {
    const vtkIdType ids[3] = { t[0], t[1], t[2] };
    triangles->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(triangles);
  return poly;
}

/// A legacy .vtk file's dataset as polydata (its outer surface if it is another dataset).
vtkSmartPointer<vtkPolyData> LegacyToPolyData(vtkDataObject* data)
{
  if (auto* poly = vtkPolyData::SafeDownCast(data))
  {
    return poly;
  }
  auto* dataSet = vtkDataSet::SafeDownCast(data);
  if (!dataSet)
  {
    throw ReadError{ std::string("holds a ") + (data ? data->GetClassName() : "nothing") +
                     ", not a dataset with a surface" };
  }
  vtkNew<vtkDataSetSurfaceFilter> surface;
  surface->SetInputData(dataSet);
  RunReader(surface, "VTK");
  return vtkPolyData::SafeDownCast(surface->GetOutputDataObject(0));
}

/// The format's name in messages.
const char* FormatName(const std::string& ext)
{
  return ext == "obj"   ? "OBJ"
         : ext == "stl" ? "STL"
         : ext == "ply" ? "PLY"
         : ext == "vtp" ? "VTK XML polydata (.vtp)"
         : ext == "vtk" ? "legacy VTK"
                        : "OFF";
}

vtkSmartPointer<vtkPolyData> ReadByExtension(const std::string& path, const std::string& ext)
{
  if (ext == "off")
  {
    try
    {
      return ToPolyData(leaven::readMesh(path));
    }
    catch (const leaven::Error& e)
    {
      throw ReadError{ std::string("not a readable OFF file: ") + e.what() };
    }
  }
  if (ext == "obj")
  {
    vtkNew<vtkOBJReader> reader;
    reader->SetFileName(path.c_str());
    return vtkPolyData::SafeDownCast(RunReader(reader, "OBJ"));
  }
  if (ext == "stl")
  {
    vtkNew<vtkSTLReader> reader;
    reader->SetFileName(path.c_str());
    return vtkPolyData::SafeDownCast(RunReader(reader, "STL"));
  }
  if (ext == "ply")
  {
    vtkNew<vtkPLYReader> reader;
    reader->SetFileName(path.c_str());
    return vtkPolyData::SafeDownCast(RunReader(reader, "PLY"));
  }
  if (ext == "vtp")
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    return vtkPolyData::SafeDownCast(RunReader(reader, "VTK XML polydata (.vtp)"));
  }
  // ext == "vtk", checked by the caller
  vtkNew<vtkGenericDataObjectReader> reader;
  reader->SetFileName(path.c_str());
  vtkSmartPointer<vtkDataObject> data = RunReader(reader, "legacy VTK");
  return LegacyToPolyData(data);
}

} // namespace

//------------------------------------------------------------------------------
vtkLeavenMeshReader::vtkLeavenMeshReader()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkLeavenMeshReader::~vtkLeavenMeshReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
const char* vtkLeavenMeshReader::GetSupportedExtensions()
{
  return ".obj .off .ply .stl .vtk .vtp";
}

//------------------------------------------------------------------------------
bool vtkLeavenMeshReader::CanReadExtension(const char* fileName)
{
  const std::string ext = lf::FileExtension(fileName ? fileName : "");
  return ext == "obj" || ext == "off" || ext == "ply" || ext == "stl" || ext == "vtk" ||
         ext == "vtp";
}

//------------------------------------------------------------------------------
int vtkLeavenMeshReader::RequestData(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** vtkNotUsed(inputVector), vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const std::string path = this->FileName ? this->FileName : "";
  auto fail = [&](const std::string& message)
  {
    output->Initialize();
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    vtkErrorMacro(<< message);
    return 0;
  };
  if (path.empty())
  {
    return fail("no mesh file name given");
  }
  const std::string problem = lf::CheckReadableFile(path);
  if (!problem.empty())
  {
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    output->Initialize();
    vtkErrorMacro(<< "cannot read mesh '" << path << "': " << problem);
    return 0;
  }
  if (!CanReadExtension(path.c_str()))
  {
    const std::string ext = lf::FileExtension(path);
    return fail("cannot read mesh '" + path + "': unknown format " +
                (ext.empty() ? std::string("(no extension)") : "'." + ext + "'") +
                "; known: " + GetSupportedExtensions());
  }

  try
  {
    const std::string ext = lf::FileExtension(path);
    vtkSmartPointer<vtkPolyData> mesh = ReadByExtension(path, ext);
    if (!mesh || mesh->GetNumberOfPoints() == 0)
    {
      throw ReadError{ std::string("no point found: empty, or not in the ") + FormatName(ext) +
                       " format" };
    }
    if (this->RequireSurface && mesh->GetNumberOfPolys() + mesh->GetNumberOfStrips() == 0)
    {
      throw ReadError{ "holds no surface: " + std::to_string(mesh->GetNumberOfPoints()) +
                       " points but no polygon" };
    }
    output->ShallowCopy(mesh);
    this->SetErrorCode(vtkErrorCode::NoError);
    return 1;
  }
  catch (const ReadError& e)
  {
    return fail("cannot read mesh '" + path + "': " + e.Message);
  }
  catch (const std::bad_alloc&)
  {
    return fail("cannot read mesh '" + path + "': out of memory");
  }
  catch (const std::exception& e)
  {
    return fail("cannot read mesh '" + path + "': " + e.what());
  }
}

//------------------------------------------------------------------------------
void vtkLeavenMeshReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "RequireSurface: " << (this->RequireSurface ? "On" : "Off") << "\n";
}
