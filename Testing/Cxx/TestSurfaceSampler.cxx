// Tests vtkSurfaceSampler through its VTK interface: geometry of the samples
// (spacing, on the surface, maximal), output arrays and field data, the
// mapping of samples to input cells for polydata and other datasets,
// determinism, degenerate input and bad parameters.

#include "vtkSurfaceSampler.h"

#include "LeavenTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkStringArray.h"
#include "vtkTriangle.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{

double MinimumPairwiseDistance(vtkPoints* points)
{
  double best = VTK_DOUBLE_MAX;
  const vtkIdType n = points->GetNumberOfPoints();
  double p[3], q[3];
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->GetPoint(i, p);
    for (vtkIdType j = i + 1; j < n; ++j)
    {
      points->GetPoint(j, q);
      best = std::min(best, vtkMath::Distance2BetweenPoints(p, q));
    }
  }
  return std::sqrt(best);
}

/// Distance from x to cell \p cellId of \p data.
double DistanceToCell(vtkDataSet* data, vtkIdType cellId, const double x[3])
{
  vtkCell* cell = data->GetCell(cellId);
  double closest[3], pcoords[3], dist2;
  int subId;
  std::vector<double> weights(
    static_cast<std::size_t>(std::max<vtkIdType>(cell->GetNumberOfPoints(), 8)));
  cell->EvaluatePosition(x, closest, subId, pcoords, dist2, weights.data());
  return std::sqrt(dist2);
}

vtkSmartPointer<vtkPolyData> MakeSphere(double radius, const double centre[3])
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(radius);
  sphere->SetCenter(centre[0], centre[1], centre[2]);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(24);
  sphere->Update();
  return sphere->GetOutput();
}

vtkSmartPointer<vtkPolyData> Run(vtkSurfaceSampler* sampler, vtkDataObject* input, int* status)
{
  sampler->SetInputData(input);
  *status = sampler->GetExecutive()->Update();
  vtkSmartPointer<vtkPolyData> out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(sampler->GetOutput());
  return out;
}

bool SamePoints(vtkPolyData* a, vtkPolyData* b)
{
  if (a->GetNumberOfPoints() != b->GetNumberOfPoints())
  {
    return false;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2])
    {
      return false;
    }
  }
  return true;
}

// --- the sphere: spacing, surface, maximality, arrays, field data -----------
void TestSphere()
{
  const double centre[3] = { 0.3, -0.2, 0.5 };
  const double radius = 1.7; // diameter 3.4: normalisation divides by 3.4 and recentres
  vtkSmartPointer<vtkPolyData> sphere = MakeSphere(radius, centre);
  const double d = 0.05;

  vtkNew<vtkSurfaceSampler> sampler;
  MessageCounter messages(sampler);
  // The paper's workflow: lengths relative to the normalised box, output in it.
  sampler->NormalizeMeshOn();
  sampler->SetOutputFrameToPrepared();
  sampler->SetMinimumDistance(d);
  sampler->SetSeed(7);
  int status = 0;
  vtkSmartPointer<vtkPolyData> out = Run(sampler, sphere, &status);
  CHECK(status == 1, "sampling a sphere must succeed");
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);

  const vtkIdType n = out->GetNumberOfPoints();
  // A maximal Poisson-disk sampling of a sphere of area A = pi (diameter 1)
  // holds between A / (pi d^2) * 0.5 and A / (pi d^2 * 0.5) points or so.
  CHECK(n > 150 && n < 1600, "unexpected sample count " << n);
  CHECK(out->GetPoints()->GetDataType() == VTK_DOUBLE, "points must be double precision");
  CHECK(out->GetNumberOfVerts() == n, "one vertex cell per sample");
  CHECK(out->GetNumberOfCells() == n, "only vertex cells");

  const double minimum = MinimumPairwiseDistance(out->GetPoints());
  CHECK(minimum >= d * (1.0 - 1e-12), "minimum pairwise distance " << minimum << " < d " << d);

  // Arrays.
  auto* radiusArray = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Radius"));
  auto* normals = vtkFloatArray::SafeDownCast(out->GetPointData()->GetNormals());
  auto* triangleIds = vtkIntArray::SafeDownCast(out->GetPointData()->GetArray("TriangleId"));
  CHECK(radiusArray && radiusArray->GetNumberOfTuples() == n, "float Radius array of size n");
  CHECK(normals && normals->GetNumberOfComponents() == 3 && normals->GetNumberOfTuples() == n,
    "float 3-component Normals set as the normals");
  CHECK(normals && std::string(normals->GetName()) == "Normals", "normals named Normals");
  CHECK(triangleIds && triangleIds->GetNumberOfTuples() == n, "int TriangleId array of size n");
  if (!radiusArray || !normals || !triangleIds)
  {
    return;
  }
  auto* spacingArray = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Spacing"));
  CHECK(spacingArray && spacingArray->GetNumberOfTuples() == n, "float Spacing array of size n");
  for (vtkIdType i = 0; i < n; ++i)
  {
    CHECK(radiusArray->GetValue(i) == static_cast<float>(d), "Radius is d in the prepared frame");
    CHECK(!spacingArray || spacingArray->GetValue(i) == static_cast<float>(d),
      "Spacing is d in the prepared frame");
  }
  CHECK(FieldString(out, "LengthUnit") == "NormalizedLongestSide", "LengthUnit recorded");
  CHECK(FieldValue(out, "MinimumDistanceAutomatic") == 0, "MinimumDistance was given");

  // Field data: parameters and counts.
  CHECK(FieldValue(out, "MinimumDistance") == d, "MinimumDistance recorded");
  CHECK(FieldValue(out, "Density") == sampler->GetDensity(), "Density recorded");
  CHECK(FieldValue(out, "Trials") == sampler->GetTrials(), "Trials recorded");
  CHECK(FieldValue(out, "Seed") == 7, "Seed recorded");
  CHECK(FieldValue(out, "FillGaps") == 1, "FillGaps recorded");
  CHECK(FieldValue(out, "NormalizeMesh") == 1, "NormalizeMesh recorded");
  CHECK(FieldString(out, "DistanceNorm") == "Euclidean", "DistanceNorm recorded");
  CHECK(FieldString(out, "OutputFrame") == "Prepared", "OutputFrame recorded");
  CHECK(FieldString(out, "Filter") == "vtkSurfaceSampler", "filter recorded");
  CHECK(FieldValue(out, "Samples") == n, "Samples = number of points");
  CHECK(FieldValue(out, "AfterFill") == n, "AfterFill = number of points");
  CHECK(FieldValue(out, "AfterTrials") <= FieldValue(out, "AfterFill"), "fill only adds");
  CHECK(FieldValue(out, "AfterTrials") > 0, "the trials place samples");
  CHECK(FieldValue(out, "Candidates") >= FieldValue(out, "Cells"), "cells hold candidates");
  CHECK(FieldValue(out, "Cells") > 0, "cells counted");
  CHECK(FieldValue(out, "FillRounds") >= 0, "fill rounds recorded");
  CHECK(FieldValue(out, "NumberOfThreads") == 0 && FieldValue(out, "ThreadsUsed") >= 1,
    "threads recorded");
  CHECK(FieldValue(out, "SecondsTrials") >= 0 && FieldValue(out, "SecondsFill") >= 0, "times");
  CHECK(FieldValue(out, "InputTriangles") == sphere->GetNumberOfPolys(), "input triangles counted");
  auto* scaleField = vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("ToPreparedScale"));
  auto* shiftField =
    vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("ToPreparedTranslation"));
  CHECK(scaleField && scaleField->GetNumberOfComponents() == 3, "ToPreparedScale recorded");
  CHECK(shiftField && shiftField->GetNumberOfComponents() == 3, "ToPreparedTranslation recorded");
  if (!scaleField || !shiftField)
  {
    return;
  }
  double bounds[6];
  sphere->GetBounds(bounds);
  const double longest =
    std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
  for (int k = 0; k < 3; ++k)
  {
    CHECK(std::abs(scaleField->GetComponent(0, k) - 1.0 / longest) < 1e-12, "normalising scale");
  }

  // The input's area mapped to the prepared frame.
  double area = 0.0;
  for (vtkIdType c = 0; c < sphere->GetNumberOfCells(); ++c)
  {
    area += vtkTriangle::SafeDownCast(sphere->GetCell(c))->ComputeArea();
  }
  area /= longest * longest;
  CHECK(std::abs(FieldValue(out, "SurfaceArea") - area) < 1e-9 * area,
    "SurfaceArea " << FieldValue(out, "SurfaceArea") << " vs " << area);

  // Every sample lies on its own input triangle (in input coordinates) within
  // 1e-9 of the bounding-box size, and its normal is that triangle's.
  double worst = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3], x[3];
    out->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
    {
      x[k] = (p[k] - shiftField->GetComponent(0, k)) / scaleField->GetComponent(0, k);
    }
    const int t = triangleIds->GetValue(i);
    CHECK(t >= 0 && t < sphere->GetNumberOfCells(), "TriangleId out of range: " << t);
    if (t < 0 || t >= sphere->GetNumberOfCells())
    {
      continue;
    }
    worst = std::max(worst, DistanceToCell(sphere, t, x) / longest);
    double a[3], b[3], c[3], triNormal[3], normal[3];
    vtkCell* cell = sphere->GetCell(t);
    cell->GetPoints()->GetPoint(0, a);
    cell->GetPoints()->GetPoint(1, b);
    cell->GetPoints()->GetPoint(2, c);
    vtkTriangle::ComputeNormal(a, b, c, triNormal);
    normals->GetTuple(i, normal);
    CHECK(std::abs(vtkMath::Norm(normal) - 1.0) < 1e-6, "unit normal");
    CHECK(vtkMath::Dot(normal, triNormal) > 1.0 - 1e-6, "normal of the sample's triangle");
    const double outward[3] = { x[0] - centre[0], x[1] - centre[1], x[2] - centre[2] };
    CHECK(vtkMath::Dot(normal, outward) > 0.0, "sphere normals point outward");
  }
  CHECK(worst <= 1e-9, "a sample lies " << worst << " (relative) off its triangle");

  // Maximal sampling: random surface points all lie within d of a sample.
  std::mt19937_64 engine(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<vtkIdType> pick(0, sphere->GetNumberOfCells() - 1);
  double farthest = 0.0;
  for (int probe = 0; probe < 3000; ++probe)
  {
    vtkCell* cell = sphere->GetCell(pick(engine));
    double a[3], b[3], c[3];
    cell->GetPoints()->GetPoint(0, a);
    cell->GetPoints()->GetPoint(1, b);
    cell->GetPoints()->GetPoint(2, c);
    double u = unit(engine), v = unit(engine);
    if (u + v > 1.0)
    {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    double q[3];
    for (int k = 0; k < 3; ++k)
    {
      const double x = a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]);
      q[k] = x * scaleField->GetComponent(0, k) + shiftField->GetComponent(0, k);
    }
    double nearest = VTK_DOUBLE_MAX;
    for (vtkIdType i = 0; i < n; ++i)
    {
      double p[3];
      out->GetPoint(i, p);
      nearest = std::min(nearest, vtkMath::Distance2BetweenPoints(p, q));
    }
    farthest = std::max(farthest, std::sqrt(nearest));
  }
  CHECK(
    farthest < d * (1.0 + 1e-9), "gap: a surface point lies " << farthest << " from every sample");

  // Input units: the same samples, mapped back onto the input sphere.
  sampler->SetOutputFrameToInputUnits();
  vtkSmartPointer<vtkPolyData> inputUnits = Run(sampler, sphere, &status);
  CHECK(status == 1 && inputUnits->GetNumberOfPoints() == n, "input units: same count");
  auto* inputRadius = vtkFloatArray::SafeDownCast(inputUnits->GetPointData()->GetArray("Radius"));
  CHECK(inputRadius && std::abs(inputRadius->GetValue(0) - d * longest) < 1e-6 * d * longest,
    "input units: Radius is d in input units");
  CHECK(FieldString(inputUnits, "OutputFrame") == "InputUnits", "OutputFrame recorded");
  double worstInput = 0.0;
  for (vtkIdType i = 0; i < inputUnits->GetNumberOfPoints() && i < n; ++i)
  {
    double p[3];
    inputUnits->GetPoint(i, p);
    const int t =
      vtkIntArray::SafeDownCast(inputUnits->GetPointData()->GetArray("TriangleId"))->GetValue(i);
    worstInput = std::max(worstInput, DistanceToCell(sphere, t, p) / longest);
  }
  CHECK(worstInput <= 1e-9, "input units: a sample lies " << worstInput << " off its triangle");
  CHECK(MinimumPairwiseDistance(inputUnits->GetPoints()) >= d * longest * (1.0 - 1e-9),
    "input units: spacing scales with the mesh");
}

// --- same seed, same output, whatever the thread count ------------------------
void TestDeterminism()
{
  const double centre[3] = { 0.0, 0.0, 0.0 };
  vtkSmartPointer<vtkPolyData> sphere = MakeSphere(1.0, centre);
  vtkNew<vtkSurfaceSampler> sampler;
  sampler->SetMinimumDistance(0.04);
  int status = 0;
  sampler->SetNumberOfThreads(1);
  vtkSmartPointer<vtkPolyData> one = Run(sampler, sphere, &status);
  sampler->SetNumberOfThreads(2);
  vtkSmartPointer<vtkPolyData> two = Run(sampler, sphere, &status);
  CHECK(one->GetNumberOfPoints() > 0, "determinism: samples expected");
  CHECK(SamePoints(one, two), "1 and 2 threads must give the same samples");
  sampler->SetSeed(99);
  vtkSmartPointer<vtkPolyData> other = Run(sampler, sphere, &status);
  CHECK(!SamePoints(one, other), "another seed gives other samples");

  sampler->SetDistanceNormToGeodesic();
  vtkSmartPointer<vtkPolyData> geodesic = Run(sampler, sphere, &status);
  CHECK(status == 1 && geodesic->GetNumberOfPoints() > 0, "geodesic norm runs");
  CHECK(FieldString(geodesic, "DistanceNorm") == "Geodesic", "geodesic recorded");
}

// --- polydata with every cell kind: TriangleId is the input cell ---------------
void TestMixedPolyData()
{
  // Unit cube: 8 corners. Cells, in VTK's order: 1 vertex, 1 line, 5 quads,
  // and the top face as a strip.
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 8; ++i)
  {
    points->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  }
  vtkNew<vtkPolyData> cube;
  cube->SetPoints(points);
  vtkNew<vtkCellArray> verts, lines, polys, strips;
  const vtkIdType vertex[1] = { 0 };
  verts->InsertNextCell(1, vertex);
  const vtkIdType line[2] = { 0, 7 };
  lines->InsertNextCell(2, line);
  const vtkIdType faces[5][4] = { { 0, 2, 3, 1 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 }, { 0, 4, 6, 2 },
    { 1, 3, 7, 5 } };
  for (const auto& face : faces)
  {
    polys->InsertNextCell(4, face);
  }
  const vtkIdType strip[4] = { 4, 5, 6, 7 };
  strips->InsertNextCell(4, strip);
  cube->SetVerts(verts);
  cube->SetLines(lines);
  cube->SetPolys(polys);
  cube->SetStrips(strips);

  vtkNew<vtkSurfaceSampler> sampler;
  MessageCounter messages(sampler);
  sampler->SetMinimumDistance(0.1);
  sampler->SetOutputFrameToInputUnits();
  int status = 0;
  vtkSmartPointer<vtkPolyData> out = Run(sampler, cube, &status);
  CHECK(status == 1, "mixed polydata must succeed");
  CHECK(messages.Warnings == 1 && messages.Last.find("ignoring") != std::string::npos,
    "one warning about the ignored vertex and line, got " << messages.Warnings << ": "
                                                          << messages.Last);
  CHECK(messages.Errors == 0, "no error");
  CHECK(FieldValue(out, "InputTriangles") == 12, "5 quads and a strip make 12 triangles");

  auto* ids = vtkIntArray::SafeDownCast(out->GetPointData()->GetArray("TriangleId"));
  CHECK(ids && ids->GetNumberOfTuples() == out->GetNumberOfPoints(), "TriangleId present");
  if (!ids)
  {
    return;
  }
  std::vector<int> perCell(8, 0);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const int cell = ids->GetValue(i);
    CHECK(cell >= 2 && cell <= 7, "samples lie on quads (2..6) or the strip (7), got " << cell);
    if (cell < 2 || cell > 7)
    {
      continue;
    }
    ++perCell[static_cast<std::size_t>(cell)];
    double p[3];
    out->GetPoint(i, p);
    CHECK(
      DistanceToCell(cube, cell, p) < 1e-12, "sample " << i << " is not on input cell " << cell);
  }
  for (int cell = 2; cell <= 7; ++cell)
  {
    CHECK(
      perCell[static_cast<std::size_t>(cell)] > 10, "face cell " << cell << " got too few samples");
  }
}

// --- any dataset: the surface of an image, TriangleId = voxel -----------------
void TestImageData()
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(4, 3, 2); // 3 x 2 x 1 voxels
  image->SetSpacing(1.0, 1.0, 1.0);
  image->SetOrigin(-1.0, 0.0, 2.0);

  vtkNew<vtkSurfaceSampler> sampler;
  sampler->SetMinimumDistance(0.05);
  sampler->SetOutputFrameToInputUnits();
  int status = 0;
  vtkSmartPointer<vtkPolyData> out = Run(sampler, image, &status);
  CHECK(status == 1 && out->GetNumberOfPoints() > 100, "image data surface sampled");
  CHECK(FieldValue(out, "InputSurfaceExtracted") == 1, "surface extraction recorded");
  auto* ids = vtkIntArray::SafeDownCast(out->GetPointData()->GetArray("TriangleId"));
  CHECK(ids != nullptr, "TriangleId present");
  if (!ids)
  {
    return;
  }
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const int voxel = ids->GetValue(i);
    CHECK(
      voxel >= 0 && voxel < image->GetNumberOfCells(), "TriangleId is a voxel id, got " << voxel);
    if (voxel < 0 || voxel >= image->GetNumberOfCells())
    {
      continue;
    }
    double p[3], bounds[6];
    out->GetPoint(i, p);
    image->GetCellBounds(voxel, bounds);
    const double eps = 1e-9;
    const bool insideVoxel = p[0] >= bounds[0] - eps && p[0] <= bounds[1] + eps &&
                             p[1] >= bounds[2] - eps && p[1] <= bounds[3] + eps &&
                             p[2] >= bounds[4] - eps && p[2] <= bounds[5] + eps;
    CHECK(insideVoxel, "sample " << i << " is not on voxel " << voxel);
    const bool onBoundary = std::abs(p[0] + 1.0) < eps || std::abs(p[0] - 2.0) < eps ||
                            std::abs(p[1]) < eps || std::abs(p[1] - 2.0) < eps ||
                            std::abs(p[2] - 2.0) < eps || std::abs(p[2] - 3.0) < eps;
    CHECK(onBoundary, "sample " << i << " is not on the image's outer surface");
  }
}

// --- degenerate input: empty output and a warning ---------------------------
void TestEmptyInput()
{
  vtkNew<vtkSurfaceSampler> sampler;
  MessageCounter messages(sampler);
  int status = 0;

  vtkNew<vtkPolyData> nothing;
  vtkSmartPointer<vtkPolyData> out = Run(sampler, nothing, &status);
  CHECK(status == 1, "empty input is legal");
  CHECK(out->GetNumberOfPoints() == 0, "empty input: empty output");
  CHECK(messages.Warnings == 1 && messages.Errors == 0, "empty input: one warning");

  // Points and vertex cells only: zero triangles.
  messages.Reset();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < 5; ++i)
  {
    points->InsertNextPoint(static_cast<double>(i), 0.0, 0.0);
    verts->InsertNextCell(1, &i);
  }
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  cloud->SetVerts(verts);
  out = Run(sampler, cloud, &status);
  CHECK(status == 1, "no triangles is legal");
  CHECK(
    out->GetNumberOfPoints() == 0 && out->GetNumberOfCells() == 0, "no triangles: empty output");
  CHECK(messages.Errors == 0 && messages.Warnings >= 1 &&
          messages.Last.find("no triangle") != std::string::npos,
    "no triangles: a warning, got " << messages.Warnings << ": " << messages.Last);
}

// --- bad parameters: a clean error naming the parameter (see also TestErrorsAndLimits) --
void TestBadParameters()
{
  const double centre[3] = { 0.0, 0.0, 0.0 };
  vtkSmartPointer<vtkPolyData> sphere = MakeSphere(1.0, centre);
  vtkNew<vtkSurfaceSampler> sampler;
  MessageCounter messages(sampler);
  int status = 1;

  // Out-of-range values are kept by the setters and refused when the filter runs.
  sampler->SetTrials(0);
  CHECK(sampler->GetTrials() == 0, "the setter keeps what it is given");
  vtkSmartPointer<vtkPolyData> out = Run(sampler, sphere, &status);
  CHECK(status == 0 && messages.Errors == 1 && out->GetNumberOfPoints() == 0,
    "Trials 0: an error and an empty output");
  CHECK(messages.Last.find("Trials must be >= 1, got 0") != std::string::npos,
    "the error names the parameter, the range and the value: " << messages.Last);
  sampler->SetTrials(10);

  // A negative distance is an error that names the property.
  sampler->SetDistanceNormToEuclidean();
  sampler->SetDensity(40.0);
  sampler->SetMinimumDistance(-1.0);
  messages.Reset();
  out = Run(sampler, sphere, &status);
  CHECK(status == 0 && messages.Errors == 1, "a negative MinimumDistance must be an error");
  CHECK(messages.Last.find("MinimumDistance must be positive") != std::string::npos,
    "error names MinimumDistance: " << messages.Last);
  CHECK(out->GetNumberOfPoints() == 0, "no output after an error");

  // A tiny distance: the core refuses it before allocating, with readable numbers.
  messages.Reset();
  sampler->SetMinimumDistance(1e-9);
  out = Run(sampler, sphere, &status);
  CHECK(status == 0, "a tiny MinimumDistance must fail cleanly");
  CHECK(messages.Errors == 1, "one error for a tiny MinimumDistance");
  CHECK(out->GetNumberOfPoints() == 0, "no output after an error");
  CHECK(messages.Last.find("MinimumDistance 1e-09") != std::string::npos &&
          messages.Last.find("0.000000") == std::string::npos &&
          messages.Last.find("e+") != std::string::npos,
    "numbers in %g form: " << messages.Last);

  // A scale factor of zero is an error too.
  messages.Reset();
  sampler->SetMinimumDistance(0.05);
  sampler->SetScale(1.0, 0.0, 1.0);
  out = Run(sampler, sphere, &status);
  CHECK(status == 0 && messages.Errors == 1, "a zero Scale factor must be an error");
  CHECK(messages.Last.find("Scale must be finite and > 0 on every axis, got (1, 0, 1)") !=
          std::string::npos,
    "error names the scale: " << messages.Last);

  // And the filter recovers once the parameters are fixed.
  messages.Reset();
  sampler->SetScale(1.0, 2.0, 1.0);
  sampler->SetOutputFrameToPrepared();
  out = Run(sampler, sphere, &status);
  CHECK(
    status == 1 && messages.Errors == 0 && out->GetNumberOfPoints() > 0, "recovers after errors");
  CHECK(MinimumPairwiseDistance(out->GetPoints()) >= 0.05 * (1.0 - 1e-12),
    "anisotropic scale: spacing holds in the prepared frame");
}

// --- PrintSelf names every property ------------------------------------------
void TestPrintSelf()
{
  vtkNew<vtkSurfaceSampler> sampler;
  std::ostringstream os;
  sampler->Print(os);
  for (const char* name : { "MinimumDistance", "Density", "Trials", "DistanceNorm", "Seed",
         "FillGaps", "NumberOfThreads", "NormalizeMesh", "Scale", "OutputFrame" })
  {
    CHECK(os.str().find(name) != std::string::npos, "PrintSelf misses " << name);
  }
  // Defaults as documented (and as the core sets them).
  CHECK(sampler->GetMinimumDistance() == 0.0 && sampler->GetDensity() == 40.0 &&
          sampler->GetTrials() == 10 && sampler->GetSeed() == 0 && sampler->GetFillGaps() == 1 &&
          sampler->GetNormalizeMesh() == 0 && sampler->GetNumberOfThreads() == 0 &&
          sampler->GetDistanceNorm() == vtkSurfaceSampler::EUCLIDEAN &&
          sampler->GetOutputFrame() == vtkSurfaceSampler::INPUT_UNITS,
    "documented defaults");
}

// --- with its defaults the output overlays the input, in its units -----------
void TestDefaultsOverlayTheInput()
{
  // A sphere of diameter 40 far from the origin, sampled with every default.
  const double centre[3] = { 1000.0, -50.0, 20.0 };
  const double radius = 20.0;
  vtkSmartPointer<vtkPolyData> sphere = MakeSphere(radius, centre);
  vtkNew<vtkSurfaceSampler> sampler;
  MessageCounter messages(sampler);
  int status = 0;
  vtkSmartPointer<vtkPolyData> out = Run(sampler, sphere, &status);
  CHECK(
    status == 1 && messages.Errors == 0 && messages.Warnings == 0, "defaults must sample cleanly");
  double bounds[6];
  sphere->GetBounds(bounds);
  const double longest =
    std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
  const double d = 0.02 * longest;
  CHECK(std::abs(FieldValue(out, "MinimumDistance") - d) < 1e-12 * d,
    "automatic d = 0.02 longest side");
  CHECK(FieldValue(out, "MinimumDistanceAutomatic") == 1, "automatic recorded");
  CHECK(FieldString(out, "LengthUnit") == "InputUnits", "lengths in input units");
  CHECK(FieldString(out, "OutputFrame") == "InputUnits", "output in input units");
  auto* spacing = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Spacing"));
  CHECK(spacing && std::abs(spacing->GetValue(0) - d) < 1e-6 * d, "Spacing is d in input units");
  CHECK(
    MinimumPairwiseDistance(out->GetPoints()) >= d * (1.0 - 1e-9), "spacing holds in input units");
  double worst = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double p[3];
    out->GetPoint(i, p);
    const double r = std::sqrt(vtkMath::Distance2BetweenPoints(p, centre));
    worst = std::max(worst, std::abs(r - radius));
  }
  // The tessellated sphere's chords sit inside the round one by at most a few percent.
  CHECK(worst < 0.02 * radius, "samples lie on the input sphere (off by " << worst << ")");
  // About as many samples as the normalised default of the paper (area pi / (pi d^2) scale).
  const vtkIdType n = out->GetNumberOfPoints();
  CHECK(n > 1500 && n < 6000, "sample count " << n << " for an automatic d on a sphere");
}

} // namespace

int main()
{
  TestSphere();
  TestDeterminism();
  TestMixedPolyData();
  TestImageData();
  TestEmptyInput();
  TestBadParameters();
  TestPrintSelf();
  TestDefaultsOverlayTheInput();
  if (failures > 0)
  {
    std::cerr << failures << " check(s) failed" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "all checks passed" << std::endl;
  return EXIT_SUCCESS;
}
