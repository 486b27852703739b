// The Volume and Mass point arrays of the three samplers, through their VTK
// interface, on cases with known answers: a simple cubic block filling a cube
// (every Volume (2r)^3, summing to the cube), the same in another unit and
// under a non-uniform Scale (volumes divide by the Jacobian), a sampled plane
// (Akinci's volume against the continuum value), a cube filled with blue noise
// (the volumes sum to its volume), Mass = RestDensity * Volume, and no Mass
// without a rest density.

#include "vtkSurfaceSampler.h"
#include "vtkVolumeBlueNoiseSampler.h"
#include "vtkVolumeGridSampler.h"

#include "LeavenTestUtilities.h"

#include "vtkCubeSource.h"
#include "vtkExecutive.h"
#include "vtkPlaneSource.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <cmath>
#include <cstdlib>

namespace
{

int Update(vtkAlgorithm* algorithm)
{
  return algorithm->GetExecutive()->Update();
}

double Sum(vtkDataArray* array)
{
  double sum = 0.0;
  for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
  {
    sum += array->GetComponent(i, 0);
  }
  return sum;
}

/// Volume exists (double); Mass exists exactly when \p restDensity > 0, and is restDensity *
/// Volume.
void CheckMass(vtkPolyData* out, double restDensity, const char* label)
{
  vtkDataArray* volume = out->GetPointData()->GetArray("Volume");
  vtkDataArray* mass = out->GetPointData()->GetArray("Mass");
  CHECK(volume && volume->GetDataType() == VTK_DOUBLE, label << ": a double Volume array");
  CHECK((mass != nullptr) == (restDensity > 0.0), label << ": Mass only with a rest density");
  CHECK(FieldValue(out, "RestDensity") == restDensity, label << ": RestDensity recorded");
  if (volume && mass)
  {
    for (vtkIdType i = 0; i < volume->GetNumberOfTuples(); ++i)
    {
      CHECK(mass->GetComponent(i, 0) == restDensity * volume->GetComponent(i, 0),
        label << ": Mass at " << i);
    }
  }
}

void TestLatticeBlock()
{
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(0.0, 2.0, 0.0, 1.0, 0.0, 0.5); // 20 x 10 x 5 cells of side 2r
  vtkNew<vtkVolumeGridSampler> grid;
  grid->SetInputConnection(cube->GetOutputPort());
  grid->SetRadius(0.05);
  CHECK(Update(grid) == 1, "a lattice block");
  vtkPolyData* out = grid->GetOutput();
  CHECK(out->GetNumberOfPoints() == 1000, "1000 particles, got " << out->GetNumberOfPoints());
  vtkDataArray* volume = out->GetPointData()->GetArray("Volume");
  CHECK(volume != nullptr, "a Volume array");
  if (!volume)
  {
    return;
  }
  for (vtkIdType i = 0; i < volume->GetNumberOfTuples(); ++i)
  {
    CHECK(std::abs(volume->GetComponent(i, 0) - 1e-3) < 1e-15, "(2r)^3 at " << i);
  }
  CHECK(std::abs(Sum(volume) - 1.0) < 1e-12, "the volumes sum to the block's: " << Sum(volume));
  CHECK(FieldString(out, "VolumeMethod") == "Lattice", "lattice volumes");
  CheckMass(out, 0.0, "grid");
  grid->SetRestDensity(1000.0);
  CHECK(Update(grid) == 1, "with a rest density");
  CheckMass(grid->GetOutput(), 1000.0, "grid");

  // Normalised (the longest side 2 -> 1) with Scale (1, 2, 1): the map to the
  // prepared frame scales by (0.5, 1, 0.5), the prepared block is 1 x 1 x 0.25
  // and r = 0.025 fills it with 20 x 20 x 5 cells of (2r)^3 = 1.25e-4; in the
  // input's units that is 1.25e-4 over the Jacobian 0.25: 5e-4.
  grid->SetNormalizeMesh(1);
  grid->SetScale(1.0, 2.0, 1.0);
  grid->SetRadius(0.025);
  CHECK(Update(grid) == 1, "normalised and scaled");
  out = grid->GetOutput();
  volume = out->GetPointData()->GetArray("Volume");
  CHECK(out->GetNumberOfPoints() == 2000, "2000 particles, got " << out->GetNumberOfPoints());
  CHECK(std::abs(volume->GetComponent(0, 0) - 5e-4) < 1e-15,
    "input-unit volume " << volume->GetComponent(0, 0));
  CHECK(
    std::abs(Sum(volume) - 1.0) < 1e-12, "still the block's volume in its units: " << Sum(volume));
}

void TestSampledPlane()
{
  vtkNew<vtkPlaneSource> plane; // [0, 2]^2 at z = 0
  plane->SetOrigin(0.0, 0.0, 0.0);
  plane->SetPoint1(2.0, 0.0, 0.0);
  plane->SetPoint2(0.0, 2.0, 0.0);
  vtkNew<vtkSurfaceSampler> sampler;
  sampler->SetInputConnection(plane->GetOutputPort());
  sampler->SetMinimumDistance(0.05);
  sampler->SetRestDensity(1000.0);
  CHECK(Update(sampler) == 1, "a plane");
  vtkPolyData* out = sampler->GetOutput();
  CheckMass(out, 1000.0, "surface");
  CHECK(FieldString(out, "VolumeMethod") == "AkinciBoundary", "Akinci's volumes");
  CHECK(FieldString(out, "VolumeKernel") == "CubicSplineM4", "the kernel is recorded");
  CHECK(std::abs(FieldValue(out, "VolumeSupport") - 0.1) < 1e-15, "support 2d");
  // Away from the edges: about the continuum value a d / 0.7 (a the area per
  // sample; exact within 0.5 % for lattices, within 5 % for Poisson-disk sets).
  vtkDataArray* volume = out->GetPointData()->GetArray("Volume");
  const double a = 4.0 / static_cast<double>(out->GetNumberOfPoints());
  double sum = 0.0;
  int n = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double p[3];
    out->GetPoint(i, p);
    if (p[0] > 0.1 && p[0] < 1.9 && p[1] > 0.1 && p[1] < 1.9)
    {
      sum += volume->GetComponent(i, 0);
      ++n;
    }
  }
  const double expected = a * 0.05 / 0.7;
  CHECK(n > 500 && std::abs(sum / n - expected) < 0.05 * expected,
    "interior Akinci volume " << sum / n << " vs " << expected);
}

void TestBlueNoiseCube()
{
  vtkNew<vtkCubeSource> cube;
  cube->SetBounds(0.0, 1.0, 0.0, 1.0, 0.0, 1.0);
  vtkNew<vtkVolumeBlueNoiseSampler> sampler;
  sampler->SetComputeDensityStatistics(1);
  sampler->SetInputConnection(cube->GetOutputPort());
  sampler->SetRadius(0.04);
  CHECK(Update(sampler) == 1, "a cube of blue noise");
  vtkPolyData* out = sampler->GetOutput();
  CheckMass(out, 0.0, "blue noise");
  vtkDataArray* volume = out->GetPointData()->GetArray("Volume");
  CHECK(volume && std::abs(Sum(volume) - 1.0) < 1e-12,
    "the volumes sum to the cube's: " << Sum(volume));
  CHECK(std::abs(FieldValue(out, "VolumeTarget") - 1.0) < 1e-12, "the target is the cube's volume");
  CHECK(std::abs(FieldValue(out, "VolumeSum") - 1.0) < 1e-12, "VolumeSum");
  const double raw = FieldValue(out, "VolumeRawSum");
  CHECK(raw > 0.9 && raw < 1.0, "the SPH volumes fall a little short of the cube: " << raw);
  CHECK(FieldValue(out, "VolumeFirstLayerFactor") > 1.0, "the first layer takes the rest");
  CHECK(FieldValue(out, "VolumeFirstLayer") > 0 &&
          FieldValue(out, "VolumeFirstLayer") < out->GetNumberOfPoints(),
    "a first layer");
  CHECK(FieldValue(out, "SuggestedMass") == 0.0 && FieldValue(out, "DensityMeanBefore") < 2.0,
    "without a rest density the statistics are relative: " << FieldValue(out, "DensityMeanBefore"));
  sampler->SetRestDensity(998.0);
  CHECK(Update(sampler) == 1, "with a rest density");
  out = sampler->GetOutput();
  CheckMass(out, 998.0, "blue noise");
  CHECK(std::abs(Sum(out->GetPointData()->GetArray("Mass")) - 998.0) < 1e-9,
    "the masses sum to rho_0 V");
}

} // namespace

int main()
{
  TestLatticeBlock();
  TestSampledPlane();
  TestBlueNoiseCube();
  if (failures)
  {
    std::cerr << failures << " check(s) failed" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "particle volume array tests passed" << std::endl;
  return EXIT_SUCCESS;
}
