#include "vtkLeavenMeshAlgorithm.h"

#include "sph/ParticleVolume.h"

#include "vtkDataObject.h"
#include "vtkExecutive.h"
#include "vtkInformation.h"
#include "vtkPolyData.h"

//------------------------------------------------------------------------------
vtkLeavenMeshAlgorithm::vtkLeavenMeshAlgorithm()
  : RestDensity(leaven::ParticleVolumeOptions{}.restDensity)
{
}

//------------------------------------------------------------------------------
vtkLeavenMeshAlgorithm::~vtkLeavenMeshAlgorithm() = default;

//------------------------------------------------------------------------------
vtkPolyData* vtkLeavenMeshAlgorithm::GetOutput()
{
  return this->GetOutput(0);
}

vtkPolyData* vtkLeavenMeshAlgorithm::GetOutput(int port)
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(port));
}

void vtkLeavenMeshAlgorithm::SetOutput(vtkDataObject* output)
{
  this->GetExecutive()->SetOutputData(0, output);
}

//------------------------------------------------------------------------------
int vtkLeavenMeshAlgorithm::FillOutputPortInformation(int vtkNotUsed(port), vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
  return 1;
}

//------------------------------------------------------------------------------
void vtkLeavenMeshAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RestDensity: " << this->RestDensity << "\n";
}
