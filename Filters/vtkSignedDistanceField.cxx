#include "vtkSignedDistanceField.h"

#include "sdf/SignedDistanceField.h"
#include "support/Memory.h"
#include "support/Parallel.h"
#include "support/Validation.h"
#include "vtkLeavenFieldCache.h"
#include "vtkLeavenMeshConversion.h"

#include "vtkAlgorithmOutput.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace
{

/// The image: cubic cells of side `spacing` in the prepared frame, `cells`
/// of them per axis, starting at `origin`.
struct ImageGrid
{
  leaven::Vec3 origin = leaven::Vec3::Zero();
  double spacing = 1.0;
  int cells[3] = { 1, 1, 1 };

  void Extent(int extent[6]) const
  {
    for (int a = 0; a < 3; ++a)
    {
      extent[2 * a] = 0;
      extent[2 * a + 1] = this->cells[a];
    }
  }
};

/// The image over \p meshBounds (prepared frame) grown by padding times its
/// longest side, as the field's padded box is: Resolution cubes along the
/// longest side, enough cubes on the others to cover it, centred.
ImageGrid MakeGrid(const leaven::Box3& meshBounds, double padding, int resolution)
{
  const leaven::Vec3 pad = leaven::Vec3::Constant(padding * meshBounds.sizes().maxCoeff());
  const leaven::Box3 box(meshBounds.min() - pad, meshBounds.max() + pad);
  const leaven::Vec3 sizes = box.sizes();
  ImageGrid grid;
  grid.spacing = sizes.maxCoeff() / resolution;
  if (!(grid.spacing > 0.0) || !std::isfinite(grid.spacing))
  {
    grid.spacing = 1.0; // a point-like box (the core refuses those before sampling)
  }
  leaven::Vec3 extent;
  for (int a = 0; a < 3; ++a)
  {
    const double cells = std::ceil(sizes[a] / grid.spacing - 1e-9);
    grid.cells[a] = std::max(1, static_cast<int>(std::min<double>(cells, resolution)));
    extent[a] = grid.cells[a] * grid.spacing;
  }
  grid.origin = box.center() - 0.5 * extent;
  return grid;
}

const char* SignMethodName(leaven::SignMethod method)
{
  return method == leaven::SignMethod::WindingNumber ? "WindingNumber" : "PseudoNormal";
}

} // namespace

vtkStandardNewMacro(vtkSignedDistanceField);

//------------------------------------------------------------------------------
vtkSignedDistanceField::vtkSignedDistanceField()
  : Cache(new leaven::filters::FieldCache)
{
  const leaven::SdfOptions defaults;
  this->Resolution = 64;
  this->Tolerance = defaults.tolerance;
  this->MaximumDepth = defaults.maximumDepth;
  this->MaximumDegree = defaults.maximumDegree;
  this->Padding = defaults.padding;
  this->Invert = false;
  this->NumberOfThreads = defaults.threads;
}

//------------------------------------------------------------------------------
vtkSignedDistanceField::~vtkSignedDistanceField() = default;

//------------------------------------------------------------------------------
vtkImageData* vtkSignedDistanceField::GetOutput()
{
  return this->GetOutput(0);
}

vtkImageData* vtkSignedDistanceField::GetOutput(int port)
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(port));
}

//------------------------------------------------------------------------------
vtkIdType vtkSignedDistanceField::GetFieldBuildCount()
{
  return static_cast<vtkIdType>(this->Cache->GetBuildCount());
}

vtkIdType vtkSignedDistanceField::GetProcessFieldBuildCount()
{
  return static_cast<vtkIdType>(leaven::SignedDistanceField::buildCount());
}

//------------------------------------------------------------------------------
leaven::SdfOptions vtkSignedDistanceField::MakeOptions()
{
  leaven::SdfOptions options;
  options.tolerance = this->Tolerance;
  options.maximumDepth = this->MaximumDepth;
  options.maximumDegree = this->MaximumDegree;
  options.padding = this->Padding;
  options.threads = this->NumberOfThreads;
  options.memoryLimit = leaven::filters::MakeMemoryLimit(this);
  return options;
}

//------------------------------------------------------------------------------
int vtkSignedDistanceField::FillOutputPortInformation(int vtkNotUsed(port), vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
void vtkSignedDistanceField::RequestedSubExtent(
  vtkInformation* outInfo, const int wholeExtent[6], int subExtent[6])
{
  std::copy(wholeExtent, wholeExtent + 6, subExtent);
  if (!outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
  {
    return;
  }
  int requested[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), requested);
  for (int a = 0; a < 3; ++a)
  {
    subExtent[2 * a] = std::max(requested[2 * a], wholeExtent[2 * a]);
    subExtent[2 * a + 1] = std::min(requested[2 * a + 1], wholeExtent[2 * a + 1]);
  }
}

//------------------------------------------------------------------------------
vtkDataSet* vtkSignedDistanceField::GetInputForExtent(vtkInformationVector** inputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  if (input && input->GetNumberOfPoints() > 0)
  {
    return input;
  }
  // On a fresh pipeline the input has not executed yet, but the image's whole
  // extent depends on the mesh's bounds: bring the input up to date now (the
  // whole mesh, as RequestUpdateExtent() asks for it anyway), so that
  // downstream slices and contours see the true extent before the first
  // update. The later data pass finds the input current and does not run it
  // again.
  vtkAlgorithmOutput* connection =
    this->GetNumberOfInputConnections(0) > 0 ? this->GetInputConnection(0, 0) : nullptr;
  vtkAlgorithm* producer = connection ? connection->GetProducer() : nullptr;
  if (!producer)
  {
    return input;
  }
  const int port = connection->GetIndex();
  vtkInformation* info = producer->GetOutputInformation(port);
  info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  producer->Update(port);
  return vtkDataSet::GetData(inputVector[0], 0);
}

//------------------------------------------------------------------------------
int vtkSignedDistanceField::RequestInformation(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  namespace lf = leaven::filters;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);

  // The mesh is not read yet: take its bounds from the cached field (exact
  // while the input has not changed) or from the input's current bounds.
  // RequestData() corrects the extent if the mesh turns out to differ.
  leaven::Box3 bounds;
  if (this->Cache->Current().field)
  {
    bounds = this->Cache->Current().bounds;
  }
  else if (vtkDataSet* input = this->GetInputForExtent(inputVector))
  {
    if (input->GetNumberOfPoints() > 0)
    {
      double b[6];
      input->GetBounds(b);
      bounds = leaven::Box3(leaven::Vec3(b[0], b[2], b[4]), leaven::Vec3(b[1], b[3], b[5]));
    }
  }

  ImageGrid grid;
  leaven::AxisAlignedMap toPrepared;
  bool known = false;
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  if (!bounds.isEmpty() && this->MayProduceImage(input))
  {
    try
    {
      toPrepared = leaven::preparationMap(bounds, lf::MakePreparationOptions(this));
      const leaven::Box3 prepared(toPrepared.apply(bounds.min()), toPrepared.apply(bounds.max()));
      grid = MakeGrid(prepared, this->Padding, this->Resolution);
      const double points = (grid.cells[0] + 1.0) * (grid.cells[1] + 1.0) * (grid.cells[2] + 1.0);
      known = 4.0 * sizeof(double) * points <=
              static_cast<double>(leaven::resolveMemoryLimit(lf::MakeMemoryLimit(this)));
    }
    catch (const leaven::Error&)
    {
      // A bad Scale or a flat input: RequestData() reports it.
    }
  }

  // Unknown, or sure to fail or to be empty: an empty extent. Consumers keep
  // the extent announced here as the one they ask for; a non-empty one that
  // the output then does not fill would have the executive run the filter
  // again on every update (twice per Fetch in ParaView).
  int extent[6] = { 0, -1, 0, -1, 0, -1 };
  if (known)
  {
    grid.Extent(extent);
  }
  double origin[3], spacing[3];
  const bool inputUnits = this->OutputFrame == INPUT_UNITS;
  const leaven::Vec3 o = inputUnits ? toPrepared.invert(grid.origin) : grid.origin;
  for (int a = 0; a < 3; ++a)
  {
    origin[a] = o[a];
    spacing[a] = inputUnits ? grid.spacing / toPrepared.scale[a] : grid.spacing;
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  // Pieces are blocks of the image (vtkExtentTranslator), each sampled alone.
  outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_DOUBLE, 1);
  return 1;
}

//------------------------------------------------------------------------------
bool vtkSignedDistanceField::MayProduceImage(vtkDataSet* input)
{
  namespace lf = leaven::filters;
  if (!input)
  {
    return false;
  }
  if (auto* polyData = vtkPolyData::SafeDownCast(input))
  {
    if (polyData->GetNumberOfPolys() + polyData->GetNumberOfStrips() == 0)
    {
      return false; // no triangle: an empty output
    }
  }
  try
  {
    const leaven::SdfOptions options = this->MakeOptions();
    leaven::validateOptions(options);
    leaven::requireInRange("Resolution", this->Resolution, 1, 1000000);
    return !this->Cache->Fails(input, lf::MakePreparationOptions(this), options);
  }
  catch (const leaven::Error&)
  {
    return false; // RequestData() reports it
  }
}

//------------------------------------------------------------------------------
int vtkSignedDistanceField::RequestData(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  namespace lf = leaven::filters;
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!output)
  {
    vtkErrorMacro(<< "no output image");
    return 0;
  }
  // An empty or failed output is announced as an empty extent, so that the
  // executive does not run the filter again on every update to fill the
  // extent it was promised (RequestInformation() announces again when an
  // input or property changes).
  auto announceEmpty = [&]()
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
    outInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), empty, 6);
  };
  bool noTriangle = false;
  const int status = lf::RunReportingErrors(this, output,
    [&]() -> int
    {
      const leaven::SdfOptions options = this->MakeOptions();
      lf::ReportWarnings(this, leaven::validateOptions(options));
      leaven::requireInRange("Resolution", this->Resolution, 1, 1000000);
      const leaven::PreparationOptions preparation = lf::MakePreparationOptions(this);
      const leaven::Progress progress = lf::MakeProgress(this);
      // Progress: a build takes the first 80 %, sampling the rest.
      const double sampleFrom = this->Cache->Holds(input, preparation, options) ? 0.0 : 0.8;
      const lf::CachedField& entry =
        this->Cache->Get(input, this, preparation, options, progress.sub(0.0, sampleFrom));
      if (!entry.field)
      {
        vtkWarningMacro(<< "the input has no triangle; the output is empty");
        noTriangle = true;
        return 1;
      }
      const leaven::SignedDistanceField& field = *entry.field;
      const leaven::AxisAlignedMap& toPrepared = entry.toPrepared;
      const ImageGrid grid = MakeGrid(field.meshBounds(), options.padding, this->Resolution);
      if (field.stats().budgetReached && entry.rebuilt)
      {
        vtkWarningMacro(<< "the field stopped refining at its budget (MemoryLimit, or "
                        << field.stats().coefficients << " coefficients) before reaching Tolerance "
                        << leaven::formatNumber(options.tolerance) << " everywhere ("
                        << field.stats().leavesAboveTarget
                        << " leaves above it); raise MemoryLimit or Tolerance");
      }

      // Geometry in the output frame; the pipeline's extent if it was announced otherwise.
      const bool inputUnits = this->OutputFrame == INPUT_UNITS;
      int extent[6];
      grid.Extent(extent);
      const leaven::Vec3 origin = inputUnits ? toPrepared.invert(grid.origin) : grid.origin;
      const leaven::Vec3 spacing =
        inputUnits
          ? leaven::Vec3(leaven::Vec3::Constant(grid.spacing).cwiseQuotient(toPrepared.scale))
          : leaven::Vec3::Constant(grid.spacing);
      output->SetOrigin(origin.x(), origin.y(), origin.z());
      output->SetSpacing(spacing.x(), spacing.y(), spacing.z());
      vtkInformation* outInfo = outputVector->GetInformationObject(0);
      int announced[6] = { 0, -1, 0, -1, 0, -1 };
      outInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), announced);
      if (!std::equal(extent, extent + 6, announced))
      {
        outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
        outInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent, 6);
      }
      // Only the requested part: in a parallel pipeline each process samples its
      // own block of the image (the executive splits the whole extent into one
      // block per piece); the field itself covers the whole mesh everywhere.
      int piece[6];
      RequestedSubExtent(outInfo, extent, piece);
      output->SetExtent(piece);
      if (piece[0] > piece[1] || piece[2] > piece[3] || piece[4] > piece[5])
      {
        return 1; // an empty piece (more pieces than image slabs)
      }

      // Values in the output frame's unit when it has one, and the gradient as
      // the derivative of the written values along the image's axes.
      const double unit = inputUnits && toPrepared.isUniform() ? 1.0 / toPrepared.scale.x() : 1.0;
      const double factor = (this->Invert ? -1.0 : 1.0) * unit;
      const leaven::Vec3 chain = inputUnits ? toPrepared.scale : leaven::Vec3::Ones();

      const vtkIdType nx = piece[1] - piece[0] + 1;
      const vtkIdType ny = piece[3] - piece[2] + 1;
      const vtkIdType nz = piece[5] - piece[4] + 1;
      const vtkIdType count = nx * ny * nz; // < 10^18: Resolution <= 10^6
      // SignedDistance and Gradient, four doubles a point: the whole image (all
      // pieces together) must fit MemoryLimit, checked before allocating.
      const double wholePoints = (extent[1] + 1.0) * (extent[3] + 1.0) * (extent[5] + 1.0);
      leaven::checkMemory("Resolution " + std::to_string(this->Resolution) + " gives an image of " +
                            std::to_string(extent[1] + 1) + " x " + std::to_string(extent[3] + 1) +
                            " x " + std::to_string(extent[5] + 1) + " = " +
                            leaven::formatNumber(wholePoints) + " points, which",
        4.0 * sizeof(double) * wholePoints, options.memoryLimit);
      vtkNew<vtkDoubleArray> distance;
      distance->SetName("SignedDistance");
      double* d = lf::AllocateArray(distance.Get(), count, 1, "the image's SignedDistance");
      vtkNew<vtkDoubleArray> gradient;
      gradient->SetName("Gradient");
      double* g = lf::AllocateArray(gradient.Get(), count, 3, "the image's Gradient");

      const auto start = std::chrono::steady_clock::now();
      leaven::GridPoints points;
      points.origin = grid.origin;
      points.spacing = grid.spacing;
      points.first = { piece[0], piece[2], piece[4] };
      points.count = { nx, ny, nz };
      leaven::withThreads(options.threads,
        [&] {
          leaven::sampleOnGrid(field, points, factor, chain, d, g, progress.sub(sampleFrom, 1.0));
        });
      const double secondsSampling =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      output->GetPointData()->SetScalars(distance);
      output->GetPointData()->SetVectors(gradient);

      vtkFieldData* fd = output->GetFieldData();
      lf::RecordPreparation(fd, this, toPrepared, entry.input);
      lf::AddField(fd, "Resolution", static_cast<long long>(this->Resolution));
      lf::AddField(fd, "Tolerance", options.tolerance);
      lf::AddField(fd, "MaximumDepth", static_cast<long long>(options.maximumDepth));
      lf::AddField(fd, "MaximumDegree", static_cast<long long>(options.maximumDegree));
      lf::AddField(fd, "Padding", options.padding);
      lf::AddField(fd, "Invert", static_cast<long long>(this->Invert ? 1 : 0));
      lf::AddField(fd, "NumberOfThreads", static_cast<long long>(options.threads));
      lf::AddField(
        fd, "ThreadsUsed", static_cast<long long>(leaven::effectiveThreadCount(options.threads)));
      lf::AddField(fd, "PreparedSpacing", grid.spacing);
      lf::AddField(fd, "DistanceUnit",
        std::string(inputUnits && toPrepared.isUniform() ? "InputUnits" : "Prepared"));

      const leaven::SdfStats& stats = field.stats();
      std::vector<long long> histogram(stats.degreeHistogram.begin(), stats.degreeHistogram.end());
      lf::AddField(fd, "SdfLeaves", static_cast<long long>(stats.leaves));
      lf::AddFieldValues(fd, "SdfDegreeHistogram", histogram);
      lf::AddField(fd, "SdfCoefficients", static_cast<long long>(stats.coefficients));
      lf::AddField(fd, "SdfBytes", static_cast<long long>(stats.bytes));
      lf::AddField(fd, "SdfDepthReached", static_cast<long long>(stats.depthReached));
      lf::AddField(fd, "SdfBuildSeconds", stats.buildSeconds);
      lf::AddField(fd, "SdfSignMethod", std::string(SignMethodName(stats.sign)));
      lf::AddField(fd, "SdfSuspectTriangles", static_cast<long long>(stats.suspectTriangles));
      lf::AddField(fd, "SdfDistanceQueries", static_cast<long long>(stats.distanceQueries));
      lf::AddField(fd, "SdfWindingQueries", static_cast<long long>(stats.windingQueries));
      lf::AddField(fd, "SdfLeavesAboveTarget", static_cast<long long>(stats.leavesAboveTarget));
      lf::AddField(fd, "SdfBudgetReached", static_cast<long long>(stats.budgetReached ? 1 : 0));
      lf::AddField(fd, "SdfUnboundedLeaves", static_cast<long long>(stats.unboundedLeaves));
      lf::AddField(fd, "SdfMaximumErrorBound", stats.maximumFiniteBound);
      lf::AddField(fd, "SdfDomainMinimum", field.domain().min());
      lf::AddField(fd, "SdfDomainMaximum", field.domain().max());
      lf::AddField(fd, "SdfRebuilt", static_cast<long long>(entry.rebuilt ? 1 : 0));
      lf::AddField(fd, "SdfBuilds", static_cast<long long>(this->Cache->GetBuildCount()));
      lf::AddField(fd, "SecondsSampling", secondsSampling);
      return 1;
    });
  if (status == 0 || noTriangle)
  {
    announceEmpty();
  }
  return status;
}

//------------------------------------------------------------------------------
void vtkSignedDistanceField::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Resolution: " << this->Resolution << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "MaximumDepth: " << this->MaximumDepth << "\n";
  os << indent << "MaximumDegree: " << this->MaximumDegree << "\n";
  os << indent << "Padding: " << this->Padding << "\n";
  os << indent << "Invert: " << (this->Invert ? "On" : "Off") << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "FieldBuildCount: " << this->Cache->GetBuildCount() << "\n";
}
