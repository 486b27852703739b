// Tests vtkVolumeBlueNoiseSampler through its VTK interface: spacing and
// clearance on a sphere (against the sphere mesh's exact distance), arrays and
// field data, the signed distance field cache (not rebuilt when only sampling
// parameters change), seed and thread (in)dependence, output frame, obstacles,
// invert, relaxation, thin objects and bad parameters.

#include "vtkVolumeBlueNoiseSampler.h"

#include "LeavenVolumeTestChecks.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkCubeSource.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkStaticCellLocator.h"
#include "vtkStringArray.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <unordered_map>
#include <vector>

namespace
{

std::array<double, 3> FieldVector(vtkPolyData* data, const char* name)
{
  vtkDataArray* array = data->GetFieldData()->GetArray(name);
  if (!array || array->GetNumberOfComponents() != 3 || array->GetNumberOfTuples() < 1)
  {
    return { std::nan(""), std::nan(""), std::nan("") };
  }
  return { array->GetComponent(0, 0), array->GetComponent(0, 1), array->GetComponent(0, 2) };
}

/**
 * The exact signed distance to a closed convex triangle mesh (a vtkSphereSource
 * is one), placed in the sampler's prepared frame with the map the sampler
 * recorded: the exact point-triangle distance from a cell locator, negative
 * where the point is inside every face plane.
 */
class ConvexMesh
{
public:
  ConvexMesh(
    vtkPolyData* mesh, const std::array<double, 3>& scale, const std::array<double, 3>& translation)
  {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    double p[3], centre[3] = { 0, 0, 0 };
    for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
    {
      mesh->GetPoint(i, p);
      for (int a = 0; a < 3; ++a)
      {
        p[a] = scale[a] * p[a] + translation[a];
        centre[a] += p[a] / mesh->GetNumberOfPoints();
      }
      points->InsertNextPoint(p);
    }
    this->Mesh->SetPoints(points);
    this->Mesh->SetPolys(mesh->GetPolys());
    this->Locator->SetDataSet(this->Mesh);
    this->Locator->BuildLocator();
    // Outward face planes (the centroid of the vertices is inside a convex mesh).
    vtkCellArray* polys = this->Mesh->GetPolys();
    vtkIdType n;
    const vtkIdType* ids;
    for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
    {
      double a[3], b[3], c[3], u[3], v[3], normal[3];
      points->GetPoint(ids[0], a);
      points->GetPoint(ids[1], b);
      points->GetPoint(ids[2], c);
      vtkMath::Subtract(b, a, u);
      vtkMath::Subtract(c, a, v);
      vtkMath::Cross(u, v, normal);
      if (vtkMath::Normalize(normal) < 1e-14)
      {
        continue;
      }
      double toCentre[3];
      vtkMath::Subtract(centre, a, toCentre);
      if (vtkMath::Dot(normal, toCentre) > 0)
      {
        vtkMath::MultiplyScalar(normal, -1.0);
      }
      this->Planes.push_back({ normal[0], normal[1], normal[2], vtkMath::Dot(normal, a) });
    }
  }

  double SignedDistance(const double p[3])
  {
    double closest[3], d2;
    vtkIdType cell;
    int sub;
    this->Locator->FindClosestPoint(p, closest, cell, sub, d2);
    bool inside = true;
    for (const auto& plane : this->Planes)
    {
      inside = inside && plane[0] * p[0] + plane[1] * p[1] + plane[2] * p[2] - plane[3] < 0.0;
    }
    return inside ? -std::sqrt(d2) : std::sqrt(d2);
  }

private:
  vtkNew<vtkPolyData> Mesh;
  vtkNew<vtkStaticCellLocator> Locator;
  std::vector<std::array<double, 4>> Planes;
};

bool SamePoints(vtkPolyData* a, vtkPolyData* b)
{
  if (a->GetNumberOfPoints() != b->GetNumberOfPoints())
  {
    return false;
  }
  double p[3], q[3];
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2])
    {
      return false;
    }
  }
  return true;
}

/// Largest signed distance of the particles to \p mesh (-VTK_DOUBLE_MAX without particles).
double WorstSignedDistance(vtkPolyData* particles, ConvexMesh& mesh)
{
  double worst = -VTK_DOUBLE_MAX, p[3];
  for (vtkIdType i = 0; i < particles->GetNumberOfPoints(); ++i)
  {
    particles->GetPoint(i, p);
    worst = std::max(worst, mesh.SignedDistance(p));
  }
  return worst;
}

// --- a sphere: spacing, clearance, arrays, field data; cache; seed; threads ----
void TestSphere()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(2.0);
  sphere->SetCenter(5.0, -1.0, 0.5);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(24);
  vtkNew<vtkVolumeBlueNoiseSampler> sampler;
  UsePaperWorkflow(sampler.GetPointer());
  MessageCounter messages(sampler);
  sampler->SetInputConnection(sphere->GetOutputPort());
  const double r = 0.03;
  sampler->SetRadius(r);
  sampler->SetNumberOfThreads(2);
  CHECK(sampler->GetComputeDensityStatistics() == 0, "density statistics on request only");
  CHECK(Update(sampler) == 1, "sampling a sphere must succeed");
  vtkSmartPointer<vtkPolyData> plain = Copy(sampler);
  CHECK(std::isnan(FieldValue(plain, "DensitySpreadBefore")) &&
          std::isnan(FieldValue(plain, "RestVolume")) &&
          FieldValue(plain, "InteriorParticles") == 0 &&
          FieldValue(plain, "ComputeDensityStatistics") == 0,
    "without ComputeDensityStatistics (nor Relax) no density statistics");
  sampler->SetComputeDensityStatistics(1);
  CHECK(Update(sampler) == 1, "sampling a sphere with density statistics must succeed");
  vtkSmartPointer<vtkPolyData> out = Copy(sampler);
  CHECK(SamePoints(out, plain), "the statistics do not change the particles");
  const vtkIdType n = out->GetNumberOfPoints();
  // Normalised: a ball of radius 0.5, shrunk by r: 0.405 / (0.06)^3 = 1875 simple cubic
  // cells; a maximal random packing at 2r holds roughly 0.7 to 1.1 times that.
  CHECK(n > 1200 && n < 2200, "unexpected count " << n);
  CHECK(
    out->GetNumberOfVerts() == n && out->GetNumberOfCells() == n, "one vertex cell per particle");
  CHECK(out->GetPoints()->GetDataType() == VTK_DOUBLE, "double precision points");
  auto* radius = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Radius"));
  CHECK(radius && radius->GetNumberOfTuples() == n, "float Radius array");
  if (radius && n > 0)
  {
    CHECK(radius->GetValue(0) == static_cast<float>(r), "Radius " << radius->GetValue(0));
  }
  const double spacing = MinimumSpacing(out->GetPoints(), 2.5 * r);
  CHECK(spacing >= 2 * r * (1 - 1e-12), "no pair closer than 2r, got " << spacing);
  CHECK(spacing < 2.2 * r, "a packing this dense has near-touching pairs, closest " << spacing);

  // Inside the sphere mesh, at least r from it (exactly, in the prepared frame).
  ConvexMesh mesh(sphere->GetOutput(), FieldVector(out, "ToPreparedScale"),
    FieldVector(out, "ToPreparedTranslation"));
  const double worst = WorstSignedDistance(out, mesh);
  CHECK(worst <= -r * (1 - 1e-6),
    "every particle inside with clearance r, worst signed distance " << worst);
  // The same from the analytic sphere: normalised, a ball of radius 0.5 at the origin.
  double p[3], farthest = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    out->GetPoint(i, p);
    farthest = std::max(farthest, std::sqrt(vtkMath::Dot(p, p)));
  }
  CHECK(farthest <= 0.5 - r + 1e-9, "particles poke out of the ball: |p| up to " << farthest);
  CHECK(farthest > 0.5 - 2.5 * r, "the packing reaches the boundary: |p| up to " << farthest);

  // Field data: every parameter and the statistics.
  for (const char* name : { "Radius", "OutputRadius", "Density", "Trials", "Seed",
         "SurfaceClearance", "Invert", "BoxPadding", "Maximal", "Relax", "RelaxIterations",
         "ComputeDensityStatistics", "RestDensity", "SdfTolerance", "SdfMaximumDepth",
         "SdfMaximumDegree", "MaximumParticles", "NumberOfThreads", "ThreadsUsed", "Obstacles",
         "Particles", "Cells", "InsideCells", "AfterTrials", "AfterFill", "FillRounds", "Volume",
         "LatticeRatio", "InteriorParticles", "DensityMeanBefore", "DensitySpreadBefore",
         "DensityMeanAfter", "DensitySpreadAfter", "RestVolume", "MinimumDistanceAfterRelax",
         "SuggestedMass", "RelaxRefilled", "SecondsRefill", "SecondsDensityStatistics",
         "SdfRebuilt", "SdfBuilds", "SdfLeaves", "SdfCoefficients", "SecondsSdf", "SecondsSetup",
         "SecondsTrials", "SecondsFill", "SecondsRelax", "NormalizeMesh", "InputTriangles" })
  {
    CHECK(!std::isnan(FieldValue(out, name)), "field " << name << " missing");
  }
  CHECK(FieldString(out, "Filter") == "vtkVolumeBlueNoiseSampler",
    "Filter field " << FieldString(out, "Filter"));
  CHECK(FieldString(out, "OutputFrame") == "Prepared", "OutputFrame field");
  CHECK(FieldValue(out, "Radius") == r, "Radius field");
  CHECK(FieldValue(out, "Density") == 10.0 && FieldValue(out, "Trials") == 10,
    "Density and Trials fields");
  CHECK(FieldValue(out, "Seed") == 0 && FieldValue(out, "Maximal") == 1 &&
          FieldValue(out, "Relax") == 0,
    "Seed, Maximal and Relax fields");
  CHECK(FieldValue(out, "NumberOfThreads") == 2, "NumberOfThreads field");
  CHECK(FieldValue(out, "Particles") == n && FieldValue(out, "AfterFill") == n,
    "Particles and AfterFill");
  CHECK(FieldValue(out, "AfterTrials") > 0.7 * n && FieldValue(out, "AfterTrials") < n,
    "the trials place most particles and the fill adds some: " << FieldValue(out, "AfterTrials")
                                                               << " of " << n);
  CHECK(FieldValue(out, "FillRounds") >= 1, "fill rounds");
  CHECK(FieldValue(out, "Cells") > n, "more cells than particles");
  const double volume = FieldValue(out, "Volume");
  // The inscribed polyhedron's volume: a little less than the ball's 0.5236.
  CHECK(volume > 0.51 && volume < 0.5236, "volume " << volume);
  CHECK(std::abs(FieldValue(out, "LatticeRatio") - n * 8 * r * r * r / volume) < 1e-9,
    "lattice ratio definition");
  CHECK(FieldValue(out, "SuggestedMass") == 0.0, "no rest density given, no suggested mass");
  CHECK(FieldValue(out, "InteriorParticles") > 0 && FieldValue(out, "InteriorParticles") < n,
    "interior count");
  CHECK(FieldValue(out, "DensityMeanBefore") > 0 &&
          FieldValue(out, "DensityMeanAfter") == FieldValue(out, "DensityMeanBefore"),
    "density statistics without relaxation");
  CHECK(FieldValue(out, "MinimumDistanceAfterRelax") == 0, "no relaxation, no relaxed distance");
  CHECK(FieldValue(plain, "SdfRebuilt") == 1 && FieldValue(out, "SdfRebuilt") == 0 &&
          FieldValue(out, "SdfBuilds") == 1,
    "the first run builds the field, the statistics' run reuses it");
  CHECK(sampler->GetSdfBuilds() == 1, "one field built, got " << sampler->GetSdfBuilds());

  // Threads: the same output.
  sampler->SetNumberOfThreads(1);
  CHECK(Update(sampler) == 1, "1 thread");
  CHECK(SamePoints(out, sampler->GetOutput()), "1 and 2 threads give identical output");

  // Sampling parameters only: the field is reused.
  const vtkIdType processBuilds = vtkVolumeBlueNoiseSampler::GetProcessSdfBuildCount();
  sampler->SetSeed(7);
  CHECK(Update(sampler) == 1, "new seed");
  vtkSmartPointer<vtkPolyData> seeded = Copy(sampler);
  CHECK(!SamePoints(out, seeded), "another seed gives other particles");
  CHECK(std::abs(seeded->GetNumberOfPoints() - n) < 0.05 * n,
    "but about as many: " << seeded->GetNumberOfPoints());
  CHECK(FieldValue(seeded, "Seed") == 7 && FieldValue(seeded, "SdfRebuilt") == 0,
    "seed recorded, field reused");
  sampler->SetRadius(0.02);
  CHECK(Update(sampler) == 1, "new radius");
  CHECK(sampler->GetOutput()->GetNumberOfPoints() > 2.5 * n,
    "a smaller radius gives more particles: " << sampler->GetOutput()->GetNumberOfPoints() << " vs "
                                              << n);
  sampler->SetDensity(5.0);
  sampler->SetTrials(4);
  sampler->SetSurfaceClearance(0.5);
  sampler->SetMaximal(0);
  sampler->SetRelax(1);
  sampler->SetRelaxIterations(3);
  sampler->SetRestDensity(500.0);
  sampler->SetMaximumParticles(1000000);
  sampler->SetOutputFrame(vtkVolumeBlueNoiseSampler::INPUT_UNITS);
  sampler->SetNumberOfThreads(2);
  CHECK(Update(sampler) == 1, "other sampling parameters");
  CHECK(FieldValue(sampler->GetOutput(), "Trials") == 4 &&
          FieldValue(sampler->GetOutput(), "Relax") == 1,
    "parameters recorded");
  sampler->SetInvert(1);
  sampler->SetBoxPadding(2.0);
  CHECK(Update(sampler) == 1, "inverted");
  CHECK(FieldValue(sampler->GetOutput(), "SdfRebuilt") == 0, "the field is reused");
  CHECK(sampler->GetSdfBuilds() == 1, "still one field built, got " << sampler->GetSdfBuilds());
  CHECK(vtkVolumeBlueNoiseSampler::GetProcessSdfBuildCount() == processBuilds,
    "no field built in the process");

  CheckFieldRebuilds(sampler, sphere, processBuilds);
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
}

// --- output frame, invert, relaxation ----------------------------------------------
void TestFramesInvertRelax()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(3.0);
  sphere->SetCenter(-2.0, 1.0, 4.0);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(24);
  vtkNew<vtkVolumeBlueNoiseSampler> sampler;
  UsePaperWorkflow(sampler.GetPointer());
  MessageCounter messages(sampler);
  sampler->SetInputConnection(sphere->GetOutputPort());
  const double r = 0.04;
  sampler->SetRadius(r);
  CHECK(Update(sampler) == 1, "prepared frame");
  vtkSmartPointer<vtkPolyData> prepared = Copy(sampler);
  const auto scale = FieldVector(prepared, "ToPreparedScale");
  const auto translation = FieldVector(prepared, "ToPreparedTranslation");
  CHECK(std::abs(scale[0] - 1.0 / 6.0) < 1e-9, "normalisation scale " << scale[0]);

  // Input units: the same particles, mapped back (x6, shifted); the radius too.
  sampler->SetOutputFrame(vtkVolumeBlueNoiseSampler::INPUT_UNITS);
  CHECK(Update(sampler) == 1, "input units");
  vtkPolyData* mapped = sampler->GetOutput();
  CHECK(mapped->GetNumberOfPoints() == prepared->GetNumberOfPoints(), "input units: same count");
  double p[3], q[3], worstMap = 0.0;
  for (vtkIdType i = 0; i < mapped->GetNumberOfPoints(); ++i)
  {
    prepared->GetPoint(i, p);
    mapped->GetPoint(i, q);
    for (int a = 0; a < 3; ++a)
    {
      worstMap = std::max(worstMap, std::abs((p[a] - translation[a]) / scale[a] - q[a]));
    }
  }
  CHECK(
    worstMap < 1e-12, "input units: the inverse map of the prepared points, off by " << worstMap);
  auto* radius = vtkFloatArray::SafeDownCast(mapped->GetPointData()->GetArray("Radius"));
  CHECK(
    radius && std::abs(radius->GetValue(0) - 6.0 * r) < 1e-6, "input units: Radius scaled by 6");
  CHECK(std::abs(FieldValue(mapped, "OutputRadius") - 6.0 * r) < 1e-12, "OutputRadius field");
  {
    ConvexMesh inputMesh(sphere->GetOutput(), { 1, 1, 1 }, { 0, 0, 0 });
    CHECK(WorstSignedDistance(mapped, inputMesh) <= -6.0 * r * (1 - 1e-6),
      "input units: inside with clearance");
  }

  // Invert: between the ball and the box grown by 3r; clearance r from both.
  sampler->SetOutputFrame(vtkVolumeBlueNoiseSampler::PREPARED);
  sampler->SetInvert(1);
  sampler->SetBoxPadding(3.0);
  CHECK(Update(sampler) == 1, "inverted sampling");
  vtkSmartPointer<vtkPolyData> outside = Copy(sampler);
  CHECK(outside->GetNumberOfPoints() > 300, "inverted count " << outside->GetNumberOfPoints());
  {
    ConvexMesh mesh(sphere->GetOutput(), scale, translation);
    double nearest = VTK_DOUBLE_MAX, corner = 0.0;
    for (vtkIdType i = 0; i < outside->GetNumberOfPoints(); ++i)
    {
      outside->GetPoint(i, p);
      nearest = std::min(nearest, mesh.SignedDistance(p));
      corner = std::max({ corner, std::abs(p[0]), std::abs(p[1]), std::abs(p[2]) });
    }
    CHECK(nearest >= r * (1 - 1e-6),
      "inverted: every particle outside, r from the mesh; nearest " << nearest);
    CHECK(corner <= 0.5 + 2.0 * r + 1e-9,
      "inverted: inside the padded box with clearance, up to " << corner);
  }
  CHECK(
    MinimumSpacing(outside->GetPoints(), 2.5 * r) >= 2 * r * (1 - 1e-12), "inverted: spacing 2r");

  // Relaxation keeps the spacing and the clearance and evens out the density.
  sampler->SetInvert(0);
  sampler->SetRelax(1);
  sampler->SetRelaxIterations(10);
  CHECK(Update(sampler) == 1, "relaxed");
  vtkSmartPointer<vtkPolyData> relaxed = Copy(sampler);
  CHECK(relaxed->GetNumberOfPoints() ==
          FieldValue(relaxed, "AfterFill") + FieldValue(relaxed, "RelaxRefilled"),
    "relaxation keeps the particles, and the fill adds the ones that fit again");
  CHECK(!SamePoints(relaxed, prepared), "relaxation moves particles");
  CHECK(
    MinimumSpacing(relaxed->GetPoints(), 2.5 * r) >= 2 * r * (1 - 1e-12), "relaxed: spacing 2r");
  CHECK(FieldValue(relaxed, "MinimumDistanceAfterRelax") >= 1.0 - 1e-12, "relaxed distance field");
  CHECK(FieldValue(relaxed, "DensitySpreadAfter") <= FieldValue(relaxed, "DensitySpreadBefore"),
    "relaxation does not widen the density spread: " << FieldValue(relaxed, "DensitySpreadBefore")
                                                     << " -> "
                                                     << FieldValue(relaxed, "DensitySpreadAfter"));
  {
    ConvexMesh mesh(sphere->GetOutput(), scale, translation);
    CHECK(WorstSignedDistance(relaxed, mesh) <= -r * (1 - 1e-6), "relaxed: inside with clearance");
  }
  CHECK(FieldValue(relaxed, "SdfBuilds") == 1, "one field for all of it");
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
}

// --- obstacles ---------------------------------------------------------------------
void TestObstacles()
{
  vtkNew<vtkCubeSource> cube;
  cube->SetXLength(4.0);
  cube->SetYLength(4.0);
  cube->SetZLength(4.0);
  cube->SetCenter(10.0, 0.0, 0.0);
  vtkNew<vtkSphereSource> ball;
  ball->SetRadius(1.0);
  ball->SetCenter(10.5, 0.0, 0.0); // normalised: radius 0.25 at (0.125, 0, 0)
  ball->SetThetaResolution(32);
  ball->SetPhiResolution(16);
  vtkNew<vtkSphereSource> small;
  small->SetRadius(0.4);
  small->SetCenter(8.8, -1.2, 1.2); // normalised: radius 0.1 at (-0.3, -0.3, 0.3)
  small->SetThetaResolution(24);
  small->SetPhiResolution(12);

  vtkNew<vtkVolumeBlueNoiseSampler> sampler;

  UsePaperWorkflow(sampler.GetPointer());
  MessageCounter messages(sampler);
  sampler->SetInputConnection(cube->GetOutputPort());
  const double r = 0.025;
  sampler->SetRadius(r);
  CHECK(Update(sampler) == 1, "cube without obstacle");
  const vtkIdType free = sampler->GetOutput()->GetNumberOfPoints();
  CHECK(free > 5000, "cube count " << free);
  sampler->AddObstacleConnection(ball->GetOutputPort());
  sampler->AddObstacleConnection(small->GetOutputPort());
  CHECK(sampler->GetNumberOfObstacles() == 2, "two obstacles");
  CHECK(Update(sampler) == 1, "cube with obstacles");
  vtkSmartPointer<vtkPolyData> around = Copy(sampler);
  CHECK(FieldValue(around, "Obstacles") == 2, "Obstacles field");
  CHECK(sampler->GetSdfBuilds() == 3, "mesh and obstacle fields, got " << sampler->GetSdfBuilds());
  CHECK(FieldValue(around, "SdfRebuilt") == 1, "obstacle fields built");
  // The big ball and its clearance shell (radius 0.275, volume 0.087) hold ~ 0.087 / 1.25e-4 * 0.8
  // particles.
  CHECK(free - around->GetNumberOfPoints() > 400,
    "the obstacles removed " << free - around->GetNumberOfPoints());
  const auto scale = FieldVector(around, "ToPreparedScale");
  const auto translation = FieldVector(around, "ToPreparedTranslation");
  ConvexMesh ballMesh(ball->GetOutput(), scale, translation);
  ConvexMesh smallMesh(small->GetOutput(), scale, translation);
  double nearestBall = VTK_DOUBLE_MAX, nearestSmall = VTK_DOUBLE_MAX, p[3];
  for (vtkIdType i = 0; i < around->GetNumberOfPoints(); ++i)
  {
    around->GetPoint(i, p);
    nearestBall = std::min(nearestBall, ballMesh.SignedDistance(p));
    nearestSmall = std::min(nearestSmall, smallMesh.SignedDistance(p));
  }
  CHECK(nearestBall >= r * (1 - 1e-6),
    "no particle in or within r of the ball, nearest " << nearestBall);
  CHECK(nearestSmall >= r * (1 - 1e-6),
    "no particle in or within r of the small ball, nearest " << nearestSmall);
  CHECK(nearestBall < 1.5 * r, "the particles pack up to the ball, nearest " << nearestBall);
  CHECK(MinimumSpacing(around->GetPoints(), 2.5 * r) >= 2 * r * (1 - 1e-12),
    "spacing 2r with obstacles");

  // The obstacle fields are cached too, and kept per obstacle.
  sampler->SetRadius(0.03);
  sampler->SetSeed(3);
  CHECK(Update(sampler) == 1, "new radius with obstacles");
  CHECK(sampler->GetSdfBuilds() == 3, "obstacle fields cached, got " << sampler->GetSdfBuilds());
  CHECK(FieldValue(sampler->GetOutput(), "SdfRebuilt") == 0, "nothing rebuilt");
  ball->SetRadius(0.9);
  CHECK(Update(sampler) == 1, "a modified obstacle");
  CHECK(sampler->GetSdfBuilds() == 4,
    "a modified obstacle is built again, got " << sampler->GetSdfBuilds());
  sampler->RemoveAllObstacles();
  sampler->AddObstacleConnection(small->GetOutputPort());
  CHECK(Update(sampler) == 1, "one obstacle left");
  CHECK(sampler->GetSdfBuilds() == 4,
    "the remaining obstacle's field is kept, got " << sampler->GetSdfBuilds());
  CHECK(FieldValue(sampler->GetOutput(), "Obstacles") == 1, "one obstacle recorded");
  sampler->RemoveAllObstacles();
  sampler->SetRadius(r);
  sampler->SetSeed(0);
  CHECK(Update(sampler) == 1, "obstacles removed");
  CHECK(sampler->GetOutput()->GetNumberOfPoints() == free, "same count as before the obstacles");
  CHECK(sampler->GetSdfBuilds() == 4, "the mesh field was kept throughout");
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
}

// --- thin objects and bad parameters ------------------------------------------
void TestThinAndBad()
{
  vtkNew<vtkVolumeBlueNoiseSampler> sampler;
  UsePaperWorkflow(sampler.GetPointer());
  CheckThinAndBad(sampler);
}

} // namespace

int main()
{
  TestSphere();
  TestFramesInvertRelax();
  TestObstacles();
  TestThinAndBad();
  if (failures)
  {
    std::cerr << failures << " check(s) failed" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "vtkVolumeBlueNoiseSampler: all checks passed" << std::endl;
  return EXIT_SUCCESS;
}
