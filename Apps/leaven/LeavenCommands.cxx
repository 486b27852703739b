// The subcommands of `leaven`: one FilterCommand per Leaven filter. Each
// option is bound to the filter's getter and setter (LeavenCommand.h), so its
// default and its accepted range are the filter's own.

#include "LeavenCommands.h"

#include "LeavenCommand.h"

#include "vtkAlgorithmOutput.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkLeavenVolumeAlgorithm.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSamplingQuality.h"
#include "vtkSignedDistanceField.h"
#include "vtkSurfaceSampler.h"
#include "vtkVolumeBlueNoiseSampler.h"
#include "vtkVolumeGridSampler.h"

namespace leaven
{
namespace cli
{
namespace
{

/// The help's words for a length property (0 = automatic: leaven::resolveLength).
const char* const LengthUnits =
  "in the input's units (with --normalize: a fraction of the normalised box's longest side); "
  "0: automatic, 0.02 times the longest side of the prepared mesh's bounding box";

/// The first value of point array \p name, or NaN.
double FirstPointValue(vtkDataObject* output, const char* name)
{
  auto* data = vtkDataSet::SafeDownCast(output);
  vtkDataArray* array = data ? data->GetPointData()->GetArray(name) : nullptr;
  return array && array->GetNumberOfTuples() > 0 ? array->GetComponent(0, 0)
                                                 : std::numeric_limits<double>::quiet_NaN();
}

/// "N <what>, spacing S (unit)": the spacing from the Spacing array, or
/// \p radiusFactor times the Radius array for outputs made before it existed.
std::string DescribeParticles(vtkDataObject* output, const char* what, double radiusFactor)
{
  auto* data = vtkDataSet::SafeDownCast(output);
  const long long count = data ? data->GetNumberOfPoints() : 0;
  std::string text = FormatCount(count) + " " + what;
  double spacing = FirstPointValue(output, "Spacing");
  if (spacing != spacing)
  {
    spacing = radiusFactor * FirstPointValue(output, "Radius");
  }
  if (spacing == spacing)
  {
    char number[32];
    std::snprintf(number, sizeof(number), "%.6g", spacing);
    text += std::string(", spacing ") + number + " (" + Command::LengthUnitOf(output) + ")";
  }
  return text;
}

//------------------------------------------------------------------------------
class SurfaceCommand : public FilterCommand<vtkSurfaceSampler>
{
public:
  SurfaceCommand()
    : FilterCommand("surface",
        "Poisson-disk samples on the surface: no two closer than d, and (with --fill) every "
        "surface point within d of one",
        OutputKind::Particles)
  {
  }

protected:
  void BindOptions(Options<Filter>& o) override
  {
    o.Number("-d,--min-distance", &Filter::GetMinimumDistance, &Filter::SetMinimumDistance,
      "LENGTH",
      std::string("minimum distance d between samples, ") + LengthUnits +
        "; also the particle radius written out");
    o.Choice("--norm", &Filter::GetDistanceNorm, &Filter::SetDistanceNorm,
      { { "euclidean", Filter::EUCLIDEAN }, { "geodesic", Filter::GEODESIC } },
      "how the distance between two samples is measured: straight line, or Bowers et al.'s "
      "geodesic approximation from the two face normals");
    o.Flag("--fill", &Filter::GetFillGaps, &Filter::SetFillGaps,
      "after the trials, fill every gap so that the sampling is maximal");
    o.Number("--density", &Filter::GetDensity, &Filter::SetDensity, "FACTOR",
      "candidate density rho_S: rho_S * area / (pi d^2) candidates are drawn");
    o.Number(
      "--trials", &Filter::GetTrials, &Filter::SetTrials, "N", "candidates tried per grid cell");
    o.Number("--seed", &Filter::GetSeed, &Filter::SetSeed, "N",
      "random seed: the same seed gives the same samples, whatever the number of threads");
    o.Number("-j,--threads", &Filter::GetNumberOfThreads, &Filter::SetNumberOfThreads, "N",
      "threads to use; 0: all available");
    o.Number("--rest-density", &Filter::GetRestDensity, &Filter::SetRestDensity, "DENSITY",
      "rest density rho_0, in mass per volume of the output's length unit; 0: none. With it, "
      "each particle gets a Mass array, rho_0 times its Volume");
  }

  std::string Describe(vtkDataObject* output) override
  {
    return DescribeParticles(output, "samples", 1.0);
  }
};

//------------------------------------------------------------------------------
/// What the grid and blue-noise samplers share (vtkLeavenVolumeAlgorithm).
template<class F>
class VolumeCommand : public FilterCommand<F>
{
protected:
  using FilterCommand<F>::FilterCommand;
  using V = vtkLeavenVolumeAlgorithm;

  void BindVolumeOptions(Options<F>& o)
  {
    o.Number("-r,--radius", &V::GetRadius, &V::SetRadius, "LENGTH",
      std::string("particle radius r, ") + LengthUnits + "; no two centres closer than 2r");
    o.Number("--clearance", &V::GetSurfaceClearance, &V::SetSurfaceClearance, "FACTOR",
      "minimum distance of a centre from the surface and the obstacles, in units of r "
      "(1: no sphere pokes through; 0: centres inside)");
    o.Flag("--invert", &V::GetInvert, &V::SetInvert,
      "fill the space between the mesh and its bounding box (grown by --box-padding) instead "
      "of the inside");
    o.Number("--box-padding", &V::GetBoxPadding, &V::SetBoxPadding, "FACTOR",
      "with --invert: growth of the bounding box on each side, in units of r");
    auto obstacles = std::make_shared<std::vector<std::string>>();
    o.GetApp()
      .add_option("--obstacle", *obstacles,
        "a closed mesh no particle may enter or come closer to than --clearance * r, in the "
        "input's coordinates; repeatable")
      ->type_name("MESH")
      ->take_all();
    this->Obstacles = obstacles;
    o.Number("--sdf-tolerance", &V::GetSdfTolerance, &V::SetSdfTolerance, "FRACTION",
      "target error of the signed distance field, relative to the bounding-box diagonal; "
      "changes the speed, not the particles");
    o.Number("--sdf-max-depth", &V::GetSdfMaximumDepth, &V::SetSdfMaximumDepth, "N",
      "octree depth limit of the signed distance field");
    o.Number("--sdf-max-degree", &V::GetSdfMaximumDegree, &V::SetSdfMaximumDegree, "N",
      "polynomial degree limit per octree leaf");
    o.Number("--max-particles", &V::GetMaximumParticles, &V::SetMaximumParticles, "N",
      "refuse to make more particles than this (an error)");
    o.Number("-j,--threads", &V::GetNumberOfThreads, &V::SetNumberOfThreads, "N",
      "threads to use; 0: all available (the particles do not depend on it)");
  }

  void ConnectInputs(vtkAlgorithmOutput* mesh) override
  {
    FilterCommand<F>::ConnectInputs(mesh);
    F* filter = this->GetTypedFilter();
    filter->RemoveAllObstacles();
    this->ObstacleReaders.clear();
    for (const std::string& path : *this->Obstacles)
    {
      this->ObstacleReaders.push_back(Command::ReadMesh(path));
      filter->AddObstacleConnection(this->ObstacleReaders.back()->GetOutputPort());
    }
  }

  std::string Describe(vtkDataObject* output) override
  {
    return DescribeParticles(output, "particles", 2.0);
  }

private:
  std::shared_ptr<std::vector<std::string>> Obstacles;
  std::vector<vtkSmartPointer<vtkAlgorithm>> ObstacleReaders;
};

//------------------------------------------------------------------------------
class GridCommand : public VolumeCommand<vtkVolumeGridSampler>
{
public:
  GridCommand()
    : VolumeCommand("grid",
        "particles on a lattice inside a closed mesh (nearest-neighbour distance 2r), kept "
        "exactly where their clearance passes",
        OutputKind::Particles)
  {
  }

protected:
  void BindOptions(Options<Filter>& o) override
  {
    this->BindVolumeOptions(o);
    o.Choice("--lattice", &Filter::GetLattice, &Filter::SetLattice,
      { { "sc", Filter::SIMPLE_CUBIC }, { "bcc", Filter::BODY_CENTERED_CUBIC },
        { "fcc", Filter::FACE_CENTERED_CUBIC }, { "hcp", Filter::HEXAGONAL_CLOSE_PACKED } },
      "simple cubic (spacing 2r), body-centred cubic, face-centred cubic or hexagonal close "
      "packed (the last two the densest)");
    o.Choice("--lattice-origin", &Filter::GetLatticeOrigin, &Filter::SetLatticeOrigin,
      { { "box", Filter::BOUNDING_BOX }, { "world", Filter::WORLD } },
      "anchor the lattice at the sampling box's corner, or at the prepared frame's origin so "
      "that separately sampled objects share one lattice");
    o.Flag("--signed-distance", &Filter::GetComputeSignedDistance,
      &Filter::SetComputeSignedDistance,
      "also write each particle's exact signed distance to the surface (SignedDistance)");
    o.Number("--rest-density", &Filter::GetRestDensity, &Filter::SetRestDensity, "DENSITY",
      "rest density rho_0, in mass per volume of the output's length unit; 0: none. With it, "
      "each particle gets a Mass array, rho_0 times its Volume");
  }
};

//------------------------------------------------------------------------------
class BlueNoiseCommand : public VolumeCommand<vtkVolumeBlueNoiseSampler>
{
public:
  BlueNoiseCommand()
    : VolumeCommand("bluenoise",
        "blue-noise particles inside a closed mesh: dart throwing with minimum distance 2r, "
        "optionally maximal and SPH-relaxed",
        OutputKind::Particles)
  {
  }

protected:
  void BindOptions(Options<Filter>& o) override
  {
    this->BindVolumeOptions(o);
    o.Flag("--maximal", &Filter::GetMaximal, &Filter::SetMaximal,
      "after the trials, fill every gap: every point of the domain within 2r of a particle");
    o.Flag("--relax", &Filter::GetRelax, &Filter::SetRelax,
      "move the particles toward uniform SPH density (cubic spline, h = 2r), keeping the "
      "clearance and the 2r spacing, and fill the gaps again");
    o.Number("--relax-iterations", &Filter::GetRelaxIterations, &Filter::SetRelaxIterations, "N",
      "relaxation iterations");
    o.Flag("--density-statistics", &Filter::GetComputeDensityStatistics,
      &Filter::SetComputeDensityStatistics,
      "measure the interior's SPH density (mean, spread, rest volume and mass; always with "
      "--relax)");
    o.Number("--density", &Filter::GetDensity, &Filter::SetDensity, "FACTOR",
      "rho_V: candidates per cell of side 2r / sqrt(3)");
    o.Number("--trials", &Filter::GetTrials, &Filter::SetTrials, "N", "dart-throwing rounds");
    o.Number("--seed", &Filter::GetSeed, &Filter::SetSeed, "N",
      "random seed: the same seed gives the same particles, whatever the number of threads");
    o.Number("--rest-density", &Filter::GetRestDensity, &Filter::SetRestDensity, "DENSITY",
      "rest density rho_0, in mass per volume of the output's length unit; 0: none. With it, "
      "each particle gets a Mass array, rho_0 times its Volume");
  }
};

//------------------------------------------------------------------------------
class SdfCommand : public FilterCommand<vtkSignedDistanceField>
{
public:
  SdfCommand()
    : FilterCommand("sdf",
        "the hp-adaptive signed distance field of the mesh (negative inside), sampled with its "
        "gradient on an image",
        OutputKind::Image)
  {
  }

protected:
  void BindOptions(Options<Filter>& o) override
  {
    o.Number("--resolution", &Filter::GetResolution, &Filter::SetResolution, "N",
      "image cells along the longest side of the padded box (cubic cells)");
    o.Number("--tolerance,--sdf-tolerance", &Filter::GetTolerance, &Filter::SetTolerance,
      "FRACTION", "target error near the surface, relative to the bounding-box diagonal");
    o.Number("--max-depth,--sdf-max-depth", &Filter::GetMaximumDepth, &Filter::SetMaximumDepth, "N",
      "octree depth limit");
    o.Number("--max-degree,--sdf-max-degree", &Filter::GetMaximumDegree, &Filter::SetMaximumDegree,
      "N", "polynomial degree limit per octree leaf");
    o.Number("--padding", &Filter::GetPadding, &Filter::SetPadding, "FRACTION",
      "growth of the bounding box on each side, relative to its longest side: the region the "
      "field covers and the image shows");
    o.Flag("--invert", &Filter::GetInvert, &Filter::SetInvert,
      "flip the sign: the outside becomes negative");
    o.Number("-j,--threads", &Filter::GetNumberOfThreads, &Filter::SetNumberOfThreads, "N",
      "threads to use; 0: all available (the field does not depend on it)");
  }

  std::string Describe(vtkDataObject* output) override
  {
    auto* image = vtkImageData::SafeDownCast(output);
    if (!image)
    {
      return "no image";
    }
    int dims[3];
    image->GetDimensions(dims);
    double spacing[3];
    image->GetSpacing(spacing);
    char text[200];
    std::snprintf(text, sizeof(text), "%d x %d x %d image, spacing %.6g (%s)", dims[0], dims[1],
      dims[2], spacing[0], Command::LengthUnitOf(output).c_str());
    return text;
  }
};

//------------------------------------------------------------------------------
class QualityCommand : public FilterCommand<vtkSamplingQuality>
{
public:
  QualityCommand()
    : FilterCommand("quality",
        "measures a particle set (INPUT: a particle file), optionally against its mesh: spacing "
        "ratio, SPH density, signed distance and clearance per particle, and the largest gap",
        OutputKind::Particles)
  {
  }

protected:
  bool InputIsSurface() const override { return false; }

  void BindOptions(Options<Filter>& o) override
  {
    auto mesh = std::make_shared<std::string>();
    o.GetApp()
      .add_option("--mesh", *mesh,
        "the mesh the particles sample or fill, in the same coordinates: adds SignedDistance "
        "and Clearance, the fraction inside and gap probes on or in it")
      ->type_name("MESH");
    this->Mesh = mesh;
    o.Number("--spacing", &Filter::GetSpacing, &Filter::SetSpacing, "LENGTH",
      "the intended minimum distance; 0: the input's Spacing array");
    o.Number("--rest-density", &Filter::GetRestDensity, &Filter::SetRestDensity, "DENSITY",
      "rest density rho_0 of the SPH density; 0: relative densities");
    o.Number("--probes", &Filter::GetNumberOfProbes, &Filter::SetNumberOfProbes, "N",
      "random probes looking for the largest gap");
    o.Number("--seed", &Filter::GetSeed, &Filter::SetSeed, "N", "random seed of the probes");
    o.Choice("--particle-set", &Filter::GetParticleSet, &Filter::SetParticleSet,
      { { "auto", Filter::AUTOMATIC }, { "surface", Filter::SURFACE }, { "volume", Filter::VOLUME },
        { "inverted", Filter::INVERTED_VOLUME } },
      "what the particles sample, where the probes go: found from the mesh, the surface, its "
      "inside, or its outside");
    o.Number("--clearance", &Filter::GetSurfaceClearance, &Filter::SetSurfaceClearance, "FACTOR",
      "the clearance of a volume set from the surface, in units of its radius");
    o.Number("-j,--threads", &Filter::GetNumberOfThreads, &Filter::SetNumberOfThreads, "N",
      "threads to use; 0: all available");
  }

  void ConnectInputs(vtkAlgorithmOutput* particles) override
  {
    FilterCommand<Filter>::ConnectInputs(particles);
    if (!this->Mesh->empty())
    {
      this->MeshReader = Command::ReadMesh(*this->Mesh);
      this->GetTypedFilter()->SetMeshConnection(this->MeshReader->GetOutputPort());
    }
  }

  std::string Describe(vtkDataObject* output) override
  {
    std::string text = DescribeParticles(output, "particles measured", 1.0);
    auto* fd = output ? output->GetFieldData() : nullptr;
    for (const char* name :
      { "MinimumSpacingRatio", "LargestGapRatio", "FractionInside", "DensitySpread" })
    {
      vtkDataArray* array = fd ? fd->GetArray(name) : nullptr;
      if (array && array->GetNumberOfTuples() > 0)
      {
        char number[64];
        std::snprintf(number, sizeof(number), ", %s %.4g", name, array->GetComponent(0, 0));
        text += number;
      }
    }
    return text;
  }

private:
  std::shared_ptr<std::string> Mesh;
  vtkSmartPointer<vtkAlgorithm> MeshReader;
};

} // namespace

//------------------------------------------------------------------------------
std::vector<std::unique_ptr<Command>> MakeCommands()
{
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(std::make_unique<SurfaceCommand>());
  commands.push_back(std::make_unique<GridCommand>());
  commands.push_back(std::make_unique<BlueNoiseCommand>());
  commands.push_back(std::make_unique<SdfCommand>());
  commands.push_back(std::make_unique<QualityCommand>());
  return commands;
}

} // namespace cli
} // namespace leaven
