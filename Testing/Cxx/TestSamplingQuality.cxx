// Tests vtkSamplingQuality through its VTK interface, on cases with known
// answers: a simple cubic block filling a cube (spacing ratio 1, the lattice's
// density, the box's signed distance, the largest gap at a cell's centre), a
// sampled sphere (surface probes, maximal), any point set type with a Spacing
// array, the mesh's field reused, and bad input.

#include "vtkSamplingQuality.h"
#include "vtkSurfaceSampler.h"
#include "vtkVolumeGridSampler.h"

#include "LeavenTestUtilities.h"

#include "vtkCubeSource.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"

#include <cmath>
#include <cstdlib>

namespace
{

constexpr double kPi = 3.14159265358979323846;

int Update(vtkAlgorithm* algorithm)
{
  return algorithm->GetExecutive()->Update();
}

vtkDataArray* PointArray(vtkDataSet* data, const char* name)
{
  return data->GetPointData()->GetArray(name);
}

/// The unit cube [0, 1]^3 (unwelded faces: the robust sign handles them).
void MakeUnitCube(vtkCubeSource* cube)
{
  cube->SetBounds(0.0, 1.0, 0.0, 1.0, 0.0, 1.0);
}

double BoxSignedDistance(const double p[3])
{
  double outside = 0.0, inside = -VTK_DOUBLE_MAX;
  for (int a = 0; a < 3; ++a)
  {
    const double q = std::abs(p[a] - 0.5) - 0.5;
    outside += q > 0 ? q * q : 0.0;
    inside = std::max(inside, q);
  }
  return std::sqrt(outside) + std::min(inside, 0.0);
}

// --- a simple cubic block in its cube ---------------------------------------
void TestLatticeBlock()
{
  vtkNew<vtkCubeSource> cube;
  MakeUnitCube(cube);
  vtkNew<vtkVolumeGridSampler> grid;
  grid->SetInputConnection(cube->GetOutputPort());
  grid->SetNormalizeMesh(1);
  grid->SetOutputFrame(vtkLeavenAlgorithm::INPUT_UNITS);
  grid->SetRadius(0.05); // 10 cells of 2r per side
  vtkNew<vtkSamplingQuality> quality;
  MessageCounter messages(quality);
  quality->SetInputConnection(grid->GetOutputPort());
  quality->SetMeshConnection(cube->GetOutputPort());
  quality->SetSpacing(0.1);
  quality->SetRestDensity(1000.0);
  CHECK(Update(quality) == 1, "measuring a lattice block must succeed: " << messages.Last);
  CHECK(messages.Errors == 0 && messages.Warnings == 0, "no message expected: " << messages.Last);
  vtkPolyData* out = vtkPolyData::SafeDownCast(quality->GetOutputDataObject(0));
  CHECK(out && out->GetNumberOfPoints() == 1000, "the input's 1000 particles pass through");
  if (!out || out->GetNumberOfPoints() != 1000)
  {
    return;
  }
  CHECK(out->GetNumberOfVerts() == 1000, "the cells pass through");
  CHECK(PointArray(out, "Radius") != nullptr, "the input's arrays pass through");
  vtkDataArray* ratio = PointArray(out, "SpacingRatio");
  vtkDataArray* density = PointArray(out, "Density");
  vtkDataArray* sd = PointArray(out, "SignedDistance");
  vtkDataArray* clearance = PointArray(out, "Clearance");
  CHECK(ratio && density && sd && clearance, "the four quality arrays");
  if (!(ratio && density && sd && clearance))
  {
    return;
  }
  const double lattice =
    1000.0 *
    (2.5 + 3.0 * std::pow(2.0 - std::sqrt(2.0), 3) + 2.0 * std::pow(2.0 - std::sqrt(3.0), 3)) / kPi;
  int interior = 0;
  for (vtkIdType i = 0; i < 1000; ++i)
  {
    double p[3];
    out->GetPoint(i, p);
    CHECK(std::abs(ratio->GetComponent(i, 0) - 1.0) < 1e-9, "spacing ratio 1 at " << i);
    CHECK(std::abs(sd->GetComponent(i, 0) - BoxSignedDistance(p)) < 1e-9,
      "the box's signed distance at " << i);
    // Over the input's Radius array: a float.
    CHECK(std::abs(clearance->GetComponent(i, 0) * 0.05 + BoxSignedDistance(p)) < 1e-7,
      "clearance at " << i);
    if (-BoxSignedDistance(p) >= 0.2 - 1e-9)
    {
      ++interior;
      CHECK(
        std::abs(density->GetComponent(i, 0) - lattice) < 1e-6, "the lattice's density at " << i);
    }
  }
  CHECK(interior == 216, "6^3 particles lie 2s deep, got " << interior);
  CHECK(FieldValue(out, "DensityParticles") == 216, "the density statistics cover the interior");
  CHECK(std::abs(FieldValue(out, "DensityMean") - lattice) < 1e-6,
    "density mean " << FieldValue(out, "DensityMean"));
  CHECK(FieldValue(out, "DensitySpread") < 1e-6, "a lattice has no density spread");
  CHECK(std::abs(FieldValue(out, "MinimumSpacingRatio") - 1.0) < 1e-9, "minimum spacing ratio");
  CHECK(FieldString(out, "ParticleSet") == "Volume",
    "a volume set, got " << FieldString(out, "ParticleSet"));
  CHECK(FieldValue(out, "FractionInside") == 1.0 && FieldValue(out, "FractionInDomain") == 1.0,
    "all inside: " << FieldValue(out, "FractionInside") << " "
                   << FieldValue(out, "FractionInDomain"));
  CHECK(FieldValue(out, "Probes") == 100000, "the default probe count");
  const double gap = FieldValue(out, "LargestGapRatio");
  CHECK(
    gap <= std::sqrt(3.0) / 2 + 1e-9 && gap >= 0.8, "the largest gap is a cell's centre: " << gap);
  CHECK(FieldString(out, "Filter") == "vtkVolumeGridSampler",
    "the sampler's field data passes through");
  CHECK(FieldValue(out, "QualitySpacing") == 0.1, "the spacing is recorded");
  CHECK(FieldString(out, "QualityKernel") == "CubicSplineM4", "the kernel is recorded");
  CHECK(FieldValue(out, "QualitySupport") == 0.2, "the support is recorded");

  // Changing the probes, seed or rest density reuses the mesh's field.
  CHECK(quality->GetSdfBuilds() == 1, "one field built");
  quality->SetSeed(3);
  quality->SetNumberOfProbes(1000);
  quality->SetRestDensity(0.0);
  CHECK(Update(quality) == 1, "a second run");
  out = vtkPolyData::SafeDownCast(quality->GetOutputDataObject(0));
  CHECK(quality->GetSdfBuilds() == 1, "the field is reused");
  CHECK(FieldValue(out, "Probes") == 1000, "1000 probes");
  CHECK(std::abs(FieldValue(out, "DensityMean") - lattice / 1000.0) < 1e-9,
    "relative densities without rho_0");
}

// --- surface samples of a sphere --------------------------------------------
void TestSurfaceSamples()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(24);
  vtkNew<vtkSurfaceSampler> sampler;
  sampler->SetInputConnection(sphere->GetOutputPort());
  sampler->SetNormalizeMesh(1);
  sampler->SetOutputFrame(vtkLeavenAlgorithm::INPUT_UNITS);
  sampler->SetMinimumDistance(0.05); // d = 0.05 of the side 1 = the input's diameter
  vtkNew<vtkSamplingQuality> quality;
  quality->SetInputConnection(sampler->GetOutputPort());
  quality->SetMeshConnection(sphere->GetOutputPort());
  quality->SetSpacing(0.05);
  CHECK(Update(quality) == 1, "measuring surface samples must succeed");
  vtkDataObject* out = quality->GetOutputDataObject(0);
  CHECK(FieldString(out, "ParticleSet") == "Surface",
    "surface samples, got " << FieldString(out, "ParticleSet"));
  CHECK(FieldValue(out, "MinimumSpacingRatio") >= 1.0 - 1e-9, "the spacing holds");
  CHECK(FieldValue(out, "LargestGapRatio") <= 1.0 + 1.0 / 64,
    "maximal: " << FieldValue(out, "LargestGapRatio"));
  CHECK(FieldValue(out, "FractionInDomain") == 1.0, "every sample on the mesh");
  CHECK(FieldValue(out, "MaximumSurfaceDistance") < 1e-9, "on the surface");
}

// --- any point set, the Spacing array, errors -------------------------------
void TestPointSetsAndErrors()
{
  vtkNew<vtkUnstructuredGrid> cloud; // points only: no cells needed
  vtkNew<vtkPoints> points;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        points->InsertNextPoint(0.3 * i, 0.3 * j, 0.3 * k);
  cloud->SetPoints(points);
  vtkNew<vtkDoubleArray> spacing;
  spacing->SetName("Spacing");
  spacing->SetNumberOfTuples(points->GetNumberOfPoints());
  spacing->Fill(0.15);
  cloud->GetPointData()->AddArray(spacing);

  vtkNew<vtkSamplingQuality> quality;
  MessageCounter messages(quality);
  quality->SetInputData(cloud);
  CHECK(Update(quality) == 1, "the Spacing array gives the spacing: " << messages.Last);
  auto* out = vtkUnstructuredGrid::SafeDownCast(quality->GetOutputDataObject(0));
  CHECK(out != nullptr, "an unstructured grid in, one out");
  if (out)
  {
    CHECK(std::abs(FieldValue(out, "MinimumSpacingRatio") - 2.0) < 1e-6,
      "0.3 apart (float points) over 0.15: " << FieldValue(out, "MinimumSpacingRatio"));
    CHECK(PointArray(out, "SignedDistance") == nullptr, "no mesh, no signed distance");
    CHECK(out->GetFieldData()->GetAbstractArray("LargestGap") == nullptr, "no mesh, no probes");
    CHECK(FieldValue(out, "DensityParticles") == 125, "no mesh: every particle in the statistics");
  }
  quality->SetSpacing(0.3); // the property wins
  CHECK(Update(quality) == 1, "Spacing set");
  CHECK(std::abs(FieldValue(quality->GetOutputDataObject(0), "MinimumSpacingRatio") - 1.0) < 1e-6,
    "0.3 over 0.3");

  spacing->SetValue(7, 0.2);
  spacing->Modified();
  quality->SetSpacing(0.0);
  messages.Reset();
  CHECK(Update(quality) == 0, "a varying Spacing array is an error");
  CHECK(
    messages.Errors > 0 && messages.Last.find("not constant") != std::string::npos, messages.Last);
  cloud->GetPointData()->RemoveArray("Spacing");
  messages.Reset();
  CHECK(Update(quality) == 0, "no spacing at all is an error");
  CHECK(messages.Last.find("Spacing") != std::string::npos, messages.Last);

  vtkNew<vtkUnstructuredGrid> empty;
  vtkNew<vtkPoints> none;
  empty->SetPoints(none);
  quality->SetInputData(empty);
  quality->SetSpacing(0.1);
  messages.Reset();
  CHECK(Update(quality) == 1, "an empty set is no error");
  CHECK(messages.Warnings == 1, "but a warning");
}

} // namespace

int main()
{
  TestLatticeBlock();
  TestSurfaceSamples();
  TestPointSetsAndErrors();
  if (failures)
  {
    std::cerr << failures << " check(s) failed" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "vtkSamplingQuality tests passed" << std::endl;
  return EXIT_SUCCESS;
}
