#pragma once
// Helpers shared by the volume samplers' C++ tests (vtkLeavenVolumeAlgorithm
// subclasses): running the pipeline, copying the output, the field cache
// rebuilds, and the checks on objects too thin for any particle and on bad parameters that both
// samplers must pass the same way.

#include "LeavenTestUtilities.h"
#include "vtkCubeSource.h"
#include "vtkExecutive.h"
#include "vtkLeavenVolumeAlgorithm.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"

#include <string>

namespace
{

int Update(vtkLeavenVolumeAlgorithm* sampler)
{
  return sampler->GetExecutive()->Update();
}

vtkSmartPointer<vtkPolyData> Copy(vtkLeavenVolumeAlgorithm* sampler)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(sampler->GetOutput());
  return out;
}

/// After one field build from \p sphere (\p processBuilds builds in the process
/// before it): the preparation, a field option or the input itself each
/// rebuild the field.
void CheckFieldRebuilds(
  vtkLeavenVolumeAlgorithm* sampler, vtkSphereSource* sphere, vtkIdType processBuilds)
{
  sampler->SetScale(1.0, 2.0, 1.0);
  CHECK(Update(sampler) == 1, "new scale");
  CHECK(sampler->GetSdfBuilds() == 2, "scale rebuilds the field");
  sampler->SetSdfTolerance(2e-3);
  CHECK(Update(sampler) == 1, "new tolerance");
  CHECK(sampler->GetSdfBuilds() == 3, "tolerance rebuilds the field");
  sphere->SetRadius(2.5);
  CHECK(Update(sampler) == 1, "new input");
  CHECK(sampler->GetSdfBuilds() == 4, "a modified input rebuilds the field");
  CHECK(vtkLeavenVolumeAlgorithm::GetProcessSdfBuildCount() == processBuilds + 3,
    "three builds in the process");
}

/// A sheet thinner than 2r, and an input without triangles: a warning and no
/// particle. A negative scale, and more particles than MaximumParticles: one
/// error each, and no output.
void CheckThinAndBad(vtkLeavenVolumeAlgorithm* sampler)
{
  vtkNew<vtkCubeSource> sheet;
  sheet->SetXLength(1.0);
  sheet->SetYLength(1.0);
  sheet->SetZLength(0.01);
  MessageCounter messages(sampler);
  sampler->SetInputConnection(sheet->GetOutputPort());
  CHECK(Update(sampler) == 1, "a sheet thinner than 2r is not an error");
  CHECK(
    sampler->GetOutput()->GetNumberOfPoints() == 0, "a sheet thinner than 2r holds no particle");
  CHECK(messages.Warnings == 1 && messages.Errors == 0,
    "one warning expected, got " << messages.Warnings);
  CHECK(messages.Last.find("thinner") != std::string::npos, "warning text: " << messages.Last);

  messages.Reset();
  sampler->SetScale(1.0, -1.0, 1.0);
  CHECK(Update(sampler) == 0, "a negative scale is an error");
  CHECK(messages.Errors == 1, "one error expected, got " << messages.Errors);

  messages.Reset();
  sampler->SetScale(1.0, 1.0, 1.0);
  sampler->SetSurfaceClearance(0.0);
  sampler->SetRadius(0.001);
  sampler->SetMaximumParticles(1000);
  CHECK(Update(sampler) == 0, "too many particles is an error");
  CHECK(messages.Errors == 1 && messages.Last.find("limit") != std::string::npos,
    "the error names the limit: " << messages.Last);
  CHECK(sampler->GetOutput()->GetNumberOfPoints() == 0, "no output after an error");

  vtkSmartPointer<vtkLeavenVolumeAlgorithm> other = vtk::TakeSmartPointer(sampler->NewInstance());
  MessageCounter otherMessages(other);
  vtkNew<vtkPolyData> empty;
  other->SetInputData(empty);
  CHECK(Update(other) == 1, "an input without triangles is not an error");
  CHECK(other->GetOutput()->GetNumberOfPoints() == 0 && otherMessages.Warnings == 1 &&
          otherMessages.Errors == 0,
    "an input without triangles gives a warning and no particle");
}

} // namespace
