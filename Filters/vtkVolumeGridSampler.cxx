#include "vtkVolumeGridSampler.h"

#include "sampling/VolumeGridSampler.h"
#include "sph/ParticleVolume.h"
#include "vtkLeavenFieldCache.h"
#include "vtkLeavenMeshConversion.h"

#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <string>

static_assert(
  vtkVolumeGridSampler::SIMPLE_CUBIC == static_cast<int>(leaven::Lattice::SimpleCubic) &&
    vtkVolumeGridSampler::BODY_CENTERED_CUBIC ==
      static_cast<int>(leaven::Lattice::BodyCenteredCubic) &&
    vtkVolumeGridSampler::FACE_CENTERED_CUBIC ==
      static_cast<int>(leaven::Lattice::FaceCenteredCubic) &&
    vtkVolumeGridSampler::HEXAGONAL_CLOSE_PACKED ==
      static_cast<int>(leaven::Lattice::HexagonalClosePacked),
  "Lattice values must match leaven::Lattice");
static_assert(
  vtkVolumeGridSampler::BOUNDING_BOX == static_cast<int>(leaven::LatticeOrigin::BoundingBox) &&
    vtkVolumeGridSampler::WORLD == static_cast<int>(leaven::LatticeOrigin::World),
  "LatticeOrigin values must match leaven::LatticeOrigin");

vtkStandardNewMacro(vtkVolumeGridSampler);

//------------------------------------------------------------------------------
vtkVolumeGridSampler::vtkVolumeGridSampler()
{
  const leaven::VolumeGridOptions defaults;
  this->Lattice = static_cast<int>(defaults.lattice);
  this->LatticeOrigin = static_cast<int>(defaults.origin);
  this->MaximumParticles = static_cast<vtkIdType>(defaults.maximumParticles);
  this->NumberOfThreads = defaults.threads;
  this->OutputFrame = static_cast<int>(defaults.outputFrame);
  this->ComputeSignedDistance = defaults.signedDistance;
  this->SdfTolerance = leaven::kGridFieldTolerance;
}

//------------------------------------------------------------------------------
vtkVolumeGridSampler::~vtkVolumeGridSampler() = default;

//------------------------------------------------------------------------------
const char* vtkVolumeGridSampler::GetLatticeAsString() const
{
  return leaven::latticeName(static_cast<leaven::Lattice>(this->Lattice));
}

//------------------------------------------------------------------------------
const char* vtkVolumeGridSampler::GetLatticeOriginAsString() const
{
  return this->LatticeOrigin == WORLD ? "World" : "BoundingBox";
}

//------------------------------------------------------------------------------
leaven::VolumeGridOptions vtkVolumeGridSampler::MakeOptions(
  const leaven::filters::VolumeFields* fields)
{
  leaven::VolumeGridOptions options;
  this->CopyDomainOptions(options, fields);
  if (fields)
  {
    options.toPrepared = fields->mesh->toPrepared;
    options.obstacles = fields->obstacles;
    options.piece = fields->piece;
    options.pieces = fields->pieces;
  }
  options.lattice = static_cast<leaven::Lattice>(this->Lattice);
  options.origin = static_cast<leaven::LatticeOrigin>(this->LatticeOrigin);
  options.maximumParticles = static_cast<std::uint64_t>(this->MaximumParticles);
  options.threads = this->NumberOfThreads;
  options.outputFrame = leaven::filters::MakeOutputFrame(this);
  options.signedDistance = this->ComputeSignedDistance != 0;
  options.memoryLimit = leaven::filters::MakeMemoryLimit(this);
  // The output's points and vertex cells, Radius and Spacing (float), Volume
  // (double), and SignedDistance (float) and Mass (double) when asked for.
  options.extraBytesPerParticle = leaven::filters::kPointAndVertexBytes + 2 * sizeof(float) +
                                  sizeof(double) +
                                  (this->ComputeSignedDistance ? sizeof(float) : 0) +
                                  (this->RestDensity > 0.0 ? sizeof(double) : 0);
  return options;
}

//------------------------------------------------------------------------------
std::vector<std::string> vtkVolumeGridSampler::ValidateOptions()
{
  return leaven::validateOptions(this->MakeOptions(nullptr));
}

//------------------------------------------------------------------------------
int vtkVolumeGridSampler::Sample(const leaven::filters::VolumeFields& fields, vtkPolyData* output,
  const leaven::Progress& progress)
{
  namespace lf = leaven::filters;
  const lf::CachedField& mesh = *fields.mesh;

  const leaven::VolumeGridOptions options = this->MakeOptions(&fields);
  const leaven::VolumeGridSamples samples =
    leaven::sampleVolumeGrid(*mesh.field, options, progress);
  const leaven::VolumeGridSamples::Stats& stats = samples.stats;

  lf::SetPointsAndVertices(output, samples.positions);
  lf::AddParticleSizeArrays(output, samples.radius, 2.0 * samples.radius);
  lf::AddParticleVolumes(output,
    leaven::latticeVolumes(samples.positions.size(), samples.lattice.volumePerPoint(),
      options.toPrepared, options.outputFrame),
    this->RestDensity, options.toPrepared, options.outputFrame);
  if (options.signedDistance)
  {
    // The exact signed distance, in the output frame's length unit when that is one.
    const bool rescale =
      options.outputFrame == leaven::OutputFrame::InputUnits && options.toPrepared.isUniform();
    const double unit = rescale ? 1.0 / options.toPrepared.scale.x() : 1.0;
    vtkNew<vtkFloatArray> sd;
    sd->SetName("SignedDistance");
    float* values = lf::AllocateArray(
      sd.Get(), static_cast<vtkIdType>(samples.signedDistance.size()), 1, "SignedDistance");
    for (std::size_t i = 0; i < samples.signedDistance.size(); ++i)
    {
      values[i] = static_cast<float>(samples.signedDistance[i] * unit);
    }
    output->GetPointData()->AddArray(sd);
  }

  vtkFieldData* fd = output->GetFieldData();
  lf::RecordPreparation(fd, this, mesh.toPrepared, mesh.input);
  lf::AddField(fd, "Radius", options.radius);
  lf::AddField(fd, "RadiusAutomatic", static_cast<long long>(this->Radius == 0.0 ? 1 : 0));
  lf::AddField(fd, "OutputRadius", samples.radius);
  lf::AddField(fd, "Lattice", std::string(this->GetLatticeAsString()));
  lf::AddField(fd, "LatticeOrigin", std::string(this->GetLatticeOriginAsString()));
  lf::AddField(fd, "ComputeSignedDistance", static_cast<long long>(options.signedDistance ? 1 : 0));
  lf::AddField(fd, "Piece", static_cast<long long>(options.piece));
  lf::AddField(fd, "NumberOfPieces", static_cast<long long>(options.pieces));
  lf::AddField(fd, "SlabFirstPlane", static_cast<long long>(samples.firstIndex[2]));
  lf::AddField(fd, "SlabPlanes", static_cast<long long>(samples.cellCount[2]));
  this->AddFieldOptionFields(fd, fields);
  lf::AddField(fd, "Particles", static_cast<long long>(stats.count));
  lf::AddField(fd, "Volume", stats.volume);
  lf::AddField(fd, "VolumePerParticle", samples.lattice.volumePerPoint());
  lf::AddField(fd, "DensityRatio", stats.densityRatio);
  lf::AddField(fd, "NearestNeighbourDistance", samples.lattice.nearestNeighbour);
  lf::AddField(fd, "LatticeCell", samples.lattice.cell);
  lf::AddField(fd, "LatticeAnchor", samples.anchor);
  lf::AddField(fd, "LatticePoints", static_cast<long long>(stats.latticePoints));
  lf::AddField(fd, "EstimatedParticles", static_cast<long long>(stats.estimatedCount));
  lf::AddField(fd, "Bricks", static_cast<long long>(stats.bricks));
  lf::AddField(fd, "BandBricks", static_cast<long long>(stats.bandBricks));
  lf::AddField(fd, "ExactDistances", static_cast<long long>(stats.exactDistances));
  lf::AddField(fd, "FieldSigns", static_cast<long long>(stats.fieldSigns));
  lf::AddField(fd, "ExactSigns", static_cast<long long>(stats.exactSigns));
  lf::AddField(fd, "FarDistances", static_cast<long long>(stats.farDistances));
  lf::AddField(fd, "PointByPoint", static_cast<long long>(stats.pointByPoint ? 1 : 0));
  this->AddFieldResultFields(fd, fields);
  lf::AddField(fd, "SecondsBins", stats.secondsBins);
  lf::AddField(fd, "SecondsClassify", stats.secondsClassify);
  lf::AddField(fd, "SecondsEmit", stats.secondsEmit);

  if (stats.count == 0 &&
      options.pieces == 1) // a piece may hold no particle; the whole output should
  {
    vtkWarningMacro(<< "no particle fits: the object is thinner than the lattice needs (nearest-"
                       "neighbour distance 2r = "
                    << 2.0 * options.radius << " plus a clearance of " << options.surfaceClearance
                    << " r on each side); the output is empty. Use a smaller Radius or "
                       "SurfaceClearance.");
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkVolumeGridSampler::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Lattice: " << this->GetLatticeAsString() << "\n";
  os << indent << "LatticeOrigin: " << this->GetLatticeOriginAsString() << "\n";
  os << indent << "ComputeSignedDistance: " << (this->ComputeSignedDistance ? "On" : "Off") << "\n";
}
