// Tests vtkVolumeGridSampler through its VTK interface: exact count on a
// cube, clearance and spacing on a sphere, arrays and field data, the signed
// distance field cache (not rebuilt when only sampling parameters change),
// invert, obstacles, output frame, thread independence, thin objects and
// bad parameters.

#include "vtkVolumeGridSampler.h"

#include "LeavenVolumeTestChecks.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkCubeSource.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkStringArray.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <unordered_map>
#include <vector>

namespace
{

// --- a cube whose side is a multiple of 2r is filled exactly ----------------
void TestCubeCount()
{
  vtkNew<vtkCubeSource> cube; // unwelded faces: the robust sign handles it
  cube->SetXLength(3.0);
  cube->SetYLength(3.0);
  cube->SetZLength(3.0);
  cube->SetCenter(1.0, 2.0, 3.0);
  vtkNew<vtkVolumeGridSampler> sampler;
  UsePaperWorkflow(sampler.GetPointer());
  MessageCounter messages(sampler);
  sampler->SetInputConnection(cube->GetOutputPort());
  sampler->SetRadius(0.025); // normalised side 1 = 20 cells of 2r
  for (int lattice :
    { vtkVolumeGridSampler::SIMPLE_CUBIC, vtkVolumeGridSampler::FACE_CENTERED_CUBIC })
  {
    sampler->SetLattice(lattice);
    CHECK(Update(sampler) == 1, "sampling a cube must succeed");
    vtkPolyData* out = sampler->GetOutput();
    const vtkIdType n = out->GetNumberOfPoints();
    if (lattice == vtkVolumeGridSampler::SIMPLE_CUBIC)
    {
      CHECK(n == 8000, "a unit cube holds 20^3 simple cubic particles of radius 0.025, got " << n);
      CHECK(std::abs(FieldValue(out, "DensityRatio") - 1.0) < 1e-9,
        "density ratio " << FieldValue(out, "DensityRatio"));
    }
    else
    {
      // FCC: about 0.74 / 0.52 as many, minus the boundary layers the cube's size cuts.
      CHECK(n > 9000 && n < 11400, "FCC count " << n);
    }
    CHECK(std::abs(FieldValue(out, "Volume") - 1.0) < 1e-9,
      "cube volume " << FieldValue(out, "Volume"));
    const double spacing = MinimumSpacing(out->GetPoints(), 0.06);
    CHECK(spacing >= 0.05 * (1 - 1e-12) && spacing <= 0.05 * (1 + 1e-12),
      "nearest neighbours at 2r, got " << spacing);
    double bounds[6];
    out->GetBounds(bounds);
    for (int a = 0; a < 3; ++a)
    {
      CHECK(
        bounds[2 * a] >= -0.5 + 0.025 * (1 - 1e-6) && bounds[2 * a + 1] <= 0.5 - 0.025 * (1 - 1e-6),
        "spheres inside the cube, axis " << a);
    }
  }
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
}

// --- the sphere: arrays, field data, clearance; the field cache ---------------
void TestSphereAndCache()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(2.0);
  sphere->SetCenter(5.0, -1.0, 0.5);
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(32);
  vtkNew<vtkVolumeGridSampler> sampler;
  UsePaperWorkflow(sampler.GetPointer());
  MessageCounter messages(sampler);
  sampler->SetInputConnection(sphere->GetOutputPort());
  sampler->SetRadius(0.03);
  CHECK(sampler->GetComputeSignedDistance() == 0, "no signed distances by default");
  sampler->ComputeSignedDistanceOn();
  CHECK(Update(sampler) == 1, "sampling a sphere must succeed");
  vtkSmartPointer<vtkPolyData> out = Copy(sampler);
  const vtkIdType n = out->GetNumberOfPoints();
  // Normalised: a ball of radius 0.5; clearance r leaves radius 0.47: 0.435 / (0.06^3) ~ 2000.
  CHECK(n > 1700 && n < 2300, "unexpected count " << n);
  CHECK(
    out->GetNumberOfVerts() == n && out->GetNumberOfCells() == n, "one vertex cell per particle");
  CHECK(out->GetPoints()->GetDataType() == VTK_DOUBLE, "double precision points");
  auto* radius = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Radius"));
  auto* sd = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("SignedDistance"));
  CHECK(radius && radius->GetNumberOfTuples() == n, "float Radius array");
  CHECK(sd && sd->GetNumberOfTuples() == n, "float SignedDistance array");
  if (radius && sd)
  {
    CHECK(std::abs(radius->GetValue(0) - 0.03f) < 1e-7, "Radius " << radius->GetValue(0));
    float worst = -1e30f;
    for (vtkIdType i = 0; i < n; ++i)
    {
      worst = std::max(worst, sd->GetValue(i));
    }
    CHECK(worst < -0.03 * 0.95, "every particle at least r inside (SDF value), worst " << worst);
    double p[3];
    for (vtkIdType i = 0; i < n; ++i)
    {
      out->GetPoint(i, p);
      const double analytic = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 0.5;
      if (!(std::abs(sd->GetValue(i) - analytic) <
            2e-3)) // the 64 x 32 sphere is within 1e-3 of the ball
      {
        CHECK(false,
          "SignedDistance " << sd->GetValue(i) << " at " << i << ", the ball's " << analytic);
        break;
      }
    }
  }
  double p[3];
  for (vtkIdType i = 0; i < n; ++i)
  {
    out->GetPoint(i, p);
    const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (rho > 0.5 - 0.03 + 1e-9)
    {
      CHECK(false, "particle " << i << " pokes out of the ball (|p| = " << rho << ")");
      break;
    }
  }
  CHECK(MinimumSpacing(out->GetPoints(), 0.07) >= 0.06 * (1 - 1e-12), "no pair closer than 2r");
  CHECK(FieldValue(out, "Particles") == n, "Particles field");
  CHECK(
    FieldString(out, "Lattice") == "SimpleCubic", "Lattice field " << FieldString(out, "Lattice"));
  CHECK(FieldString(out, "LatticeOrigin") == "BoundingBox", "LatticeOrigin field");
  CHECK(FieldValue(out, "Radius") == 0.03, "Radius field");
  CHECK(FieldValue(out, "SurfaceClearance") == 1.0, "SurfaceClearance field");
  CHECK(FieldValue(out, "Invert") == 0, "Invert field");
  CHECK(FieldValue(out, "SdfTolerance") == 0.0, "SdfTolerance field: no octree by default");
  CHECK(FieldValue(out, "SdfLeaves") == 0, "SdfLeaves field: no octree");
  CHECK(FieldValue(out, "ComputeSignedDistance") == 1, "ComputeSignedDistance field");
  CHECK(std::abs(FieldValue(out, "VolumePerParticle") - 0.06 * 0.06 * 0.06) < 1e-15,
    "VolumePerParticle field");
  const double ratio = FieldValue(out, "DensityRatio");
  CHECK(ratio > 0.75 && ratio < 0.95, "density ratio of a ball with clearance r " << ratio);
  CHECK(std::abs(ratio - n * 0.06 * 0.06 * 0.06 / FieldValue(out, "Volume")) < 1e-9,
    "density ratio definition");
  CHECK(FieldValue(out, "SdfRebuilt") == 1, "the first run builds the field");
  CHECK(sampler->GetSdfBuilds() == 1, "one field built, got " << sampler->GetSdfBuilds());

  // Sampling parameters only: the field is reused.
  const vtkIdType processBuilds = vtkVolumeGridSampler::GetProcessSdfBuildCount();
  sampler->SetRadius(0.02);
  CHECK(Update(sampler) == 1, "new radius");
  const vtkIdType finer = sampler->GetOutput()->GetNumberOfPoints();
  CHECK(finer > 2 * n, "a smaller radius gives more particles: " << finer << " vs " << n);
  sampler->SetLattice(vtkVolumeGridSampler::HEXAGONAL_CLOSE_PACKED);
  sampler->SetSurfaceClearance(0.5);
  sampler->SetLatticeOrigin(vtkVolumeGridSampler::WORLD);
  sampler->SetInvert(1);
  sampler->SetBoxPadding(2.0);
  sampler->SetOutputFrame(vtkVolumeGridSampler::INPUT_UNITS);
  sampler->SetNumberOfThreads(1);
  sampler->ComputeSignedDistanceOff();
  CHECK(Update(sampler) == 1, "other sampling parameters");
  CHECK(!sampler->GetOutput()->GetPointData()->GetArray("SignedDistance"),
    "no SignedDistance unless asked");
  CHECK(FieldString(sampler->GetOutput(), "Lattice") == "HexagonalClosePacked", "lattice changed");
  CHECK(FieldValue(sampler->GetOutput(), "SdfRebuilt") == 0, "the field is reused");
  CHECK(sampler->GetSdfBuilds() == 1, "still one field built, got " << sampler->GetSdfBuilds());
  CHECK(vtkVolumeGridSampler::GetProcessSdfBuildCount() == processBuilds,
    "no field built in the process");

  CheckFieldRebuilds(sampler, sphere, processBuilds);
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
}

// --- invert, obstacles, input units, threads -----------------------------------
void TestInvertObstaclesFrames()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(24);
  vtkNew<vtkVolumeGridSampler> sampler;
  UsePaperWorkflow(sampler.GetPointer());
  MessageCounter messages(sampler);
  sampler->SetInputConnection(sphere->GetOutputPort());
  sampler->SetRadius(0.025);
  sampler->SetInvert(1);
  sampler->SetBoxPadding(4.0);
  sampler->ComputeSignedDistanceOn();
  CHECK(Update(sampler) == 1, "inverted sampling");
  vtkSmartPointer<vtkPolyData> out = Copy(sampler);
  double p[3];
  bool outside = out->GetNumberOfPoints() > 1000;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints() && outside; ++i)
  {
    out->GetPoint(i, p);
    outside =
      std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) >= 0.49 + 0.025 &&
      std::max({ std::abs(p[0]), std::abs(p[1]), std::abs(p[2]) }) <= 0.5 + 3 * 0.025 + 1e-9;
  }
  CHECK(outside, "inverted: particles between the ball and the padded box");
  auto* sd = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("SignedDistance"));
  CHECK(sd && sd->GetRange()[0] > 0.0, "inverted: signed distances positive");

  // Obstacles: a small ball inside a cube, given in the input's coordinates.
  vtkNew<vtkCubeSource> cube;
  cube->SetXLength(4.0);
  cube->SetYLength(4.0);
  cube->SetZLength(4.0);
  cube->SetCenter(10.0, 0.0, 0.0);
  vtkNew<vtkSphereSource> ball;
  ball->SetRadius(1.0);
  ball->SetCenter(10.5, 0.0, 0.0); // normalised: radius 0.25 at (0.125, 0, 0)
  ball->SetThetaResolution(48);
  ball->SetPhiResolution(24);
  vtkNew<vtkVolumeGridSampler> filler;
  UsePaperWorkflow(filler.GetPointer());
  filler->SetInputConnection(cube->GetOutputPort());
  filler->SetRadius(0.025);
  CHECK(Update(filler) == 1, "cube without obstacle");
  const vtkIdType free = filler->GetOutput()->GetNumberOfPoints();
  filler->AddObstacleConnection(ball->GetOutputPort());
  CHECK(filler->GetNumberOfObstacles() == 1, "one obstacle");
  CHECK(Update(filler) == 1, "cube with an obstacle");
  vtkSmartPointer<vtkPolyData> around = Copy(filler);
  CHECK(FieldValue(around, "Obstacles") == 1, "Obstacles field");
  CHECK(filler->GetSdfBuilds() == 2, "mesh and obstacle fields");
  // Ball volume 0.065 plus the clearance shell: some 600 particles of 1.25e-4 fewer.
  CHECK(free - around->GetNumberOfPoints() > 500,
    "the obstacle removed " << free - around->GetNumberOfPoints());
  bool clear = true;
  for (vtkIdType i = 0; i < around->GetNumberOfPoints() && clear; ++i)
  {
    around->GetPoint(i, p);
    clear = std::sqrt((p[0] - 0.125) * (p[0] - 0.125) + p[1] * p[1] + p[2] * p[2]) >= 0.245 + 0.025;
  }
  CHECK(clear, "no particle within r of the obstacle");
  filler->SetRadius(0.03);
  CHECK(Update(filler) == 1, "new radius with an obstacle");
  CHECK(filler->GetSdfBuilds() == 2, "obstacle field cached too");
  filler->RemoveAllObstacles();
  filler->SetRadius(0.025);
  CHECK(Update(filler) == 1, "obstacle removed");
  CHECK(filler->GetOutput()->GetNumberOfPoints() == free, "same count as before the obstacle");

  // Input units: the same particles mapped onto the input (a uniform map: x4, shifted).
  filler->SetOutputFrame(vtkVolumeGridSampler::INPUT_UNITS);
  CHECK(Update(filler) == 1, "input units");
  vtkPolyData* mapped = filler->GetOutput();
  CHECK(mapped->GetNumberOfPoints() == free, "input units: same count");
  double b[6];
  mapped->GetBounds(b);
  CHECK(
    b[0] >= 8.0 + 0.1 - 1e-6 && b[1] <= 12.0 - 0.1 + 1e-6, "input units: inside the input cube");
  auto* radius = vtkFloatArray::SafeDownCast(mapped->GetPointData()->GetArray("Radius"));
  CHECK(radius && std::abs(radius->GetValue(0) - 0.1f) < 1e-6, "input units: Radius scaled by 4");

  // Threads: the same output.
  filler->SetOutputFrame(vtkVolumeGridSampler::PREPARED);
  filler->SetLattice(vtkVolumeGridSampler::BODY_CENTERED_CUBIC);
  filler->SetNumberOfThreads(1);
  CHECK(Update(filler) == 1, "1 thread");
  vtkSmartPointer<vtkPolyData> one = Copy(filler);
  filler->SetNumberOfThreads(2);
  CHECK(Update(filler) == 1, "2 threads");
  vtkPolyData* two = filler->GetOutput();
  bool same = one->GetNumberOfPoints() == two->GetNumberOfPoints();
  double q[3];
  for (vtkIdType i = 0; i < one->GetNumberOfPoints() && same; ++i)
  {
    one->GetPoint(i, p);
    two->GetPoint(i, q);
    same = p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
  }
  CHECK(same, "1 and 2 threads give identical output");
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
}

// --- thin objects and bad parameters ------------------------------------------
void TestThinAndBad()
{
  vtkNew<vtkVolumeGridSampler> sampler;
  UsePaperWorkflow(sampler.GetPointer());
  CheckThinAndBad(sampler);
}

} // namespace

// --- with its defaults the output overlays the input, in its units -----------
void TestDefaultsOverlayTheInput()
{
  // A cube of side 40 away from the origin: the automatic r is 0.02 * 40 =
  // 0.8, so 2r = 1.6 divides the side 25 times and 25^3 particles fit.
  vtkNew<vtkCubeSource> cube;
  cube->SetXLength(40.0);
  cube->SetYLength(40.0);
  cube->SetZLength(40.0);
  cube->SetCenter(120.0, -20.0, 20.0);
  vtkNew<vtkVolumeGridSampler> sampler;
  MessageCounter messages(sampler);
  sampler->SetInputConnection(cube->GetOutputPort());
  CHECK(sampler->GetRadius() == 0.0 && sampler->GetNormalizeMesh() == 0 &&
          sampler->GetOutputFrame() == vtkVolumeGridSampler::INPUT_UNITS,
    "defaults: automatic radius, input units");
  CHECK(Update(sampler) == 1 && messages.Errors == 0,
    "defaults must sample cleanly: " << messages.Last);
  vtkPolyData* out = sampler->GetOutput();
  CHECK(
    out->GetNumberOfPoints() == 25 * 25 * 25, "25^3 particles, got " << out->GetNumberOfPoints());
  CHECK(std::abs(FieldValue(out, "Radius") - 0.8) < 1e-12,
    "automatic r recorded: " << FieldValue(out, "Radius"));
  CHECK(FieldValue(out, "RadiusAutomatic") == 1, "automatic recorded");
  CHECK(FieldString(out, "LengthUnit") == "InputUnits", "lengths in input units");
  auto* radius = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Radius"));
  auto* spacing = vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Spacing"));
  CHECK(radius && std::abs(radius->GetValue(0) - 0.8f) < 1e-6, "Radius array is r");
  CHECK(spacing && std::abs(spacing->GetValue(0) - 1.6f) < 1e-6, "Spacing array is 2r");
  double bounds[6];
  out->GetBounds(bounds);
  const double lo[3] = { 100.0, -40.0, 0.0 };
  for (int a = 0; a < 3; ++a)
  {
    CHECK(bounds[2 * a] >= lo[a] + 0.8 - 1e-9 && bounds[2 * a + 1] <= lo[a] + 40.0 - 0.8 + 1e-9,
      "spheres inside the input cube, axis " << a);
  }
  sampler->SetRadius(-1.0);
  messages.Reset();
  CHECK(Update(sampler) == 0 && messages.Errors == 1, "a negative Radius is an error");
  CHECK(messages.Last.find("Radius must be positive") != std::string::npos,
    "names Radius: " << messages.Last);
}

int main()
{
  TestCubeCount();
  TestDefaultsOverlayTheInput();
  TestSphereAndCache();
  TestInvertObstaclesFrames();
  TestThinAndBad();
  if (failures)
  {
    std::cerr << failures << " check(s) failed" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "vtkVolumeGridSampler: all checks passed" << std::endl;
  return EXIT_SUCCESS;
}
