#include "vtkSurfaceSampler.h"

#include "sampling/SurfaceSampler.h"
#include "sph/ParticleVolume.h"
#include "support/Parallel.h"
#include "support/PieceExchange.h"
#include "support/Validation.h"
#include "vtkLeavenMeshConversion.h"
#include "vtkLeavenPieceExchange.h"

#include "vtkCommunicator.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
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

  // Each piece samples its slab of space (every process has the whole mesh:
  // RequestUpdateExtent() asks for it). With one process per piece, as
  // ParaView runs under MPI, the pieces talk through the global controller;
  // otherwise each samples everything and keeps its slab.
  int piece = 0, pieces = 1;
  RequestedPiece(outputVector, piece, pieces);
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool distributed = pieces > 1 && controller &&
                           controller->GetNumberOfProcesses() == pieces &&
                           controller->GetLocalProcessId() == piece;
  vtkLeavenPieceExchange exchange(controller);

  return lf::RunReportingErrors(this, output,
    [&]() -> int
    {
      // Options first: a bad one is reported before the input is read.
      leaven::SurfaceOptions options = this->MakeOptions();
      options.piece = piece;
      options.pieces = pieces;
      options.exchange = distributed ? &exchange : nullptr;
      lf::ReportWarnings(this, leaven::validateOptions(options));
      const lf::InputMesh mesh = lf::ToCoreMesh(input, this);
      if (mesh.mesh.triangles.empty())
      {
        vtkWarningMacro(<< "the input has no triangle to sample; the output is empty");
        return 1;
      }

      const leaven::SurfaceSamples samples =
        leaven::sampleSurface(mesh.mesh, options, lf::MakeProgress(this));

      // Boundary volumes: from the other pieces' samples next to the slab too,
      // with the neighbour bins of the whole set, so they equal a one-piece run's.
      leaven::ParticleVolumes volumes;
      if (pieces == 1)
      {
        volumes = leaven::boundaryVolumes(samples.positions, samples.minimumDistance,
          samples.toPrepared, options.outputFrame, options.threads);
      }
      else
      {
        std::vector<leaven::Vec3> near = samples.neighboursBefore;
        near.insert(near.end(), samples.positions.begin(), samples.positions.end());
        near.insert(near.end(), samples.neighboursAfter.begin(), samples.neighboursAfter.end());
        leaven::Box3 layout;
        long long total = 0;
        if (distributed)
        {
          const leaven::Box3 mine =
            leaven::preparedLayout(samples.positions, samples.toPrepared, options.outputFrame);
          double low[3], high[3], lowAll[3], highAll[3];
          for (int a = 0; a < 3; ++a)
          {
            low[a] = mine.isEmpty() ? VTK_DOUBLE_MAX : mine.min()[a];
            high[a] = mine.isEmpty() ? -VTK_DOUBLE_MAX : mine.max()[a];
          }
          long long count = static_cast<long long>(samples.positions.size());
          if (!controller->AllReduce(low, lowAll, 3, vtkCommunicator::MIN_OP) ||
              !controller->AllReduce(high, highAll, 3, vtkCommunicator::MAX_OP) ||
              !controller->AllReduce(&count, &total, 1, vtkCommunicator::SUM_OP))
          {
            throw leaven::Error("the MPI all-reduce of the samples' bounds failed");
          }
          layout = leaven::Box3(leaven::Vec3(lowAll[0], lowAll[1], lowAll[2]),
            leaven::Vec3(highAll[0], highAll[1], highAll[2]));
        }
        else
        {
          // This process sampled everything: the neighbours are all the others.
          layout = leaven::preparedLayout(near, samples.toPrepared, options.outputFrame);
          total = static_cast<long long>(near.size());
        }
        if (total > 0)
        {
          volumes = leaven::boundaryVolumesOfPiece(near, samples.neighboursBefore.size(),
            samples.positions.size(), layout, static_cast<std::size_t>(total),
            samples.minimumDistance, samples.toPrepared, options.outputFrame, options.threads);
        }
        else
        {
          volumes = leaven::boundaryVolumes(samples.positions, samples.minimumDistance,
            samples.toPrepared, options.outputFrame, options.threads);
        }
      }

      lf::SetPointsAndVertices(output, samples.positions);
      lf::AddParticleSizeArrays(output, samples.radius, samples.radius);
      lf::AddPointNormals(output, "Normals", samples.normals);
      lf::AddSourceCellArray(output, "TriangleId", samples.triangles, mesh);
      lf::AddParticleVolumes(
        output, volumes, this->RestDensity, samples.toPrepared, options.outputFrame);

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
      lf::AddField(fd, "Piece", static_cast<long long>(options.piece));
      lf::AddField(fd, "NumberOfPieces", static_cast<long long>(options.pieces));
      lf::AddField(fd, "Distributed", static_cast<long long>(distributed ? 1 : 0));
      lf::AddField(fd, "SlabFirstLayer", static_cast<long long>(samples.firstLayer));
      lf::AddField(fd, "SlabLayers", static_cast<long long>(samples.layers));
      lf::AddField(fd, "Peers", static_cast<long long>(samples.peers.size()));
      lf::AddField(fd, "ExchangeSteps", static_cast<long long>(stats.exchangeSteps));
      lf::AddField(fd, "ExchangeBuffers", static_cast<long long>(stats.exchangeBuffers));
      lf::AddField(fd, "ExchangeBytes", static_cast<long long>(stats.exchangeBytes));
      lf::AddField(fd, "GhostSamples", static_cast<long long>(stats.ghostSamples));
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
