// The file I/O of the command line and the Python API, through VTK only:
// vtkLeavenMeshReader on every format it reads (files written here by VTK's
// own writers, OFF by hand) and on every kind of bad file; vtkLeavenParticleWriter
// on every format, each read back by an independent reader (VTK's XML and
// legacy readers, CGAL's PLY reader, strtod for the text formats) and checked
// value by value; vtkLeavenImageWriter on .vti and .vtk; and the temporary
// file: a failed or aborted write leaves neither the destination nor a
// temporary file, and an existing destination untouched.
//
// usage: TestLeavenFileIO WORKING_FOLDER

#include "../Cxx/LeavenTestUtilities.h"

#include "vtkLeavenImageWriter.h"
#include "vtkLeavenMeshReader.h"
#include "vtkLeavenParticleWriter.h"

#include "vtkAppendFilter.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkOBJWriter.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkSTLWriter.h"
#include "vtkSphereSource.h"
#include "vtkStringArray.h"
#include "vtkStructuredPoints.h"
#include "vtkStructuredPointsReader.h"
#include "vtkTriangleFilter.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkUnstructuredGridWriter.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO/PLY.h>
#include <CGAL/Simple_cartesian.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/stat.h>

namespace
{

std::string folder;

std::string PathOf(const std::string& name)
{
  return folder + "/" + name;
}

bool Exists(const std::string& path)
{
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

std::string ReadText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary) << text;
}

/// Files in the working folder whose name holds ".part-" (temporary files left behind).
int TemporaryFiles()
{
  int count = 0;
  if (DIR* dir = ::opendir(folder.c_str()))
  {
    while (dirent* entry = ::readdir(dir))
    {
      count += std::strstr(entry->d_name, ".part-") != nullptr;
    }
    ::closedir(dir);
  }
  return count;
}

vtkSmartPointer<vtkPolyData> Sphere()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(16);
  sphere->SetPhiResolution(9);
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(sphere->GetOutputPort());
  triangles->Update();
  vtkSmartPointer<vtkPolyData> mesh = triangles->GetOutput();
  mesh->GetPointData()->Initialize(); // positions and triangles only, as every format keeps them
  return mesh;
}

void WriteOff(vtkPolyData* mesh, const std::string& path)
{
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << mesh->GetNumberOfPoints() << " " << mesh->GetNumberOfPolys() << " 0\n";
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    const double* p = mesh->GetPoint(i);
    out << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  vtkIdType n;
  const vtkIdType* ids;
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    it->GetCurrentCell(n, ids);
    out << n;
    for (vtkIdType k = 0; k < n; ++k)
    {
      out << " " << ids[k];
    }
    out << "\n";
  }
}

/// The mesh \p path read by vtkLeavenMeshReader; \p errors counts its errors.
vtkSmartPointer<vtkPolyData> Read(const std::string& path, int* errors = nullptr,
  std::string* message = nullptr, bool requireSurface = true)
{
  vtkNew<vtkLeavenMeshReader> reader;
  reader->SetFileName(path.c_str());
  reader->SetRequireSurface(requireSurface);
  MessageCounter messages(reader);
  reader->Update();
  if (errors)
  {
    *errors = messages.Errors;
  }
  if (message)
  {
    *message = messages.Last;
  }
  return reader->GetOutput();
}

//------------------------------------------------------------------------------
void TestReaderFormats()
{
  vtkSmartPointer<vtkPolyData> sphere = Sphere();
  const vtkIdType triangles = sphere->GetNumberOfPolys();

  vtkNew<vtkOBJWriter> obj;
  obj->SetInputData(sphere);
  obj->SetFileName(PathOf("sphere.obj").c_str());
  obj->Write();
  vtkNew<vtkSTLWriter> stl;
  stl->SetInputData(sphere);
  stl->SetFileTypeToBinary();
  stl->SetFileName(PathOf("sphere.stl").c_str());
  stl->Write();
  vtkNew<vtkPLYWriter> ply;
  ply->SetInputData(sphere);
  ply->SetFileName(PathOf("sphere.ply").c_str());
  ply->Write();
  vtkNew<vtkXMLPolyDataWriter> vtp;
  vtp->SetInputData(sphere);
  vtp->SetFileName(PathOf("sphere.vtp").c_str());
  vtp->Write();
  vtkNew<vtkPolyDataWriter> vtk;
  vtk->SetInputData(sphere);
  vtk->SetFileName(PathOf("sphere.vtk").c_str());
  vtk->Write();
  WriteOff(sphere, PathOf("sphere.off"));
  // A legacy unstructured grid: its surface is read.
  vtkNew<vtkAppendFilter> toGrid;
  toGrid->SetInputData(sphere);
  toGrid->Update();
  vtkNew<vtkUnstructuredGridWriter> grid;
  grid->SetInputData(toGrid->GetOutput());
  grid->SetFileName(PathOf("sphere-grid.vtk").c_str());
  grid->Write();

  for (const char* name : { "sphere.obj", "sphere.stl", "sphere.ply", "sphere.vtp", "sphere.vtk",
         "sphere.off", "sphere-grid.vtk", "SPHERE-UPPER.OBJ" })
  {
    if (std::string(name) == "SPHERE-UPPER.OBJ")
    {
      WriteText(
        PathOf(name), ReadText(PathOf("sphere.obj"))); // the extension's case does not matter
    }
    int errors = 0;
    vtkSmartPointer<vtkPolyData> mesh = Read(PathOf(name), &errors);
    CHECK(errors == 0, name << ": " << errors << " errors");
    CHECK(mesh->GetNumberOfPolys() == triangles,
      name << ": " << mesh->GetNumberOfPolys() << " triangles, expected " << triangles);
    double bounds[6];
    mesh->GetBounds(bounds);
    CHECK(
      std::abs(bounds[1] - bounds[0] - 1.0) < 1e-6 && std::abs(bounds[5] - bounds[4] - 1.0) < 1e-6,
      name << ": bounds " << bounds[0] << " " << bounds[1] << " " << bounds[4] << " " << bounds[5]);
  }
}

/// \p path must give exactly one error naming \p expected, and an empty output.
void ExpectReadError(
  const std::string& path, const std::string& expected, bool requireSurface = true)
{
  int errors = 0;
  std::string message;
  vtkSmartPointer<vtkPolyData> mesh = Read(path, &errors, &message, requireSurface);
  CHECK(errors == 1, path << ": " << errors << " errors, expected one");
  CHECK(message.find(expected) != std::string::npos,
    path << ": message '" << message << "' does not say '" << expected << "'");
  CHECK(mesh->GetNumberOfPoints() == 0, path << ": output not empty");
}

void TestReaderErrors()
{
  ExpectReadError(PathOf("missing.obj"), "No such file");
  ExpectReadError(folder + "/.", "is a directory");
  WriteText(PathOf("mesh.abc"), "solid x\n");
  ExpectReadError(PathOf("mesh.abc"), "unknown format '.abc'");
  WriteText(PathOf("noextension"), "OFF\n");
  ExpectReadError(PathOf("noextension"), "unknown format (no extension)");
  const std::string garbage = "this is not a mesh\n\x01\x02\x03";
  for (const char* ext : { "obj", "stl", "ply", "vtp", "vtk", "off" })
  {
    const std::string path = PathOf(std::string("garbage.") + ext);
    WriteText(path, garbage);
    ExpectReadError(path, "cannot read mesh");
  }
  WriteText(PathOf("empty.obj"), "");
  ExpectReadError(PathOf("empty.obj"), "no point found");
  WriteText(PathOf("truncated.off"), "OFF\n4 2 0\n0 0 0\n1 0 0\n");
  ExpectReadError(PathOf("truncated.off"), "truncated");

  // Points without a surface: an error by default, read as they are with RequireSurface off.
  WriteText(PathOf("points.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ExpectReadError(PathOf("points.obj"), "holds no surface");
  int errors = 0;
  vtkSmartPointer<vtkPolyData> points = Read(PathOf("points.obj"), &errors, nullptr, false);
  CHECK(errors == 0 && points->GetNumberOfPoints() == 3, "points.obj without RequireSurface");
}

//------------------------------------------------------------------------------
/// Particles with every kind of array the writers must keep.
vtkSmartPointer<vtkPolyData> Particles(vtkIdType n)
{
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> vertices;
  for (vtkIdType i = 0; i < n; ++i)
  {
    // Values that need all 17 digits of a double.
    points->SetPoint(i, uniform(random) / 3.0, uniform(random) * 1e-7, uniform(random) * 12345.678);
    vertices->InsertNextCell(1, &i);
  }
  auto particles = vtkSmartPointer<vtkPolyData>::New();
  particles->SetPoints(points);
  particles->SetVerts(vertices);

  vtkNew<vtkFloatArray> radius;
  radius->SetName("Radius");
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  vtkNew<vtkIntArray> triangle;
  triangle->SetName("TriangleId");
  vtkNew<vtkDoubleArray> volume;
  volume->SetName("Volume");
  vtkNew<vtkIdTypeArray> big;
  big->SetName("BigId");
  vtkNew<vtkUnsignedCharArray> flag;
  flag->SetName("Flag");
  vtkNew<vtkDoubleArray> tensor;
  tensor->SetName("Tensor");
  tensor->SetNumberOfComponents(4);
  for (vtkIdType i = 0; i < n; ++i)
  {
    radius->InsertNextValue(static_cast<float>(0.1 + uniform(random) / 7.0));
    const double nz = uniform(random);
    normals->InsertNextTuple3(std::sqrt(1 - nz * nz), 0.0, nz);
    triangle->InsertNextValue(static_cast<int>(i * 7 - 3));
    volume->InsertNextValue(std::exp(uniform(random) * 30));
    big->InsertNextValue(static_cast<vtkIdType>(i) * 4000000000LL + 1); // beyond 32 bits
    flag->InsertNextValue(static_cast<unsigned char>(i % 256));
    tensor->InsertNextTuple4(uniform(random), 1.0 / 3.0, -2.0 / 7.0, i);
  }
  vtkPointData* pd = particles->GetPointData();
  pd->AddArray(radius);
  pd->SetNormals(normals);
  pd->AddArray(triangle);
  pd->AddArray(volume);
  pd->AddArray(big);
  pd->AddArray(flag);
  pd->AddArray(tensor);
  vtkNew<vtkStringArray> label; // not numeric: the text and PLY writers skip it with a warning
  label->SetName("Label");
  label->SetNumberOfValues(n);
  pd->AddArray(label);

  vtkNew<vtkDoubleArray> d;
  d->SetName("MinimumDistance");
  d->InsertNextValue(0.1 / 3.0);
  particles->GetFieldData()->AddArray(d);
  vtkNew<vtkStringArray> filter;
  filter->SetName("Filter");
  filter->InsertNextValue("vtkSurfaceSampler");
  particles->GetFieldData()->AddArray(filter);
  return particles;
}

/// Writes \p particles to \p name; returns the number of errors and warnings.
std::pair<int, int> Write(vtkPolyData* particles, const std::string& name)
{
  vtkNew<vtkLeavenParticleWriter> writer;
  writer->SetInputData(particles);
  writer->SetFileName(PathOf(name).c_str());
  MessageCounter messages(writer);
  const int ok = writer->Write();
  CHECK((ok != 0) == (messages.Errors == 0),
    name << ": Write() returned " << ok << " with " << messages.Errors << " errors");
  return { messages.Errors, messages.Warnings };
}

/// The same arrays with the same values, positions bit for bit.
void CompareArrays(vtkPolyData* expected, vtkPointSet* actual, const std::string& what)
{
  CHECK(actual->GetNumberOfPoints() == expected->GetNumberOfPoints(), what << ": point count");
  if (actual->GetNumberOfPoints() != expected->GetNumberOfPoints())
  {
    return;
  }
  CHECK(actual->GetPoints()->GetDataType() == VTK_DOUBLE, what << ": points not double");
  for (vtkIdType i = 0; i < expected->GetNumberOfPoints(); ++i)
  {
    const double* a = expected->GetPoint(i);
    double b[3];
    actual->GetPoint(i, b);
    CHECK(a[0] == b[0] && a[1] == b[1] && a[2] == b[2], what << ": point " << i);
  }
  for (const char* name :
    { "Radius", "Normals", "TriangleId", "Volume", "BigId", "Flag", "Tensor" })
  {
    vtkDataArray* a = expected->GetPointData()->GetArray(name);
    vtkDataArray* b = actual->GetPointData()->GetArray(name);
    CHECK(b != nullptr, what << ": no array " << name);
    if (!b)
    {
      continue;
    }
    // vtkIdType arrays come back from the legacy format as 64-bit integers of another class.
    auto type = [](vtkDataArray* x)
    { return x->GetDataType() == VTK_ID_TYPE ? VTK_LONG_LONG : x->GetDataType(); };
    CHECK(type(a) == type(b) && a->GetNumberOfComponents() == b->GetNumberOfComponents(),
      what << ": " << name << " type or components differ");
    bool same = true;
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      {
        same = same && a->GetComponent(i, c) == b->GetComponent(i, c);
      }
    }
    CHECK(same, what << ": values of " << name << " differ");
  }
}

void TestVtp(vtkPolyData* particles)
{
  CHECK(Write(particles, "p.vtp").first == 0, "p.vtp");
  const std::string text = ReadText(PathOf("p.vtp"));
  CHECK(text.find("format=\"appended\"") != std::string::npos, "vtp not appended");
  CHECK(text.find("encoding=\"raw\"") != std::string::npos, "vtp not raw binary");
  CHECK(text.find("header_type=\"UInt64\"") != std::string::npos, "vtp header not UInt64");
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(PathOf("p.vtp").c_str());
  reader->Update();
  CompareArrays(particles, reader->GetOutput(), "p.vtp");
  CHECK(
    reader->GetOutput()->GetNumberOfVerts() == particles->GetNumberOfPoints(), "p.vtp vertices");
  CHECK(FieldString(reader->GetOutput(), "Filter") == "vtkSurfaceSampler", "p.vtp field data");
}

void TestLegacy(vtkPolyData* particles)
{
  CHECK(Write(particles, "p.vtk").first == 0, "p.vtk");
  const std::string text = ReadText(PathOf("p.vtk"));
  CHECK(text.compare(0, 26, "# vtk DataFile Version 4.2") == 0,
    "p.vtk version: " << text.substr(0, 30));
  CHECK(text.find("\nBINARY\n") != std::string::npos, "p.vtk not binary");
  CHECK(
    text.find("DATASET UNSTRUCTURED_GRID") != std::string::npos, "p.vtk not an unstructured grid");
  vtkNew<vtkUnstructuredGridReader> reader;
  reader->SetFileName(PathOf("p.vtk").c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  CompareArrays(particles, grid, "p.vtk");
  CHECK(grid->GetNumberOfCells() == particles->GetNumberOfPoints(), "p.vtk cells");
  CHECK(grid->GetNumberOfCells() == 0 || grid->GetCellType(0) == VTK_VERTEX, "p.vtk cell type");
  CHECK(FieldValue(grid, "MinimumDistance") == 0.1 / 3.0, "p.vtk field data");
}

void TestPly(vtkPolyData* particles)
{
  const auto messages = Write(particles, "p.ply");
  CHECK(messages.first == 0, "p.ply errors");
  CHECK(messages.second == 1, "p.ply: " << messages.second << " warnings, expected one (Label)");
  const std::string text = ReadText(PathOf("p.ply"));
  const std::string header = text.substr(0, text.find("end_header\n"));
  for (const char* line : { "format binary_little_endian 1.0\n", "property double x\n",
         "property double y\n", "property double z\n", "property float Radius\n",
         "property float nx\n", "property int TriangleId\n", "property double Volume\n",
         "property double BigId\n", "property uchar Flag\n", "property double Tensor_3\n",
         "comment field MinimumDistance 0.03333333333333333\n",
         "comment field Filter vtkSurfaceSampler\n" })
  {
    CHECK(header.find(line) != std::string::npos, "p.ply header lacks: " << line);
  }
  CHECK(header.find("element vertex " + std::to_string(particles->GetNumberOfPoints()) + "\n") !=
          std::string::npos,
    "p.ply vertex count");

  // Read back by CGAL, an independent PLY reader.
  using Kernel = CGAL::Simple_cartesian<double>;
  CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3> cloud;
  std::ifstream in(PathOf("p.ply"), std::ios::binary);
  CHECK(CGAL::IO::read_PLY(in, cloud), "CGAL cannot read p.ply");
  CHECK(static_cast<vtkIdType>(cloud.size()) == particles->GetNumberOfPoints(),
    "p.ply count " << cloud.size());
  if (static_cast<vtkIdType>(cloud.size()) != particles->GetNumberOfPoints())
  {
    return;
  }
  auto radius = cloud.property_map<float>("Radius");
  auto triangle = cloud.property_map<std::int32_t>("TriangleId");
  auto volume = cloud.property_map<double>("Volume");
  auto big = cloud.property_map<double>("BigId");
  auto flag = cloud.property_map<std::uint8_t>("Flag");
  auto tensor = cloud.property_map<double>("Tensor_1");
  CHECK(
    radius.second && triangle.second && volume.second && big.second && flag.second && tensor.second,
    "p.ply: CGAL does not find every property");
  CHECK(cloud.has_normal_map(), "p.ply: CGAL finds no normals");
  if (!(radius.second && triangle.second && volume.second && big.second && flag.second &&
        tensor.second))
  {
    return;
  }
  vtkPointData* pd = particles->GetPointData();
  std::size_t i = 0;
  int wrong = 0;
  for (auto it = cloud.begin(); it != cloud.end(); ++it, ++i)
  {
    const auto id = static_cast<vtkIdType>(i);
    const Kernel::Point_3& p = cloud.point(*it);
    const double* q = particles->GetPoint(id);
    wrong += !(p.x() == q[0] && p.y() == q[1] && p.z() == q[2]);
    wrong += radius.first[*it] != static_cast<float>(pd->GetArray("Radius")->GetComponent(id, 0));
    wrong +=
      cloud.normal(*it).z() != static_cast<float>(pd->GetArray("Normals")->GetComponent(id, 2));
    wrong += triangle.first[*it] != pd->GetArray("TriangleId")->GetComponent(id, 0);
    wrong += volume.first[*it] != pd->GetArray("Volume")->GetComponent(id, 0);
    wrong += big.first[*it] != pd->GetArray("BigId")->GetComponent(id, 0);
    wrong += flag.first[*it] != pd->GetArray("Flag")->GetComponent(id, 0);
    wrong += tensor.first[*it] != pd->GetArray("Tensor")->GetComponent(id, 1);
  }
  CHECK(wrong == 0, "p.ply: " << wrong << " values differ from what was written");
}

std::vector<std::vector<double>> ParseRows(
  const std::string& text, char separator, std::string* header)
{
  std::istringstream in(text);
  std::string line;
  if (header)
  {
    std::getline(in, *header);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line))
  {
    std::vector<double> row;
    const char* s = line.c_str();
    while (*s)
    {
      char* end = nullptr;
      row.push_back(std::strtod(s, &end));
      s = *end == separator ? end + 1 : end;
      if (end == s && *s)
      {
        break;
      }
    }
    rows.push_back(row);
  }
  return rows;
}

void TestText(vtkPolyData* particles)
{
  CHECK(Write(particles, "p.csv").first == 0, "p.csv");
  std::string header;
  const auto rows = ParseRows(ReadText(PathOf("p.csv")), ',', &header);
  CHECK(header == "x,y,z,Radius,Normals_x,Normals_y,Normals_z,TriangleId,Volume,BigId,Flag,"
                  "Tensor_0,Tensor_1,Tensor_2,Tensor_3",
    "p.csv header: " << header);
  CHECK(static_cast<vtkIdType>(rows.size()) == particles->GetNumberOfPoints(), "p.csv rows");
  vtkPointData* pd = particles->GetPointData();
  int wrong = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    const auto id = static_cast<vtkIdType>(i);
    const std::vector<double>& r = rows[i];
    if (r.size() != 15)
    {
      ++wrong;
      continue;
    }
    const double* p = particles->GetPoint(id);
    wrong += !(r[0] == p[0] && r[1] == p[1] && r[2] == p[2]);
    wrong += static_cast<float>(r[3]) != pd->GetArray("Radius")->GetComponent(id, 0);
    wrong += static_cast<float>(r[6]) != pd->GetArray("Normals")->GetComponent(id, 2);
    wrong += r[7] != pd->GetArray("TriangleId")->GetComponent(id, 0);
    wrong += r[8] != pd->GetArray("Volume")->GetComponent(id, 0);
    wrong += r[9] != pd->GetArray("BigId")->GetComponent(id, 0);
    wrong += r[10] != pd->GetArray("Flag")->GetComponent(id, 0);
    wrong += r[14] != pd->GetArray("Tensor")->GetComponent(id, 3);
  }
  CHECK(wrong == 0, "p.csv: " << wrong << " values differ from what was written");

  CHECK(Write(particles, "p.xyz").first == 0, "p.xyz");
  const auto xyz = ParseRows(ReadText(PathOf("p.xyz")), ' ', nullptr);
  CHECK(static_cast<vtkIdType>(xyz.size()) == particles->GetNumberOfPoints(), "p.xyz rows");
  wrong = 0;
  for (std::size_t i = 0; i < xyz.size(); ++i)
  {
    const double* p = particles->GetPoint(static_cast<vtkIdType>(i));
    wrong += !(xyz[i].size() == 3 && xyz[i][0] == p[0] && xyz[i][1] == p[1] && xyz[i][2] == p[2]);
  }
  CHECK(wrong == 0, "p.xyz: " << wrong << " rows differ");
}

void TestEmpty()
{
  vtkNew<vtkPolyData> empty;
  for (const char* name : { "empty.vtp", "empty.vtk", "empty.ply", "empty.csv", "empty.xyz" })
  {
    CHECK(Write(empty, name).first == 0, name);
    CHECK(Exists(PathOf(name)), name << " not written");
  }
  CHECK(ReadText(PathOf("empty.csv")) == "x,y,z\n", "empty.csv");
  CHECK(ReadText(PathOf("empty.ply")).find("element vertex 0\n") != std::string::npos, "empty.ply");
}

//------------------------------------------------------------------------------
void TestWriteFailures(vtkPolyData* particles)
{
  // An unknown extension and a missing folder: an error, nothing written.
  CHECK(Write(particles, "p.bgeo").first == 1, "p.bgeo accepted");
  CHECK(!Exists(PathOf("p.bgeo")), "p.bgeo written");
  CHECK(Write(particles, "no/such/folder/p.vtp").first == 1, "missing folder accepted");

  // An abort during the write (a ProgressEvent observer sets AbortExecute):
  // an error, the existing file untouched, no temporary file left.
  vtkSmartPointer<vtkPolyData> many = Particles(200000);
  for (const char* name : { "kept.csv", "kept.ply" })
  {
    WriteText(PathOf(name), "previous content\n");
    vtkNew<vtkLeavenParticleWriter> writer;
    writer->SetInputData(many);
    writer->SetFileName(PathOf(name).c_str());
    MessageCounter messages(writer);
    vtkNew<vtkCallbackCommand> abort;
    abort->SetCallback([](vtkObject* caller, unsigned long, void*, void*)
      { static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1); });
    writer->AddObserver(vtkCommand::ProgressEvent, abort);
    CHECK(writer->Write() == 0, name << ": aborted write succeeded");
    CHECK(messages.Errors == 1 && messages.Last.find("aborted") != std::string::npos,
      name << ": " << messages.Last);
    CHECK(ReadText(PathOf(name)) == "previous content\n", name << ": existing file changed");
  }
  CHECK(TemporaryFiles() == 0, TemporaryFiles() << " temporary files left");
}

//------------------------------------------------------------------------------
void TestImageWriter()
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(5, 4, 3);
  image->SetOrigin(-1.0 / 3.0, 0.5, 2.0);
  image->SetSpacing(0.1, 0.1, 0.1);
  vtkNew<vtkDoubleArray> distance;
  distance->SetName("SignedDistance");
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    distance->InsertNextValue(std::sqrt(static_cast<double>(i)) / 3.0 - 1.0);
  }
  image->GetPointData()->SetScalars(distance);

  for (const char* name : { "f.vti", "f.vtk" })
  {
    vtkNew<vtkLeavenImageWriter> writer;
    writer->SetInputData(image);
    writer->SetFileName(PathOf(name).c_str());
    MessageCounter messages(writer);
    CHECK(writer->Write() == 1 && messages.Errors == 0, name << ": " << messages.Last);
  }
  vtkNew<vtkXMLImageDataReader> vti;
  vti->SetFileName(PathOf("f.vti").c_str());
  vti->Update();
  vtkNew<vtkStructuredPointsReader> legacy;
  legacy->SetFileName(PathOf("f.vtk").c_str());
  legacy->Update();
  CHECK(
    ReadText(PathOf("f.vtk")).compare(0, 26, "# vtk DataFile Version 4.2") == 0, "f.vtk version");
  for (vtkImageData* read : { static_cast<vtkImageData*>(vti->GetOutput()),
         static_cast<vtkImageData*>(legacy->GetOutput()) })
  {
    int dims[3];
    read->GetDimensions(dims);
    CHECK(dims[0] == 5 && dims[1] == 4 && dims[2] == 3, "image dimensions");
    CHECK(read->GetOrigin()[0] == -1.0 / 3.0, "image origin");
    vtkDataArray* values = read->GetPointData()->GetArray("SignedDistance");
    CHECK(values && values->GetNumberOfTuples() == 60, "image values");
    bool same = values != nullptr;
    for (vtkIdType i = 0; same && i < 60; ++i)
    {
      same = values->GetComponent(i, 0) == distance->GetValue(i);
    }
    CHECK(same, "image values differ");
  }

  vtkNew<vtkLeavenImageWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(PathOf("f.png").c_str());
  MessageCounter messages(writer);
  CHECK(writer->Write() == 0 && messages.Errors == 1, "f.png accepted");
  CHECK(!Exists(PathOf("f.png")), "f.png written");
}

} // namespace

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: TestLeavenFileIO WORKING_FOLDER\n";
    return EXIT_FAILURE;
  }
  folder = argv[1];
  ::mkdir(folder.c_str(), 0777);

  TestReaderFormats();
  TestReaderErrors();
  vtkSmartPointer<vtkPolyData> particles = Particles(1000);
  TestVtp(particles);
  TestLegacy(particles);
  TestPly(particles);
  TestText(particles);
  TestEmpty();
  TestWriteFailures(particles);
  TestImageWriter();

  if (failures != 0)
  {
    std::cerr << failures << " checks failed\n";
    return EXIT_FAILURE;
  }
  std::cout << "all file I/O checks passed\n";
  return EXIT_SUCCESS;
}
