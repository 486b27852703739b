#include "vtkSamplingQuality.h"

#include "quality/SamplingQuality.h"
#include "sampling/VolumeBlueNoiseSampler.h"
#include "support/Parallel.h"
#include "vtkLeavenFieldCache.h"
#include "vtkLeavenMeshConversion.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <cmath>
#include <limits>
#include <string>

static_assert(
  vtkSamplingQuality::AUTOMATIC == static_cast<int>(leaven::ParticleSetKind::Automatic) &&
    vtkSamplingQuality::SURFACE == static_cast<int>(leaven::ParticleSetKind::Surface) &&
    vtkSamplingQuality::VOLUME == static_cast<int>(leaven::ParticleSetKind::Volume) &&
    vtkSamplingQuality::INVERTED_VOLUME ==
      static_cast<int>(leaven::ParticleSetKind::InvertedVolume),
  "ParticleSet values must match leaven::ParticleSetKind");

vtkStandardNewMacro(vtkSamplingQuality);

struct vtkSamplingQuality::Internals
{
  leaven::filters::FieldCache Mesh;
};

namespace
{

/// The value of a constant point array \p name of \p input: NaN when absent,
/// infinity when it varies (by more than a relative 1e-6) or is not a number.
/// From a float array (the samplers' Radius and Spacing), the lower end of the
/// values its float could stand for (a relative 2^-24 less): a set exactly at
/// its spacing then reads a spacing ratio of at least 1, not 0.9999999.
double ConstantPointArray(vtkPointSet* input, const char* name)
{
  vtkDataArray* array = input->GetPointData()->GetArray(name);
  if (!array || array->GetNumberOfTuples() == 0)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double range[2];
  array->GetRange(range, 0);
  if (!(range[1] - range[0] <= 1e-6 * std::abs(range[1])))
  {
    return std::numeric_limits<double>::infinity();
  }
  return array->GetDataType() == VTK_FLOAT ? range[0] * (1.0 - 0x1.0p-24) : range[0];
}

std::vector<leaven::Vec3> Positions(vtkPointSet* input)
{
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<leaven::Vec3> positions(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    input->GetPoint(i, p);
    positions[static_cast<std::size_t>(i)] = leaven::Vec3(p[0], p[1], p[2]);
  }
  return positions;
}

} // namespace

//------------------------------------------------------------------------------
vtkSamplingQuality::vtkSamplingQuality()
  : Internal(new Internals)
{
  const leaven::SamplingQualityOptions defaults;
  this->Spacing = defaults.spacing;
  this->RestDensity = defaults.restDensity;
  this->NumberOfProbes = static_cast<vtkIdType>(defaults.probes);
  this->Seed = static_cast<int>(defaults.seed);
  this->ParticleSet = static_cast<int>(defaults.kind);
  this->SurfaceClearance = defaults.surfaceClearance;
  this->NumberOfThreads = defaults.threads;
  this->SetNumberOfInputPorts(2);
}

//------------------------------------------------------------------------------
vtkSamplingQuality::~vtkSamplingQuality() = default;

//------------------------------------------------------------------------------
void vtkSamplingQuality::SetMeshConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

void vtkSamplingQuality::SetMeshData(vtkDataObject* mesh)
{
  this->SetInputData(1, mesh);
}

//------------------------------------------------------------------------------
const char* vtkSamplingQuality::GetParticleSetAsString() const
{
  return leaven::particleSetKindName(static_cast<leaven::ParticleSetKind>(this->ParticleSet));
}

//------------------------------------------------------------------------------
vtkIdType vtkSamplingQuality::GetSdfBuilds() const
{
  return static_cast<vtkIdType>(this->Internal->Mesh.GetBuildCount());
}

//------------------------------------------------------------------------------
int vtkSamplingQuality::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return this->Superclass::FillInputPortInformation(port, info);
}

//------------------------------------------------------------------------------
int vtkSamplingQuality::ComputeInputUpdateExtent(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* vtkNotUsed(outputVector))
{
  // The particles keep the downstream request; they are measured against the whole mesh.
  if (vtkInformation* meshInfo = inputVector[1]->GetInformationObject(0))
  {
    meshInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    meshInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
    meshInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSamplingQuality::RequestData(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  namespace lf = leaven::filters;
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* output = vtkPointSet::GetData(outputVector, 0);
  if (!input || !output)
  {
    vtkErrorMacro(<< "a point set input and output are needed");
    return 0;
  }
  vtkDataSet* meshInput = vtkDataSet::GetData(inputVector[1], 0);

  return lf::RunReportingErrors(this, output,
    [&]() -> int
    {
      leaven::SamplingQualityOptions options;
      options.spacing = this->Spacing > 0.0 ? this->Spacing : ConstantPointArray(input, "Spacing");
      if (std::isnan(options.spacing))
      {
        vtkErrorMacro(
          << "Spacing is 0 and the input has no Spacing point array: set Spacing to the "
             "intended minimum distance between particle centres");
        return 0;
      }
      if (std::isinf(options.spacing))
      {
        vtkErrorMacro(<< "the input's Spacing point array is not constant: set Spacing");
        return 0;
      }
      const double radius = ConstantPointArray(input, "Radius");
      options.radius = std::isfinite(radius) && radius > 0.0 ? radius : 0.0;
      options.restDensity = this->RestDensity;
      options.probes = static_cast<std::size_t>(this->NumberOfProbes);
      options.seed = static_cast<std::uint64_t>(this->Seed);
      options.kind = static_cast<leaven::ParticleSetKind>(this->ParticleSet);
      options.surfaceClearance = this->SurfaceClearance;
      options.threads = this->NumberOfThreads;

      const leaven::Progress progress = lf::MakeProgress(this);
      const leaven::SignedDistanceField* mesh = nullptr;
      lf::CachedField noMesh;
      const lf::CachedField* cached = &noMesh;
      if (meshInput)
      {
        leaven::SdfOptions sdf;
        sdf.tolerance = leaven::kBlueNoiseFieldTolerance; // it only accelerates exact decisions
        sdf.threads = this->NumberOfThreads;
        cached = &this->Internal->Mesh.GetMapped(
          meshInput, this, leaven::AxisAlignedMap{}, sdf, progress.sub(0.0, 0.4));
        mesh = cached->field.get();
        if (!mesh)
        {
          vtkWarningMacro(<< "the mesh has no triangle; the particles are measured without it");
        }
      }
      const leaven::SamplingQualityReport q = leaven::measureSamplingQuality(
        Positions(input), options, mesh, progress.sub(mesh && cached->rebuilt ? 0.4 : 0.0, 1.0));
      if (q.spacingRatio.empty())
      {
        vtkWarningMacro(<< "the input has no point to measure");
      }

      output->ShallowCopy(input);
      lf::AddPointArray(output, "SpacingRatio", q.spacingRatio);
      lf::AddPointArray(output, "Density", q.density);
      if (mesh)
      {
        lf::AddPointArray(output, "SignedDistance", q.signedDistance);
        lf::AddPointArray(output, "Clearance", q.clearance);
      }

      vtkFieldData* fd = output->GetFieldData();
      lf::AddField(fd, "QualitySpacing", options.spacing);
      lf::AddField(
        fd, "QualityRadius", options.radius > 0.0 ? options.radius : 0.5 * options.spacing);
      lf::AddField(fd, "QualityRestDensity", options.restDensity);
      lf::AddField(fd, "QualityKernel", std::string("CubicSplineM4"));
      lf::AddField(fd, "QualitySmoothingLength", options.spacing);
      lf::AddField(fd, "QualitySupport", 2.0 * options.spacing);
      lf::AddField(fd, "QualityNumberOfThreads", static_cast<long long>(options.threads));
      lf::AddField(fd, "QualityThreadsUsed",
        static_cast<long long>(leaven::effectiveThreadCount(options.threads)));
      lf::AddField(fd, "MinimumSpacingRatio", q.minimumSpacingRatio);
      lf::AddField(fd, "MeanSpacingRatio", q.meanSpacingRatio);
      lf::AddField(fd, "DensityParticles", static_cast<long long>(q.densityStats.interior));
      lf::AddField(fd, "DensityMean", q.densityStats.mean);
      lf::AddField(fd, "DensitySpread", q.densityStats.relativeSpread);
      lf::AddField(fd, "DensityInteriorDepth", q.interiorDepth);
      if (mesh)
      {
        lf::AddField(fd, "ParticleSet", std::string(leaven::particleSetKindName(q.kind)));
        lf::AddField(fd, "QualitySurfaceClearance", options.surfaceClearance);
        lf::AddField(fd, "QualitySeed", static_cast<long long>(options.seed));
        lf::AddField(fd, "Probes", static_cast<long long>(q.probes));
        lf::AddField(fd, "LargestGap", q.largestGap);
        lf::AddField(fd, "LargestGapRatio", q.largestGapRatio);
        lf::AddField(fd, "FractionInside", q.fractionInside);
        lf::AddField(fd, "FractionInDomain", q.fractionInDomain);
        lf::AddField(fd, "MaximumSurfaceDistance", q.maximumSurfaceDistance);
        lf::AddField(fd, "QualitySdfBuilds", static_cast<long long>(this->GetSdfBuilds()));
      }
      lf::AddField(fd, "SecondsQuality", q.secondsNeighbours + q.secondsDistance + q.secondsProbes);
      return 1;
    });
}

//------------------------------------------------------------------------------
void vtkSamplingQuality::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Spacing: " << this->Spacing << "\n";
  os << indent << "RestDensity: " << this->RestDensity << "\n";
  os << indent << "NumberOfProbes: " << this->NumberOfProbes << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "ParticleSet: " << this->GetParticleSetAsString() << "\n";
  os << indent << "SurfaceClearance: " << this->SurfaceClearance << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "SdfBuilds: " << this->GetSdfBuilds() << "\n";
}
