#include "vtkVolumeBlueNoiseSampler.h"

#include "sampling/VolumeBlueNoiseSampler.h"
#include "sph/ParticleVolume.h"
#include "support/Validation.h"
#include "vtkLeavenFieldCache.h"
#include "vtkLeavenMeshConversion.h"
#include "vtkLeavenPieceExchange.h"

#include "vtkFieldData.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

#include <limits>
#include <string>

vtkStandardNewMacro(vtkVolumeBlueNoiseSampler);

//------------------------------------------------------------------------------
vtkVolumeBlueNoiseSampler::vtkVolumeBlueNoiseSampler()
{
  const leaven::VolumeBlueNoiseOptions defaults;
  this->Density = defaults.density;
  this->Trials = defaults.trials;
  this->Seed = static_cast<int>(defaults.seed);
  this->Maximal = defaults.maximal;
  this->Relax = defaults.relax;
  this->RelaxIterations = defaults.relaxIterations;
  this->ComputeDensityStatistics = defaults.computeDensityStatistics;
  this->MaximumParticles = static_cast<vtkIdType>(defaults.maximumParticles);
  this->NumberOfThreads = defaults.threads;
  this->OutputFrame = static_cast<int>(defaults.outputFrame);
  this->SdfTolerance = leaven::kBlueNoiseFieldTolerance;
}

//------------------------------------------------------------------------------
vtkVolumeBlueNoiseSampler::~vtkVolumeBlueNoiseSampler() = default;

//------------------------------------------------------------------------------
leaven::VolumeBlueNoiseOptions vtkVolumeBlueNoiseSampler::MakeOptions(
  const leaven::filters::VolumeFields* fields)
{
  leaven::requireAtLeast("Seed", this->Seed, 0);
  leaven::VolumeBlueNoiseOptions options;
  this->CopyDomainOptions(options, fields);
  if (fields)
  {
    options.toPrepared = fields->mesh->toPrepared;
    options.obstacles = fields->obstacles;
  }
  options.density = this->Density;
  options.trials = this->Trials;
  options.seed = static_cast<std::uint64_t>(this->Seed);
  options.maximal = this->Maximal != 0;
  options.relax = this->Relax != 0;
  options.relaxIterations = this->RelaxIterations;
  options.computeDensityStatistics = this->ComputeDensityStatistics != 0;
  options.restDensity = this->RestDensity;
  options.maximumParticles = static_cast<std::uint64_t>(this->MaximumParticles);
  options.threads = this->NumberOfThreads;
  options.outputFrame = leaven::filters::MakeOutputFrame(this);
  options.memoryLimit = leaven::filters::MakeMemoryLimit(this);
  // The output's points and vertex cells, and Radius.
  // The output's points and vertex cells, Radius and Spacing (float), Volume
  // (double) and Mass (double) when asked for.
  options.extraBytesPerParticle = leaven::filters::kPointAndVertexBytes + 2 * sizeof(float) +
                                  sizeof(double) + (this->RestDensity > 0.0 ? sizeof(double) : 0);
  return options;
}

//------------------------------------------------------------------------------
std::vector<std::string> vtkVolumeBlueNoiseSampler::ValidateOptions()
{
  return leaven::validateOptions(this->MakeOptions(nullptr));
}

//------------------------------------------------------------------------------
int vtkVolumeBlueNoiseSampler::Sample(const leaven::filters::VolumeFields& fields,
  vtkPolyData* output, const leaven::Progress& progress)
{
  namespace lf = leaven::filters;
  const lf::CachedField& mesh = *fields.mesh;

  leaven::VolumeBlueNoiseOptions options = this->MakeOptions(&fields);
  // With one process per piece, as ParaView runs under MPI, the pieces talk
  // through the global controller; otherwise each samples everything and
  // keeps its slab.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  vtkLeavenPieceExchange exchange(controller);
  options.piece = fields.piece;
  options.pieces = fields.pieces;
  if (fields.pieces > 1 && controller && controller->GetNumberOfProcesses() == fields.pieces &&
      controller->GetLocalProcessId() == fields.piece)
  {
    options.exchange = &exchange;
  }
  const leaven::VolumeBlueNoiseSamples samples =
    leaven::sampleVolumeBlueNoise(*mesh.field, options, progress);
  const leaven::VolumeBlueNoiseSamples::Stats& stats = samples.stats;

  // Volumes: with the other pieces' particles next to the slab and sums over
  // the whole set, so that they equal a one-piece run's.
  leaven::ParticleVolumes volumes;
  if (options.pieces == 1)
  {
    volumes = leaven::blueNoiseVolumes(samples.positions, *mesh.field,
      leaven::makeDomainOptions(options), options.toPrepared, options.outputFrame, options.threads);
  }
  else
  {
    std::vector<leaven::Vec3> near = samples.neighboursBefore;
    near.insert(near.end(), samples.positions.begin(), samples.positions.end());
    near.insert(near.end(), samples.neighboursAfter.begin(), samples.neighboursAfter.end());
    volumes = leaven::blueNoiseVolumesOfPiece(near, samples.neighboursBefore.size(),
      samples.positions.size(), *mesh.field, leaven::makeDomainOptions(options), options.toPrepared,
      options.outputFrame, options.piece, options.pieces,
      samples.distributed ? options.exchange : nullptr, options.threads);
  }

  lf::SetPointsAndVertices(output, samples.positions);
  lf::AddParticleSizeArrays(output, samples.radius, 2.0 * samples.radius);
  lf::AddParticleVolumes(
    output, volumes, options.restDensity, options.toPrepared, options.outputFrame);

  vtkFieldData* fd = output->GetFieldData();
  lf::RecordPreparation(fd, this, mesh.toPrepared, mesh.input);
  // Parameters.
  lf::AddField(fd, "Radius", options.radius);
  lf::AddField(fd, "RadiusAutomatic", static_cast<long long>(this->Radius == 0.0 ? 1 : 0));
  lf::AddField(fd, "OutputRadius", samples.radius);
  lf::AddField(fd, "Density", options.density);
  lf::AddField(fd, "Trials", static_cast<long long>(options.trials));
  lf::AddField(fd, "Seed", static_cast<long long>(options.seed));
  lf::AddField(fd, "Maximal", static_cast<long long>(options.maximal ? 1 : 0));
  lf::AddField(fd, "Relax", static_cast<long long>(options.relax ? 1 : 0));
  lf::AddField(fd, "RelaxIterations", static_cast<long long>(options.relaxIterations));
  lf::AddField(fd, "ComputeDensityStatistics",
    static_cast<long long>(options.computeDensityStatistics ? 1 : 0));
  this->AddFieldOptionFields(fd, fields);
  // Results.
  lf::AddField(fd, "Particles", static_cast<long long>(samples.positions.size()));
  lf::AddField(fd, "Cells", static_cast<long long>(stats.cells));
  lf::AddField(fd, "InsideCells", static_cast<long long>(stats.insideCells));
  lf::AddField(fd, "AfterTrials", static_cast<long long>(stats.afterTrials));
  lf::AddField(fd, "AfterFill", static_cast<long long>(stats.afterFill));
  lf::AddField(fd, "FillRounds", static_cast<long long>(stats.fillRounds));
  lf::AddField(fd, "Volume", stats.volume);
  lf::AddField(fd, "LatticeRatio", stats.latticeRatio);
  // The density statistics, NaN where they were not measured (neither Relax nor
  // ComputeDensityStatistics).
  const bool measured = options.relax || options.computeDensityStatistics;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto ifMeasured = [&](double v) { return measured ? v : nan; };
  lf::AddField(fd, "InteriorParticles", static_cast<long long>(stats.after.interior));
  lf::AddField(fd, "DensityMeanBefore", ifMeasured(stats.before.mean));
  lf::AddField(fd, "DensitySpreadBefore", ifMeasured(stats.before.relativeSpread));
  lf::AddField(fd, "DensityMeanAfter", ifMeasured(stats.after.mean));
  lf::AddField(fd, "DensitySpreadAfter", ifMeasured(stats.after.relativeSpread));
  lf::AddField(fd, "RestVolume", ifMeasured(stats.restVolume));
  lf::AddField(fd, "SuggestedMass", ifMeasured(stats.suggestedMass));
  lf::AddField(fd, "MinimumDistanceAfterRelax", stats.minimumDistanceAfterRelax);
  lf::AddField(fd, "RelaxRefilled", static_cast<long long>(stats.refilled));
  this->AddFieldResultFields(fd, fields);
  lf::AddField(fd, "SecondsSetup", stats.secondsSetup);
  lf::AddField(fd, "SecondsTrials", stats.secondsTrials);
  lf::AddField(fd, "SecondsFill", stats.secondsFill);
  lf::AddField(fd, "SecondsRelax", stats.secondsRelax);
  lf::AddField(fd, "SecondsRefill", stats.secondsRefill);
  lf::AddField(fd, "SecondsDensityStatistics", stats.secondsStatistics);
  lf::AddField(fd, "Piece", static_cast<long long>(options.piece));
  lf::AddField(fd, "NumberOfPieces", static_cast<long long>(options.pieces));
  lf::AddField(fd, "Distributed", static_cast<long long>(samples.distributed ? 1 : 0));
  lf::AddField(fd, "SlabFirstLayer", static_cast<long long>(samples.firstLayer));
  lf::AddField(fd, "SlabLayers", static_cast<long long>(samples.layers));
  lf::AddField(fd, "Peers", static_cast<long long>(samples.peers.size()));
  lf::AddField(fd, "ExchangeSteps", static_cast<long long>(stats.exchangeSteps));
  lf::AddField(fd, "ExchangeBuffers", static_cast<long long>(stats.exchangeBuffers));
  lf::AddField(fd, "ExchangeBytes", static_cast<long long>(stats.exchangeBytes));
  lf::AddField(fd, "GhostParticles", static_cast<long long>(stats.ghostParticles));

  if (samples.positions.empty() && options.pieces == 1) // a piece may hold no particle
  {
    vtkWarningMacro(
      << "no particle fits: the object is thinner than a particle needs (diameter 2r = "
      << 2.0 * options.radius << " plus a clearance of " << options.surfaceClearance
      << " r on each side); the output is empty. Use a smaller Radius or "
         "SurfaceClearance.");
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkVolumeBlueNoiseSampler::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Density: " << this->Density << "\n";
  os << indent << "Trials: " << this->Trials << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "Maximal: " << (this->Maximal ? "On" : "Off") << "\n";
  os << indent << "Relax: " << (this->Relax ? "On" : "Off") << "\n";
  os << indent << "RelaxIterations: " << this->RelaxIterations << "\n";
  os << indent << "ComputeDensityStatistics: " << (this->ComputeDensityStatistics ? "On" : "Off")
     << "\n";
}
