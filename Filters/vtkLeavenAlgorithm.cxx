#include "vtkLeavenAlgorithm.h"

#include <algorithm>

#include "mesh/MeshPreparation.h"

#include "vtkDataObject.h"
#include "vtkDemandDrivenPipeline.h"
#include "vtkExecutive.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkStreamingDemandDrivenPipeline.h"

static_assert(vtkLeavenAlgorithm::PREPARED == static_cast<int>(leaven::OutputFrame::Prepared),
  "OutputFrame values must match leaven::OutputFrame");
static_assert(vtkLeavenAlgorithm::INPUT_UNITS == static_cast<int>(leaven::OutputFrame::InputUnits),
  "OutputFrame values must match leaven::OutputFrame");

//------------------------------------------------------------------------------
vtkLeavenAlgorithm::vtkLeavenAlgorithm()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
  const leaven::PreparationOptions defaults;
  this->NormalizeMesh = defaults.normalize;
  for (int i = 0; i < 3; ++i)
  {
    this->Scale[i] = defaults.scale[i];
  }
  this->OutputFrame = static_cast<int>(leaven::OutputFrame::InputUnits);
}

//------------------------------------------------------------------------------
vtkLeavenAlgorithm::~vtkLeavenAlgorithm() = default;

//------------------------------------------------------------------------------
const char* vtkLeavenAlgorithm::GetOutputFrameAsString() const
{
  return this->OutputFrame == INPUT_UNITS ? "InputUnits" : "Prepared";
}

//------------------------------------------------------------------------------
const char* vtkLeavenAlgorithm::GetLengthUnitAsString() const
{
  if (this->NormalizeMesh)
  {
    return "NormalizedLongestSide";
  }
  const bool scaled = this->Scale[0] != 1.0 || this->Scale[1] != 1.0 || this->Scale[2] != 1.0;
  return scaled ? "ScaledInputUnits" : "InputUnits";
}

//------------------------------------------------------------------------------
vtkTypeBool vtkLeavenAlgorithm::ProcessRequest(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA()))
  {
    return this->RequestData(request, inputVector, outputVector);
  }
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
  {
    return this->RequestUpdateExtent(request, inputVector, outputVector);
  }
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
  {
    return this->RequestInformation(request, inputVector, outputVector);
  }
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
vtkDataObject* vtkLeavenAlgorithm::GetInput()
{
  return this->GetExecutive()->GetInputData(0, 0);
}

void vtkLeavenAlgorithm::SetInputData(vtkDataObject* input)
{
  this->SetInputData(0, input);
}

void vtkLeavenAlgorithm::SetInputData(int port, vtkDataObject* input)
{
  this->SetInputDataInternal(port, input);
}

void vtkLeavenAlgorithm::AddInputData(vtkDataObject* input)
{
  this->AddInputData(0, input);
}

void vtkLeavenAlgorithm::AddInputData(int port, vtkDataObject* input)
{
  this->AddInputDataInternal(port, input);
}

//------------------------------------------------------------------------------
int vtkLeavenAlgorithm::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port != 0)
  {
    return 0;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkLeavenAlgorithm::RequestInformation(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** vtkNotUsed(inputVector), vtkInformationVector* vtkNotUsed(outputVector))
{
  return 1;
}

//------------------------------------------------------------------------------
int vtkLeavenAlgorithm::RequestUpdateExtent(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* vtkNotUsed(outputVector))
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo)
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkLeavenAlgorithm::RequestedPiece(vtkInformationVector* outputVector, int& piece, int& pieces)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  piece = 0;
  pieces = 1;
  if (outInfo && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
      outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()))
  {
    pieces = std::max(1, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()));
    piece =
      std::min(std::max(0, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())),
        pieces - 1);
  }
}

//------------------------------------------------------------------------------
void vtkLeavenAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NormalizeMesh: " << (this->NormalizeMesh ? "On" : "Off") << "\n";
  os << indent << "Scale: (" << this->Scale[0] << ", " << this->Scale[1] << ", " << this->Scale[2]
     << ")\n";
  os << indent << "OutputFrame: " << this->GetOutputFrameAsString() << "\n";
  os << indent << "MemoryLimit: " << this->MemoryLimit << " MB\n";
}
