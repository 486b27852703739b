#include "vtkLeavenVolumeAlgorithm.h"

#include "domain/VolumeDomain.h"
#include "sdf/SignedDistanceField.h"
#include "support/Parallel.h"
#include "vtkLeavenFieldCache.h"
#include "vtkLeavenMeshConversion.h"

#include "vtkAlgorithmOutput.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <list>
#include <memory>
#include <vector>

/// The fields: one cache for the mesh, one per obstacle data object (matched
/// by object, so removing or reordering obstacles keeps the others' fields).
struct vtkLeavenVolumeAlgorithm::Caches
{
  struct Obstacle
  {
    const void* object = nullptr;
    leaven::filters::FieldCache cache;
  };
  leaven::filters::FieldCache mesh;
  std::list<Obstacle> obstacles; // stable addresses
};

//------------------------------------------------------------------------------
vtkLeavenVolumeAlgorithm::vtkLeavenVolumeAlgorithm()
  : FieldCaches(new Caches)
{
  this->SetNumberOfInputPorts(2);
  const leaven::VolumeDomainOptions domain;
  this->Radius =
    0.0; // automatic (leaven::resolveLength); the core's field-based API takes an explicit r
  this->SurfaceClearance = domain.surfaceClearance;
  this->Invert = domain.invert;
  this->BoxPadding = domain.boxPadding;
  const leaven::SdfOptions sdf;
  this->SdfTolerance = sdf.tolerance;
  this->SdfMaximumDepth = sdf.maximumDepth;
  this->SdfMaximumDegree = sdf.maximumDegree;
}

//------------------------------------------------------------------------------
vtkLeavenVolumeAlgorithm::~vtkLeavenVolumeAlgorithm() = default;

//------------------------------------------------------------------------------
void vtkLeavenVolumeAlgorithm::AddObstacleConnection(vtkAlgorithmOutput* output)
{
  this->AddInputConnection(1, output);
}

//------------------------------------------------------------------------------
void vtkLeavenVolumeAlgorithm::AddObstacleData(vtkDataObject* data)
{
  this->AddInputDataInternal(1, data);
}

//------------------------------------------------------------------------------
void vtkLeavenVolumeAlgorithm::RemoveAllObstacles()
{
  this->RemoveAllInputConnections(1);
}

//------------------------------------------------------------------------------
int vtkLeavenVolumeAlgorithm::GetNumberOfObstacles()
{
  return this->GetNumberOfInputConnections(1);
}

//------------------------------------------------------------------------------
vtkIdType vtkLeavenVolumeAlgorithm::GetProcessSdfBuildCount()
{
  return static_cast<vtkIdType>(leaven::SignedDistanceField::buildCount());
}

//------------------------------------------------------------------------------
int vtkLeavenVolumeAlgorithm::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
    return 1;
  }
  return this->Superclass::FillInputPortInformation(port, info);
}

//------------------------------------------------------------------------------
leaven::SdfOptions vtkLeavenVolumeAlgorithm::MakeSdfOptions()
{
  leaven::SdfOptions options;
  options.tolerance = this->SdfTolerance;
  options.maximumDepth = this->SdfMaximumDepth;
  options.maximumDegree = this->SdfMaximumDegree;
  options.threads = this->NumberOfThreads;
  options.memoryLimit = leaven::filters::MakeMemoryLimit(this);
  return options;
}

//------------------------------------------------------------------------------
int vtkLeavenVolumeAlgorithm::RequestData(vtkInformation* vtkNotUsed(request),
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
  if (!input)
  {
    vtkErrorMacro(<< "no input dataset");
    return 0;
  }
  int piece = 0, pieces = 1;
  RequestedPiece(outputVector, piece, pieces);
  if (piece != 0 && !this->SamplesInPieces())
  {
    return 1; // piece 0 samples the whole mesh; this one stays empty
  }

  return lf::RunReportingErrors(this, output,
    [&]() -> int
    {
      Caches& caches = *this->FieldCaches;
      const leaven::SdfOptions sdfOptions = this->MakeSdfOptions();
      {
        // Every option first, before any input is read: errors name the property.
        std::vector<std::string> warnings = this->ValidateOptions();
        for (const std::string& w : leaven::validateOptions(sdfOptions, "Sdf"))
        {
          if (std::find(warnings.begin(), warnings.end(), w) == warnings.end())
          {
            warnings.push_back(w);
          }
        }
        lf::ReportWarnings(this, warnings);
      }
      const leaven::PreparationOptions preparation = lf::MakePreparationOptions(this);
      const leaven::Progress progress = lf::MakeProgress(this);

      // Progress: fields that may be built take the first part, sampling the rest.
      const int numberOfObstacles = inputVector[1]->GetNumberOfInformationObjects();
      const bool buildMesh = !caches.mesh.Holds(input, preparation, sdfOptions);
      const double meshTo = buildMesh ? 0.5 : 0.0;
      const double sampleFrom = buildMesh ? 0.6 : (numberOfObstacles > 0 ? 0.1 : 0.0);

      const lf::CachedField& mesh =
        caches.mesh.Get(input, this, preparation, sdfOptions, progress.sub(0.0, meshTo));
      if (!mesh.field)
      {
        vtkWarningMacro(<< "the input has no triangle; the output is empty");
        return 1;
      }
      lf::VolumeFields fields;
      fields.mesh = &mesh;
      if (this->SamplesInPieces())
      {
        fields.piece = piece;
        fields.pieces = pieces;
      }
      fields.rebuilt = mesh.rebuilt;
      if (mesh.rebuilt)
      {
        ++this->SdfBuilds;
        fields.secondsSdf += mesh.seconds;
      }

      // Obstacles, mapped into the mesh's prepared frame, each with its own cache.
      std::vector<const Caches::Obstacle*> used;
      for (int i = 0; i < numberOfObstacles; ++i)
      {
        vtkDataSet* data = vtkDataSet::GetData(inputVector[1], i);
        if (!data)
        {
          continue;
        }
        auto it = caches.obstacles.begin();
        while (it != caches.obstacles.end() && it->object != data)
        {
          ++it;
        }
        if (it == caches.obstacles.end())
        {
          it = caches.obstacles.emplace(caches.obstacles.end());
          it->object = data;
        }
        used.push_back(&*it);
        const double from = meshTo + (sampleFrom - meshTo) * i / numberOfObstacles;
        const double to = meshTo + (sampleFrom - meshTo) * (i + 1) / numberOfObstacles;
        // Its errors and warnings say which obstacle they are about.
        const std::string role = "Obstacles input " + std::to_string(i);
        const lf::CachedField* found = nullptr;
        lf::RunWithContext(role,
          [&]
          {
            found = &it->cache.GetMapped(
              data, this, mesh.toPrepared, sdfOptions, progress.sub(from, to), role);
          });
        const lf::CachedField& obstacle = *found;
        if (obstacle.rebuilt)
        {
          ++this->SdfBuilds;
          fields.rebuilt = true;
          fields.secondsSdf += obstacle.seconds;
        }
        if (!obstacle.field)
        {
          vtkWarningMacro(<< "Obstacles input " << i << " has no triangle; it is ignored");
          continue;
        }
        fields.obstacles.push_back(obstacle.field);
      }
      // Forget the fields of obstacles no longer connected.
      caches.obstacles.remove_if([&used](const Caches::Obstacle& o)
        { return std::find(used.begin(), used.end(), &o) == used.end(); });

      return this->Sample(fields, output, progress.sub(sampleFrom, 1.0));
    });
}

//------------------------------------------------------------------------------
double vtkLeavenVolumeAlgorithm::CheckedRadius() const
{
  const leaven::Box3 unit(leaven::Vec3::Zero(), leaven::Vec3::Ones());
  return this->Radius == 0.0 ? 1.0 : leaven::resolveLength(this->Radius, unit, "Radius");
}

//------------------------------------------------------------------------------
double vtkLeavenVolumeAlgorithm::ResolveRadius(const leaven::filters::VolumeFields& fields) const
{
  const leaven::filters::CachedField& mesh = *fields.mesh;
  return leaven::resolveLength(
    this->Radius, leaven::mapBox(mesh.bounds, mesh.toPrepared), "Radius");
}

//------------------------------------------------------------------------------
void vtkLeavenVolumeAlgorithm::AddFieldOptionFields(
  vtkFieldData* fd, const leaven::filters::VolumeFields& fields)
{
  namespace lf = leaven::filters;
  lf::AddField(fd, "SurfaceClearance", this->SurfaceClearance);
  lf::AddField(fd, "Invert", static_cast<long long>(this->Invert ? 1 : 0));
  lf::AddField(fd, "BoxPadding", this->BoxPadding);
  lf::AddField(fd, "SdfTolerance", this->SdfTolerance);
  lf::AddField(fd, "SdfMaximumDepth", static_cast<long long>(this->SdfMaximumDepth));
  lf::AddField(fd, "SdfMaximumDegree", static_cast<long long>(this->SdfMaximumDegree));
  lf::AddField(fd, "MaximumParticles", static_cast<long long>(this->MaximumParticles));
  lf::AddField(fd, "NumberOfThreads", static_cast<long long>(this->NumberOfThreads));
  lf::AddField(
    fd, "ThreadsUsed", static_cast<long long>(leaven::effectiveThreadCount(this->NumberOfThreads)));
  lf::AddField(fd, "Obstacles", static_cast<long long>(fields.obstacles.size()));
}

//------------------------------------------------------------------------------
void vtkLeavenVolumeAlgorithm::AddFieldResultFields(
  vtkFieldData* fd, const leaven::filters::VolumeFields& fields)
{
  namespace lf = leaven::filters;
  const leaven::SignedDistanceField& field = *fields.mesh->field;
  lf::AddField(fd, "SdfRebuilt", static_cast<long long>(fields.rebuilt ? 1 : 0));
  lf::AddField(fd, "SdfBuilds", static_cast<long long>(this->SdfBuilds));
  lf::AddField(fd, "SdfLeaves", static_cast<long long>(field.stats().leaves));
  lf::AddField(fd, "SdfCoefficients", static_cast<long long>(field.stats().coefficients));
  lf::AddField(fd, "SecondsSdf", fields.secondsSdf);
}

//------------------------------------------------------------------------------
void vtkLeavenVolumeAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Radius: " << this->Radius << "\n";
  os << indent << "SurfaceClearance: " << this->SurfaceClearance << "\n";
  os << indent << "Invert: " << (this->Invert ? "On" : "Off") << "\n";
  os << indent << "BoxPadding: " << this->BoxPadding << "\n";
  os << indent << "SdfTolerance: " << this->SdfTolerance << "\n";
  os << indent << "SdfMaximumDepth: " << this->SdfMaximumDepth << "\n";
  os << indent << "SdfMaximumDegree: " << this->SdfMaximumDegree << "\n";
  os << indent << "MaximumParticles: " << this->MaximumParticles << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Obstacles: " << this->GetNumberOfInputConnections(1) << "\n";
  os << indent << "SdfBuilds: " << this->SdfBuilds << "\n";
}
