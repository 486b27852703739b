// Samples a sphere with vtkSurfaceSampler and prints how many samples it placed.
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkSurfaceSampler.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char* argv[])
{
  const double distance = argc > 1 ? std::atof(argv[1]) : 0.05;

  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(32);

  vtkNew<vtkSurfaceSampler> sampler;
  sampler->SetInputConnection(sphere->GetOutputPort());
  sampler->SetMinimumDistance(distance); // a fraction of the sphere's diameter
  sampler->Update();

  const vtkIdType count = sampler->GetOutput()->GetNumberOfPoints();
  std::cout << count << " samples at minimum distance " << sampler->GetMinimumDistance()
            << std::endl;
  return count > 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
