#include "vtkSurfaceSampler.h"

#include "sampling/SurfaceSampler.h"
#include "sph/ParticleVolume.h"
#include "support/Parallel.h"
#include "support/Validation.h"
#include "vtkLeavenMeshConversion.h"

#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

static_assert(vtkSurfaceSampler::EUCLIDEAN == static_cast<int>(leaven::DistanceNorm::Euclidean),
  "DistanceNorm values must match leaven::DistanceNorm");
static_assert(vtkSurfaceSampler::GEODESIC == static_cast<int>(leaven::DistanceNorm::Geodesic),
  "DistanceNorm values must match leaven::DistanceNorm");

vtkStandardNewMacro(vtkSurfaceSampler);

//------------------------------------------------------------------------------
vtkSurfaceSampler::vtkSurfaceSampler()
{
  const leaven::SurfaceOptions defaults;
  this->MinimumDistance = defaults.minimumDistance;
  this->Density = defaults.density;
  this->Trials = defaults.trials;
  this->DistanceNorm = static_cast<int>(defaults.norm);
  this->Seed = static_cast<int>(defaults.seed);
  this->FillGaps = defaults.fillGaps;
  this->NumberOfThreads = defaults.threads;
  this->NormalizeMesh = defaults.preparation.normalize;
  for (int i = 0; i < 3; ++i)
  {
    this->Scale[i] = defaults.preparation.scale[i];
  }
  this->OutputFrame = static_cast<int>(defaults.outputFrame);
}

//------------------------------------------------------------------------------
vtkSurfaceSampler::~vtkSurfaceSampler() = default;

//------------------------------------------------------------------------------
const char* vtkSurfaceSampler::GetDistanceNormAsString() const
{
  return this->DistanceNorm == GEODESIC ? "Geodesic" : "Euclidean";
}

//------------------------------------------------------------------------------
leaven::SurfaceOptions vtkSurfaceSampler::MakeOptions()
{
  leaven::requireAtLeast("Seed", this->Seed, 0);
  leaven::SurfaceOptions options;
  options.minimumDistance = this->MinimumDistance;
  options.density = this->Density;
  options.trials = this->Trials;
  options.norm = this->DistanceNorm == GEODESIC ? leaven::DistanceNorm::Geodesic
                                                : leaven::DistanceNorm::Euclidean;
  options.seed = static_cast<std::uint64_t>(this->Seed);
  options.fillGaps = this->FillGaps != 0;
  options.threads = this->NumberOfThreads;
  options.preparation = leaven::filters::MakePreparationOptions(this);
  options.outputFrame = leaven::filters::MakeOutputFrame(this);
  options.memoryLimit = leaven::filters::MakeMemoryLimit(this);
  // The output's points and vertex cells, Radius, Normals and TriangleId.
  options.extraBytesPerSample =
    leaven::filters::kPointAndVertexBytes + sizeof(float) + 3 * sizeof(float) + sizeof(int);
  return options;
}

//------------------------------------------------------------------------------
int vtkSurfaceSampler::RequestData(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  namespace lf = leaven::filters;
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!output)
  {
    vtkErrorMacro(<< "no output polydata");
    return 0;
  }

  if (!IsWorkingPiece(outputVector))
  {
    return 1; // piece 0 samples the whole mesh; this one stays empty
  }

  return lf::RunReportingErrors(this, output,
    [&]() -> int
    {
      // Options first: a bad one is reported before the input is read.
      const leaven::SurfaceOptions options = this->MakeOptions();
      lf::ReportWarnings(this, leaven::validateOptions(options));
      const lf::InputMesh mesh = lf::ToCoreMesh(input, this);
      if (mesh.mesh.triangles.empty())
      {
        vtkWarningMacro(<< "the input has no triangle to sample; the output is empty");
        return 1;
      }

      const leaven::SurfaceSamples samples =
        leaven::sampleSurface(mesh.mesh, options, lf::MakeProgress(this));

      lf::SetPointsAndVertices(output, samples.positions);
      lf::AddParticleSizeArrays(output, samples.radius, samples.radius);
      lf::AddPointNormals(output, "Normals", samples.normals);
      lf::AddSourceCellArray(output, "TriangleId", samples.triangles, mesh);
      lf::AddParticleVolumes(output,
        leaven::boundaryVolumes(samples.positions, samples.minimumDistance, samples.toPrepared,
          options.outputFrame, options.threads),
        this->RestDensity, samples.toPrepared, options.outputFrame);

      vtkFieldData* fd = output->GetFieldData();
      lf::RecordPreparation(fd, this, samples.toPrepared, mesh);
      lf::AddField(fd, "MinimumDistance", samples.minimumDistance);
      lf::AddField(fd, "MinimumDistanceAutomatic",
        static_cast<long long>(options.minimumDistance == 0.0 ? 1 : 0));
      lf::AddField(fd, "Radius", samples.radius);
      lf::AddField(fd, "Density", options.density);
      lf::AddField(fd, "Trials", static_cast<long long>(options.trials));
      lf::AddField(fd, "DistanceNorm", std::string(this->GetDistanceNormAsString()));
      lf::AddField(fd, "Seed", static_cast<long long>(options.seed));
      lf::AddField(fd, "FillGaps", static_cast<long long>(options.fillGaps ? 1 : 0));
      lf::AddField(fd, "NumberOfThreads", static_cast<long long>(options.threads));
      lf::AddField(
        fd, "ThreadsUsed", static_cast<long long>(leaven::effectiveThreadCount(options.threads)));
      const leaven::SurfaceSamples::Stats& stats = samples.stats;
      lf::AddField(fd, "SurfaceArea", stats.area);
      lf::AddField(fd, "Candidates", static_cast<long long>(stats.candidates));
      lf::AddField(fd, "Cells", static_cast<long long>(stats.cells));
      lf::AddField(fd, "AfterTrials", static_cast<long long>(stats.afterTrials));
      lf::AddField(fd, "AfterFill", static_cast<long long>(stats.afterFill));
      lf::AddField(fd, "FillRounds", static_cast<long long>(stats.fillRounds));
      lf::AddField(fd, "SecondsTrials", stats.secondsTrials);
      lf::AddField(fd, "SecondsFill", stats.secondsFill);
      lf::AddField(fd, "Samples", static_cast<long long>(samples.positions.size()));
      return 1;
    });
}

//------------------------------------------------------------------------------
void vtkSurfaceSampler::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MinimumDistance: " << this->MinimumDistance << "\n";
  os << indent << "Density: " << this->Density << "\n";
  os << indent << "Trials: " << this->Trials << "\n";
  os << indent << "DistanceNorm: " << this->GetDistanceNormAsString() << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "FillGaps: " << (this->FillGaps ? "On" : "Off") << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
