// Tests vtkSignedDistanceField through its VTK interface: values, sign and
// gradient on a sphere against the analytic signed distance, the image's
// geometry in both output frames, field data, the field cache (not rebuilt
// when only the resolution, Invert, the output frame or the thread count
// change, rebuilt when a field option or the geometry does), the pipeline
// extent, a downstream contour, an open mesh, progress, abort and errors.

#include "vtkSignedDistanceField.h"

#include "sdf/SignedDistanceField.h" // the core's field options, for the cache-key canary

#include "LeavenTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkContourFilter.h"
#include "vtkCubeSource.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace
{

vtkSmartPointer<vtkSphereSource> MakeSphere(double radius, double x, double y, double z)
{
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetRadius(radius);
  sphere->SetCenter(x, y, z);
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(32);
  return sphere;
}

/// Updates \p filter and returns a copy of its output (status in *status).
vtkSmartPointer<vtkImageData> Run(vtkSignedDistanceField* filter, int* status)
{
  *status = filter->GetExecutive()->Update();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(filter->GetOutput());
  return out;
}

std::vector<double> Values(vtkImageData* image, const char* name)
{
  std::vector<double> values;
  vtkDataArray* array = image->GetPointData()->GetArray(name);
  if (array)
  {
    const vtkIdType n = array->GetNumberOfTuples() * array->GetNumberOfComponents();
    values.resize(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      values[static_cast<std::size_t>(i)] = array->GetComponent(
        i / array->GetNumberOfComponents(), static_cast<int>(i % array->GetNumberOfComponents()));
    }
  }
  return values;
}

/// Largest |a - b| over two equally long lists (infinity when they differ in length).
double MaxDifference(
  const std::vector<double>& a, const std::vector<double>& b, double scaleB = 1.0)
{
  if (a.size() != b.size() || a.empty())
  {
    return HUGE_VAL;
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    worst = std::max(worst, std::abs(a[i] - scaleB * b[i]));
  }
  return worst;
}

/// The image's extent in the pipeline information equals the data's.
bool PipelineExtentMatches(vtkSignedDistanceField* filter)
{
  int whole[6];
  filter->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  const int* data = filter->GetOutput()->GetExtent();
  return std::equal(whole, whole + 6, data);
}

/// Compares the field with the signed distance of the true sphere (centre c,
/// radius R) at every image point. The mesh lies within `facets` of the
/// sphere; the field's own error is tolerance * diagonal + 0.05 s (the core's
/// far-field slope) at distance s, allowed twice over (the core's bound
/// safety).
struct SphereComparison
{
  double worstExcess = -HUGE_VAL; // max of error - allowance (must stay <= 0)
  double worstError = 0.0;
  vtkIdType compared = 0;
  /// Gradient length and direction (cosine with the radial direction), within
  /// `band` of the surface [0] and further out, away from the centre [1].
  double minGradientNorm[2] = { HUGE_VAL, HUGE_VAL }, maxGradientNorm[2] = { 0.0, 0.0 };
  double minGradientCosine[2] = { 1.0, 1.0 };
};

SphereComparison CompareWithSphere(vtkImageData* image, const double c[3], double radius,
  double facets, double fieldTolerance, double unit, double band)
{
  SphereComparison r;
  vtkDataArray* distance = image->GetPointData()->GetArray("SignedDistance");
  vtkDataArray* gradient = image->GetPointData()->GetArray("Gradient");
  if (!distance || !gradient)
  {
    return r;
  }
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double p[3];
    image->GetPoint(i, p);
    const double d[3] = { p[0] - c[0], p[1] - c[1], p[2] - c[2] };
    const double rho = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double analytic = rho - radius;
    const double error = std::abs(distance->GetTuple1(i) - analytic);
    const double allowance = facets + 2.0 * (fieldTolerance + 0.05 * std::abs(analytic)) * unit;
    r.worstExcess = std::max(r.worstExcess, error - allowance);
    r.worstError = std::max(r.worstError, error);
    ++r.compared;
    if (rho > 0.3 * radius) // away from the medial point, where the distance has a kink
    {
      const double* g = gradient->GetTuple3(i);
      const double norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      const int where = std::abs(analytic) < band ? 0 : 1;
      r.minGradientNorm[where] = std::min(r.minGradientNorm[where], norm);
      r.maxGradientNorm[where] = std::max(r.maxGradientNorm[where], norm);
      r.minGradientCosine[where] = std::min(
        r.minGradientCosine[where], (g[0] * d[0] + g[1] * d[1] + g[2] * d[2]) / (norm * rho));
    }
  }
  return r;
}

// --- a sphere: geometry, values, sign, gradient, field data --------------------
void TestSphere()
{
  auto sphere =
    MakeSphere(0.5, 0.0, 0.0, 0.0); // bounding box [-0.5, 0.5]^3: the prepared frame is the input's
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  MessageCounter messages(filter);
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetResolution(32);
  const vtkIdType processBefore = vtkSignedDistanceField::GetProcessFieldBuildCount();
  int status = 0;
  vtkSmartPointer<vtkImageData> out = Run(filter, &status);
  CHECK(status == 1, "the field of a sphere must build");
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
  CHECK(filter->GetFieldBuildCount() == 1, "one build, got " << filter->GetFieldBuildCount());
  CHECK(vtkSignedDistanceField::GetProcessFieldBuildCount() == processBefore + 1,
    "one field built in the process");

  // Padded box [-0.6, 0.6]^3: 32 cubes of 0.0375 per axis.
  int dims[3];
  out->GetDimensions(dims);
  CHECK(dims[0] == 33 && dims[1] == 33 && dims[2] == 33,
    "dimensions " << dims[0] << " " << dims[1] << " " << dims[2]);
  const double* spacing = out->GetSpacing();
  const double* origin = out->GetOrigin();
  CHECK(
    std::abs(spacing[0] - 0.0375) < 1e-12 && spacing[0] == spacing[1] && spacing[1] == spacing[2],
    "isotropic spacing 0.0375, got " << spacing[0] << " " << spacing[1] << " " << spacing[2]);
  CHECK(std::abs(origin[0] + 0.6) < 1e-9 && std::abs(origin[1] + 0.6) < 1e-9 &&
          std::abs(origin[2] + 0.6) < 1e-9,
    "origin at the padded box's corner, got " << origin[0] << " " << origin[1] << " " << origin[2]);
  CHECK(PipelineExtentMatches(filter), "WHOLE_EXTENT must equal the image's extent");

  auto* distance = vtkDoubleArray::SafeDownCast(out->GetPointData()->GetArray("SignedDistance"));
  auto* gradient = vtkDoubleArray::SafeDownCast(out->GetPointData()->GetArray("Gradient"));
  CHECK(distance && distance->GetNumberOfTuples() == out->GetNumberOfPoints() &&
          distance->GetNumberOfComponents() == 1,
    "double SignedDistance array, one value per point");
  CHECK(gradient && gradient->GetNumberOfTuples() == out->GetNumberOfPoints() &&
          gradient->GetNumberOfComponents() == 3,
    "double 3-component Gradient array");
  CHECK(out->GetPointData()->GetScalars() == distance, "SignedDistance is the active scalars");
  CHECK(out->GetPointData()->GetVectors() == gradient, "Gradient is the active vectors");
  if (!distance || !gradient)
  {
    return;
  }

  // The grid holds the centre (index 16) and the corners.
  const vtkIdType centre = out->ComputePointId(std::vector<int>{ 16, 16, 16 }.data());
  CHECK(distance->GetValue(centre) < -0.4,
    "the centre is inside at depth 0.5, got " << distance->GetValue(centre));
  for (int corner = 0; corner < 8; ++corner)
  {
    int ijk[3] = { (corner & 1) ? 32 : 0, (corner & 2) ? 32 : 0, (corner & 4) ? 32 : 0 };
    const double v = distance->GetValue(out->ComputePointId(ijk));
    CHECK(v > 0.5, "corner " << corner << " is outside at about 0.54, got " << v);
  }

  const double c[3] = { 0.0, 0.0, 0.0 };
  const double diagonal = std::sqrt(3.0);
  // 64 x 32 facets of a sphere of radius 0.5 stay within 1.3e-3 of it.
  const SphereComparison cmp = CompareWithSphere(out, c, 0.5, 2e-3, 1e-3 * diagonal, 1.0, 0.1);
  CHECK(cmp.compared == 33 * 33 * 33, "compared " << cmp.compared << " points");
  CHECK(cmp.worstExcess <= 0.0, "a value is off the analytic distance by "
                                  << cmp.worstError << " (beyond the allowance by "
                                  << cmp.worstExcess << ")");
  // Unit length near the surface, where the field is accurate; looser further
  // out, where the core allows an error growing with the distance.
  CHECK(cmp.minGradientNorm[0] > 0.9 && cmp.maxGradientNorm[0] < 1.1,
    "gradient length within 0.1 of the surface in [" << cmp.minGradientNorm[0] << ", "
                                                     << cmp.maxGradientNorm[0] << "], not about 1");
  CHECK(cmp.minGradientNorm[1] > 0.75 && cmp.maxGradientNorm[1] < 1.25,
    "gradient length further out in [" << cmp.minGradientNorm[1] << ", " << cmp.maxGradientNorm[1]
                                       << "]");
  CHECK(cmp.minGradientCosine[0] > 0.95 && cmp.minGradientCosine[1] > 0.9,
    "gradient direction off the radial one: cosines " << cmp.minGradientCosine[0] << ", "
                                                      << cmp.minGradientCosine[1]);

  // Field data: the parameters and the field's cost.
  const int maximumDegree = filter->GetMaximumDegree();
  const double leaves = FieldValue(out, "SdfLeaves");
  CHECK(leaves >= 1, "SdfLeaves recorded, got " << leaves);
  vtkDataArray* histogram = out->GetFieldData()->GetArray("SdfDegreeHistogram");
  CHECK(histogram && histogram->GetNumberOfTuples() == maximumDegree + 1,
    "SdfDegreeHistogram has one count per degree 0.." << maximumDegree);
  if (histogram)
  {
    double sum = 0.0;
    for (vtkIdType i = 0; i < histogram->GetNumberOfTuples(); ++i)
    {
      sum += histogram->GetComponent(i, 0);
    }
    CHECK(sum == leaves,
      "the degree histogram sums to " << sum << ", not to the leaf count " << leaves);
  }
  CHECK(FieldValue(out, "SdfCoefficients") >= leaves, "SdfCoefficients recorded");
  CHECK(FieldValue(out, "SdfBytes") > 0, "SdfBytes recorded");
  CHECK(FieldValue(out, "SdfBuildSeconds") >= 0, "SdfBuildSeconds recorded");
  CHECK(FieldValue(out, "SdfDepthReached") >= 0, "SdfDepthReached recorded");
  CHECK(FieldString(out, "SdfSignMethod") == "PseudoNormal",
    "a closed sphere is signed by pseudonormals, got " << FieldString(out, "SdfSignMethod"));
  CHECK(FieldValue(out, "SdfSuspectTriangles") == 0, "a clean sphere has no suspect triangle");
  CHECK(FieldValue(out, "SdfRebuilt") == 1 && FieldValue(out, "SdfBuilds") == 1,
    "SdfRebuilt / SdfBuilds");
  CHECK(FieldValue(out, "Resolution") == 32 && FieldValue(out, "Tolerance") == 1e-3 &&
          FieldValue(out, "MaximumDepth") == filter->GetMaximumDepth() &&
          FieldValue(out, "MaximumDegree") == maximumDegree && FieldValue(out, "Padding") == 0.1 &&
          FieldValue(out, "Invert") == 0,
    "parameters recorded");
  CHECK(FieldString(out, "Filter") == "vtkSignedDistanceField", "Filter recorded");
  CHECK(
    FieldString(out, "OutputFrame") == "Prepared" && FieldString(out, "DistanceUnit") == "Prepared",
    "frame recorded");
  CHECK(FieldValue(out, "InputTriangles") > 3000, "InputTriangles recorded");
  std::cout << "sphere: " << leaves << " leaves, " << FieldValue(out, "SdfCoefficients")
            << " coefficients, worst error " << cmp.worstError
            << ", gradient length near the surface in [" << cmp.minGradientNorm[0] << ", "
            << cmp.maxGradientNorm[0] << "], further out in [" << cmp.minGradientNorm[1] << ", "
            << cmp.maxGradientNorm[1] << "]" << std::endl;

  // A contour at 0 downstream lies on the sphere.
  vtkNew<vtkContourFilter> contour;
  contour->SetInputConnection(filter->GetOutputPort());
  contour->SetValue(0, 0.0);
  contour->Update();
  vtkPolyData* surface = contour->GetOutput();
  CHECK(surface->GetNumberOfPoints() > 500,
    "contour of the field: " << surface->GetNumberOfPoints() << " points");
  double worst = 0.0;
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    double p[3];
    surface->GetPoint(i, p);
    worst = std::max(worst, std::abs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 0.5));
  }
  CHECK(worst < 0.01, "the zero contour strays " << worst << " from the sphere");
  CHECK(filter->GetFieldBuildCount() == 1, "the contour's update must not rebuild the field");
}

// --- the cache ----------------------------------------------------------------
void TestCache()
{
  auto sphere = MakeSphere(0.5, 0.0, 0.0, 0.0);
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  MessageCounter messages(filter);
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetResolution(24);
  filter->SetTolerance(1e-2); // a cheap field: the cache, not the accuracy, is tested here
  int status = 0;
  vtkSmartPointer<vtkImageData> first = Run(filter, &status);
  CHECK(status == 1 && filter->GetFieldBuildCount() == 1, "first build");
  const vtkIdType process = vtkSignedDistanceField::GetProcessFieldBuildCount();

  // Resolution: resampled, not rebuilt.
  filter->SetResolution(20);
  vtkSmartPointer<vtkImageData> coarse = Run(filter, &status);
  CHECK(status == 1 && coarse->GetNumberOfPoints() == 21 * 21 * 21,
    "Resolution 20 gives 21^3 points, got " << coarse->GetNumberOfPoints());
  CHECK(filter->GetFieldBuildCount() == 1 &&
          vtkSignedDistanceField::GetProcessFieldBuildCount() == process,
    "a resolution change must not rebuild the field");
  CHECK(
    FieldValue(coarse, "SdfRebuilt") == 0 && FieldValue(coarse, "SdfBuilds") == 1, "SdfRebuilt 0");
  CHECK(PipelineExtentMatches(filter), "WHOLE_EXTENT follows the resolution");

  // Invert: exactly the negated values and gradients, not rebuilt.
  filter->InvertOn();
  vtkSmartPointer<vtkImageData> inverted = Run(filter, &status);
  CHECK(status == 1, "inverted run");
  CHECK(MaxDifference(Values(inverted, "SignedDistance"), Values(coarse, "SignedDistance"), -1.0) ==
          0.0,
    "Invert must negate every value");
  CHECK(MaxDifference(Values(inverted, "Gradient"), Values(coarse, "Gradient"), -1.0) == 0.0,
    "Invert must negate every gradient");
  CHECK(FieldValue(inverted, "Invert") == 1, "Invert recorded");
  filter->InvertOff();

  // The thread count and the output frame: not rebuilt, same values.
  filter->SetNumberOfThreads(1);
  vtkSmartPointer<vtkImageData> serial = Run(filter, &status);
  CHECK(MaxDifference(Values(serial, "SignedDistance"), Values(coarse, "SignedDistance")) == 0.0,
    "one thread gives the same values");
  filter->SetNumberOfThreads(0);
  filter->SetOutputFrameToInputUnits();
  Run(filter, &status);
  filter->SetOutputFrameToPrepared();
  CHECK(filter->GetFieldBuildCount() == 1 &&
          vtkSignedDistanceField::GetProcessFieldBuildCount() == process,
    "threads and output frame must not rebuild the field");

  // The input runs again without changing: a new MTime, the same geometry.
  sphere->Modified();
  vtkSmartPointer<vtkImageData> again = Run(filter, &status);
  CHECK(status == 1 && filter->GetFieldBuildCount() == 1,
    "an unchanged re-executed input must not rebuild");
  CHECK(FieldValue(again, "SdfRebuilt") == 0, "SdfRebuilt 0 for an unchanged input");

  // What the field depends on: rebuilt.
  filter->SetTolerance(5e-3);
  Run(filter, &status);
  CHECK(filter->GetFieldBuildCount() == 2,
    "Tolerance rebuilds, count " << filter->GetFieldBuildCount());
  filter->SetMaximumDegree(4);
  Run(filter, &status);
  CHECK(filter->GetFieldBuildCount() == 3, "MaximumDegree rebuilds");
  filter->SetMaximumDepth(6);
  Run(filter, &status);
  CHECK(filter->GetFieldBuildCount() == 4, "MaximumDepth rebuilds");
  filter->SetPadding(0.25);
  vtkSmartPointer<vtkImageData> padded = Run(filter, &status);
  CHECK(filter->GetFieldBuildCount() == 5, "Padding rebuilds");
  CHECK(std::abs(padded->GetOrigin()[0] + 0.75) < 1e-9,
    "Padding 0.25 grows the box to [-0.75, 0.75], origin " << padded->GetOrigin()[0]);
  filter->SetScale(1.0, 1.0, 0.5);
  vtkSmartPointer<vtkImageData> squashed = Run(filter, &status);
  CHECK(filter->GetFieldBuildCount() == 6, "Scale rebuilds");
  int dims[3];
  squashed->GetDimensions(dims);
  // Prepared box: [-0.5, 0.5]^2 x [-0.25, 0.25], padded by 0.25: 1.5 x 1.5 x 1.0, 20 cells of
  // 0.075.
  CHECK(dims[0] == 21 && dims[1] == 21 && dims[2] == 15,
    "flattened image " << dims[0] << " " << dims[1] << " " << dims[2]);
  CHECK(PipelineExtentMatches(filter), "WHOLE_EXTENT follows the scale");
  sphere->SetRadius(0.4);
  Run(filter, &status);
  CHECK(filter->GetFieldBuildCount() == 7, "a new geometry rebuilds");
  CHECK(
    messages.Errors == 0 && messages.Warnings == 0, "no message expected, got " << messages.Last);
  CHECK(vtkSignedDistanceField::GetProcessFieldBuildCount() == process + 6,
    "the process built " << vtkSignedDistanceField::GetProcessFieldBuildCount() - process
                         << " fields, not 6");
}

// --- input units ---------------------------------------------------------------
void TestInputUnits()
{
  const double c[3] = { 1.0, 2.0, 3.0 };
  auto sphere = MakeSphere(2.0, c[0], c[1], c[2]); // longest side 4: prepared = (input - c) / 4
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetResolution(24);
  int status = 0;
  vtkSmartPointer<vtkImageData> prepared = Run(filter, &status);
  filter->SetOutputFrameToInputUnits();
  vtkSmartPointer<vtkImageData> input = Run(filter, &status);
  CHECK(status == 1 && filter->GetFieldBuildCount() == 1, "one build for both frames");

  const double* spacing = input->GetSpacing();
  const double* origin = input->GetOrigin();
  // Prepared spacing 1.2 / 24 = 0.05, times 4.
  CHECK(std::abs(spacing[0] - 0.2) < 1e-9 && std::abs(spacing[1] - 0.2) < 1e-9 &&
          std::abs(spacing[2] - 0.2) < 1e-9,
    "input-unit spacing 0.2, got " << spacing[0] << " " << spacing[1] << " " << spacing[2]);
  for (int a = 0; a < 3; ++a)
  {
    CHECK(std::abs(origin[a] - (c[a] - 2.4)) < 1e-6,
      "origin[" << a << "] = " << origin[a] << ", not " << c[a] - 2.4);
  }
  CHECK(
    FieldString(input, "DistanceUnit") == "InputUnits", "uniform map: distances in input units");
  CHECK(
    MaxDifference(Values(input, "SignedDistance"), Values(prepared, "SignedDistance"), 4.0) < 1e-12,
    "input-unit values are the prepared ones times 4");
  CHECK(MaxDifference(Values(input, "Gradient"), Values(prepared, "Gradient")) < 1e-12,
    "a uniform map leaves the gradient unchanged");
  const SphereComparison cmp =
    CompareWithSphere(input, c, 2.0, 8e-3, 1e-3 * std::sqrt(3.0), 4.0, 0.4);
  CHECK(cmp.worstExcess <= 0.0,
    "input units: a value is off the analytic distance by " << cmp.worstError);

  // A non-uniform scale: anisotropic input-unit spacing, values in the prepared unit.
  filter->SetScale(1.0, 1.0, 2.0);
  vtkSmartPointer<vtkImageData> stretched = Run(filter, &status);
  CHECK(status == 1, "stretched run");
  spacing = stretched->GetSpacing();
  CHECK(
    std::abs(spacing[0] - spacing[1]) < 1e-12 && std::abs(spacing[0] - 2.0 * spacing[2]) < 1e-12,
    "input-unit spacing (s, s, s/2), got " << spacing[0] << " " << spacing[1] << " " << spacing[2]);
  CHECK(FieldString(stretched, "DistanceUnit") == "Prepared",
    "non-uniform map: distances in the prepared unit");
  double bounds[6];
  stretched->GetBounds(bounds);
  CHECK(bounds[4] < c[2] - 2.0 && bounds[5] > c[2] + 2.0 && bounds[0] < c[0] - 2.0 &&
          bounds[1] > c[0] + 2.0,
    "the image covers the input sphere");
  CHECK(PipelineExtentMatches(filter), "WHOLE_EXTENT in input units");
}

// --- a new input: the announced extent is corrected; no needless re-execution --
void TestExtentCorrection()
{
  auto sphere = MakeSphere(0.5, 0.0, 0.0, 0.0);
  vtkNew<vtkCubeSource> box;
  box->SetXLength(2.0);
  box->SetYLength(1.0);
  box->SetZLength(0.5);
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  filter->SetResolution(16);
  filter->SetTolerance(1e-2);
  filter->SetInputConnection(sphere->GetOutputPort());
  int status = 0;
  Run(filter, &status);
  filter->SetInputConnection(
    box->GetOutputPort()); // announced from the sphere's cached field first
  vtkSmartPointer<vtkImageData> out = Run(filter, &status);
  int dims[3];
  out->GetDimensions(dims);
  // Prepared box 1 x 0.5 x 0.25 padded by 0.1: 1.2 x 0.7 x 0.45, cells of 0.075.
  CHECK(dims[0] == 17 && dims[1] == 11 && dims[2] == 7,
    "box image " << dims[0] << " " << dims[1] << " " << dims[2]);
  CHECK(PipelineExtentMatches(filter), "WHOLE_EXTENT corrected after a new input");
  const vtkMTimeType stamp = filter->GetOutput()->GetMTime();
  filter->Update();
  CHECK(filter->GetOutput()->GetMTime() == stamp, "a second Update() must not execute again");
}

// --- a fresh pipeline announces the true extent before the first update -------
void TestExtentOnAFreshPipeline()
{
  vtkNew<vtkCubeSource> box; // never updated before the filter asks for information
  box->SetXLength(2.0);
  box->SetYLength(1.0);
  box->SetZLength(0.5);
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  filter->SetResolution(16);
  filter->SetTolerance(1e-2);
  filter->SetInputConnection(box->GetOutputPort());
  filter->UpdateInformation();
  int extent[6];
  filter->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  CHECK(extent[0] == 0 && extent[1] == 16 && extent[3] == 10 && extent[5] == 6,
    "whole extent before the first update " << extent[1] << " " << extent[3] << " " << extent[5]);
  const vtkMTimeType boxStamp = box->GetOutput()->GetMTime();
  filter->Update();
  CHECK(box->GetOutput()->GetMTime() == boxStamp, "the input does not execute a second time");
  CHECK(PipelineExtentMatches(filter), "the data matches the announced extent");
}

// --- an open mesh: winding-number sign, suspect triangles -----------------------
void TestOpenMesh()
{
  auto sphere = MakeSphere(0.5, 0.0, 0.0, 0.0);
  sphere->SetEndPhi(160.0); // a hole around the south pole
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  MessageCounter messages(filter);
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetResolution(16);
  // The sign jumps across the hole, where the octree may refine down to its
  // depth limit: keep the limit low for a quick test.
  filter->SetMaximumDepth(5);
  int status = 0;
  vtkSmartPointer<vtkImageData> out = Run(filter, &status);
  CHECK(status == 1 && messages.Errors == 0, "an open mesh builds: " << messages.Last);
  CHECK(FieldString(out, "SdfSignMethod") == "WindingNumber",
    "an open mesh is signed by winding number, got " << FieldString(out, "SdfSignMethod"));
  CHECK(FieldValue(out, "SdfSuspectTriangles") > 0, "the hole's rim triangles are suspect");
  double c[3] = { 0.0, 0.0, 0.0 };
  const vtkIdType centre = out->FindPoint(c);
  vtkDataArray* distance = out->GetPointData()->GetArray("SignedDistance");
  CHECK(distance && distance->GetTuple1(centre) < 0.0,
    "the centre of a nearly closed sphere is inside");
}

// --- progress and abort ---------------------------------------------------------
struct ProgressLog
{
  std::vector<double> values;
  double abortAbove = 2.0; // abort once the progress exceeds this
  vtkSignedDistanceField* filter = nullptr;

  static void OnProgress(vtkObject*, unsigned long, void* clientData, void* callData)
  {
    auto* self = static_cast<ProgressLog*>(clientData);
    const double value = *static_cast<double*>(callData);
    self->values.push_back(value);
    if (value > self->abortAbove)
    {
      self->filter->SetAbortExecute(1);
    }
  }
};

void TestProgressAndAbort()
{
  auto sphere = MakeSphere(0.5, 0.0, 0.0, 0.0);
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  MessageCounter messages(filter);
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetResolution(40);
  ProgressLog log;
  log.filter = filter;
  vtkNew<vtkCallbackCommand> callback;
  callback->SetCallback(&ProgressLog::OnProgress);
  callback->SetClientData(&log);
  filter->AddObserver(vtkCommand::ProgressEvent, callback);

  // Abort while building: empty output, no error, nothing cached.
  log.abortAbove = 0.0;
  int status = 0;
  vtkSmartPointer<vtkImageData> aborted = Run(filter, &status);
  CHECK(aborted->GetNumberOfPoints() == 0,
    "an aborted run leaves an empty output, got " << aborted->GetNumberOfPoints());
  CHECK(messages.Errors == 0, "an abort is not an error: " << messages.Last);
  CHECK(filter->GetFieldBuildCount() == 0, "an aborted build is not cached");

  // A full run: progress rises to 1.
  filter->SetAbortExecute(0);
  log.abortAbove = 2.0;
  log.values.clear();
  filter->Modified();
  vtkSmartPointer<vtkImageData> full = Run(filter, &status);
  CHECK(
    status == 1 && full->GetNumberOfPoints() == 41 * 41 * 41, "the run after an abort succeeds");
  CHECK(filter->GetFieldBuildCount() == 1, "built once");
  CHECK(log.values.size() >= 5, "progress reported " << log.values.size() << " times");
  CHECK(std::is_sorted(log.values.begin(), log.values.end()), "progress never goes back");
  CHECK(!log.values.empty() && log.values.back() == 1.0, "progress ends at 1");

  // Abort while resampling the cached field: empty output, the field stays.
  filter->SetResolution(48);
  log.abortAbove = 0.5;
  vtkSmartPointer<vtkImageData> half = Run(filter, &status);
  CHECK(half->GetNumberOfPoints() == 0, "an abort while sampling leaves an empty output");
  filter->SetAbortExecute(0);
  log.abortAbove = 2.0;
  filter->Modified();
  vtkSmartPointer<vtkImageData> resumed = Run(filter, &status);
  CHECK(status == 1 && resumed->GetNumberOfPoints() == 49 * 49 * 49, "resampling after the abort");
  CHECK(filter->GetFieldBuildCount() == 1, "an abort while sampling keeps the field");
  CHECK(messages.Errors == 0, "no error: " << messages.Last);
}

// --- bad parameters and degenerate input ------------------------------------------
void TestErrors()
{
  auto sphere = MakeSphere(0.5, 0.0, 0.0, 0.0);
  vtkNew<vtkSignedDistanceField> filter;
  UsePaperWorkflow(filter.GetPointer());
  MessageCounter messages(filter);
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->SetResolution(8);
  filter->SetScale(1.0, 0.0, 1.0);
  int status = 0;
  vtkSmartPointer<vtkImageData> out = Run(filter, &status);
  CHECK(status == 0, "a zero scale factor must fail");
  CHECK(messages.Errors >= 1 && messages.Last.find("Scale") != std::string::npos,
    "the error names the scale: " << messages.Last);
  CHECK(out->GetNumberOfPoints() == 0, "no output after an error");

  // Points and a vertex cell, no triangle: a warning and an empty output.
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0.0, 0.0, 0.0);
  points->InsertNextPoint(1.0, 0.0, 0.0);
  cloud->SetPoints(points);
  vtkNew<vtkCellArray> verts;
  verts->InsertNextCell({ 0, 1 });
  cloud->SetVerts(verts);
  vtkNew<vtkSignedDistanceField> empty;
  UsePaperWorkflow(empty.GetPointer());
  MessageCounter emptyMessages(empty);
  empty->SetInputData(cloud);
  out = Run(empty, &status);
  CHECK(status == 1, "an input without triangles is not an error");
  CHECK(emptyMessages.Errors == 0 && emptyMessages.Warnings >= 1, "it gives a warning");
  CHECK(out->GetNumberOfPoints() == 0, "and an empty output");
  CHECK(empty->GetFieldBuildCount() == 0, "and no field");
}

// --- the cache key covers every field option --------------------------------------
void TestCacheKeyCoversOptions()
{
  // leaven::filters::SameField() (Filters/vtkLeavenFieldCache.cxx) compares
  // every member of leaven::SdfOptions but the thread count, so that any
  // changed option rebuilds the field. A member added to or removed from
  // SdfOptions changes its size: update SameField() and this size together.
  CHECK(sizeof(leaven::SdfOptions) == 112,
    "leaven::SdfOptions changed ("
      << sizeof(leaven::SdfOptions)
      << " bytes): update leaven::filters::SameField() and this check");
}

/// Runs one part of the test and prints its wall time.
void Timed(const char* name, void (*test)())
{
  const auto start = std::chrono::steady_clock::now();
  test();
  std::cout << name << ": "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s" << std::endl;
}

} // namespace

int main()
{
  Timed("cache key", TestCacheKeyCoversOptions);
  Timed("sphere", TestSphere);
  Timed("cache", TestCache);
  Timed("input units", TestInputUnits);
  Timed("extent correction", TestExtentCorrection);
  Timed("extent on a fresh pipeline", TestExtentOnAFreshPipeline);
  Timed("open mesh", TestOpenMesh);
  Timed("progress and abort", TestProgressAndAbort);
  Timed("errors", TestErrors);
  if (failures > 0)
  {
    std::cerr << failures << " check(s) failed" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "TestSignedDistanceField passed" << std::endl;
  return EXIT_SUCCESS;
}
