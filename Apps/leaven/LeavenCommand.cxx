#include "LeavenCommand.h"

#include "LeavenDiagnostics.h"

#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkFieldData.h"
#include "vtkLeavenImageWriter.h"
#include "vtkLeavenMeshReader.h"
#include "vtkLeavenParticleWriter.h"
#include "vtkStringArray.h"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <sys/stat.h>
#include <unistd.h>

namespace leaven
{
namespace cli
{
namespace
{

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// A failure of the run (exit code 1), with the message to show.
class RunError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The first error VTK reported since the last Clear(), as a RunError.
void ThrowIfFailed(const std::string& context)
{
  Diagnostics& d = Diagnostics::Get();
  if (d.HasError())
  {
    const std::string message = d.FirstError();
    throw RunError(context.empty() ? message : context + ": " + message);
  }
}

/// Progress of \p algorithm drawn on \p bar as \p stage; an interruption aborts it.
class ProgressObserver
{
public:
  ProgressObserver(vtkAlgorithm* algorithm, ProgressBar& bar, std::string stage)
    : Algorithm(algorithm)
    , Bar(bar)
    , Stage(std::move(stage))
  {
    this->Tag =
      algorithm->AddObserver(vtkCommand::ProgressEvent, this, &ProgressObserver::OnProgress);
  }
  ~ProgressObserver() { this->Algorithm->RemoveObserver(this->Tag); }
  ProgressObserver(const ProgressObserver&) = delete;
  ProgressObserver& operator=(const ProgressObserver&) = delete;

private:
  void OnProgress(vtkObject*, unsigned long, void* callData)
  {
    if (Interrupted())
    {
      this->Algorithm->SetAbortExecute(1);
    }
    this->Bar.Update(this->Stage, callData ? *static_cast<double*>(callData) : 0.0);
  }

  vtkAlgorithm* Algorithm;
  ProgressBar& Bar;
  std::string Stage;
  unsigned long Tag;
};

/// A string field of \p output, or "".
std::string StringField(vtkDataObject* output, const char* name)
{
  vtkFieldData* fd = output ? output->GetFieldData() : nullptr;
  auto* array = fd ? vtkStringArray::SafeDownCast(fd->GetAbstractArray(name)) : nullptr;
  return array && array->GetNumberOfValues() > 0 ? array->GetValue(0) : std::string();
}

} // namespace

//------------------------------------------------------------------------------
std::string FormatNumber(double value)
{
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof(buffer), value).ptr;
  return std::string(buffer, end);
}

std::string FormatNumber(long long value)
{
  return std::to_string(value);
}

std::string FormatCount(long long value)
{
  std::string digits = std::to_string(value < 0 ? -value : value);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3)
  {
    digits.insert(static_cast<std::size_t>(i), ",");
  }
  return (value < 0 ? "-" : "") + digits;
}

//------------------------------------------------------------------------------
Command::Command(std::string name, std::string description, OutputKind kind)
  : Name(std::move(name))
  , Description(std::move(description))
  , Kind(kind)
{
}

Command::~Command() = default;

void Command::Register(CLI::App& app)
{
  this->Sub = app.add_subcommand(this->Name, this->Description);
  this->Sub
    ->add_option("INPUT", this->Input,
      std::string("the mesh to read: ") + vtkLeavenMeshReader::GetSupportedExtensions())
    ->required()
    ->type_name("MESH");
  const char* formats = this->Kind == OutputKind::Image
                          ? vtkLeavenImageWriter::GetSupportedExtensions()
                          : vtkLeavenParticleWriter::GetSupportedExtensions();
  this->Sub
    ->add_option("-o,--output", this->Output,
      std::string("the file to write, its format chosen by the extension: ") + formats)
    ->required()
    ->type_name("FILE");
  this->Sub->add_flag("-q,--quiet", this->Quiet,
    "no progress bar and no summary line (warnings and errors are still printed)");
  this->AddOptions(*this->Sub);
}

bool Command::WasChosen() const
{
  return this->Sub && this->Sub->parsed();
}

void Command::ConnectInputs(vtkAlgorithmOutput* mesh)
{
  this->GetFilter()->SetInputConnection(0, mesh);
}

vtkSmartPointer<vtkAlgorithm> Command::ReadMesh(const std::string& path, bool requireSurface)
{
  auto reader = vtkSmartPointer<vtkLeavenMeshReader>::New();
  reader->SetFileName(path.c_str());
  reader->SetRequireSurface(requireSurface);
  Diagnostics::Get().Clear();
  reader->Update();
  ThrowIfFailed("");
  return reader;
}

std::string Command::LengthUnitOf(vtkDataObject* output)
{
  // Lengths written out are in the output frame: the input's units, or the
  // prepared frame, whose unit LengthUnit names.
  if (StringField(output, "OutputFrame") == "InputUnits")
  {
    return "input units";
  }
  const std::string unit = StringField(output, "LengthUnit");
  if (unit == "NormalizedLongestSide")
  {
    return "fractions of the longest side";
  }
  if (unit == "ScaledInputUnits")
  {
    return "scaled input units";
  }
  return unit == "InputUnits" ? "input units" : "prepared frame";
}

/// Fails early, before any work, on an output that cannot be written.
void Command::CheckOutput() const
{
  const int format = this->Kind == OutputKind::Image
                       ? vtkLeavenImageWriter::GetFormatFromFileName(this->Output.c_str())
                       : vtkLeavenParticleWriter::GetFormatFromFileName(this->Output.c_str());
  if (format < 0)
  {
    const auto dot = this->Output.find_last_of('.');
    const bool hasExtension =
      dot != std::string::npos && this->Output.find('/', dot) == std::string::npos;
    throw UsageError(
      "cannot write '" + this->Output + "': " +
      (hasExtension ? "unknown format '" + this->Output.substr(dot) + "'" : "no extension") +
      " for `leaven " + this->Name + "`; known: " +
      (this->Kind == OutputKind::Image ? vtkLeavenImageWriter::GetSupportedExtensions()
                                       : vtkLeavenParticleWriter::GetSupportedExtensions()));
  }
  const auto slash = this->Output.find_last_of('/');
  const std::string folder =
    slash == std::string::npos ? "." : (slash == 0 ? "/" : this->Output.substr(0, slash));
  struct stat info;
  if (::stat(folder.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))
  {
    throw RunError("cannot write '" + this->Output + "': no folder '" + folder + "'");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
  {
    throw RunError("cannot write '" + this->Output + "': folder '" + folder + "' is not writable");
  }
}

int Command::Run()
{
  try
  {
    return this->Execute();
  }
  catch (const UsageError& e)
  {
    std::fprintf(stderr, "leaven %s: %s\n", this->Name.c_str(), e.what());
    return 2;
  }
  catch (const RunError& e)
  {
    std::fprintf(stderr, "leaven %s: %s\n", this->Name.c_str(), e.what());
    return Interrupted() ? 130 : 1;
  }
  catch (const std::bad_alloc&)
  {
    std::fprintf(stderr, "leaven %s: out of memory\n", this->Name.c_str());
    return 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "leaven %s: %s\n", this->Name.c_str(), e.what());
    return 1;
  }
}

int Command::Execute()
{
  const Clock::time_point start = Clock::now();
  this->ApplyOptions();
  this->CheckOutput();
  ProgressBar bar(!this->Quiet);
  Diagnostics::Get().SetProgressBar(&bar);

  vtkSmartPointer<vtkAlgorithm> mesh = ReadMesh(this->Input, this->InputIsSurface());
  const double secondsRead = SecondsSince(start);

  const Clock::time_point startFilter = Clock::now();
  vtkAlgorithm* filter = this->GetFilter();
  this->ConnectInputs(mesh->GetOutputPort());
  Diagnostics::Get().Clear();
  {
    ProgressObserver progress(filter, bar, this->Name);
    filter->Update();
  }
  if (Interrupted())
  {
    throw RunError("interrupted; nothing written");
  }
  ThrowIfFailed("");
  vtkDataObject* output = filter->GetOutputDataObject(0);
  const double secondsFilter = SecondsSince(startFilter);

  const Clock::time_point startWrite = Clock::now();
  vtkSmartPointer<vtkWriter> writer;
  if (this->Kind == OutputKind::Image)
  {
    auto image = vtkSmartPointer<vtkLeavenImageWriter>::New();
    image->SetFileName(this->Output.c_str());
    writer = image;
  }
  else
  {
    auto particles = vtkSmartPointer<vtkLeavenParticleWriter>::New();
    particles->SetFileName(this->Output.c_str());
    writer = particles;
  }
  writer->SetInputData(output);
  Diagnostics::Get().Clear();
  {
    ProgressObserver progress(writer, bar, "writing");
    writer->Write();
  }
  if (Interrupted())
  {
    throw RunError("interrupted; nothing written");
  }
  ThrowIfFailed("");
  const double secondsWrite = SecondsSince(startWrite);
  bar.Clear();
  Diagnostics::Get().SetProgressBar(nullptr);

  if (!this->Quiet)
  {
    char timing[160];
    std::snprintf(timing, sizeof(timing), "%.3g s (read %.3g s, %s %.3g s, write %.3g s)",
      SecondsSince(start), secondsRead, this->Name.c_str(), secondsFilter, secondsWrite);
    std::printf("leaven %s: %s, %s -> %s\n", this->Name.c_str(), this->Describe(output).c_str(),
      timing, this->Output.c_str());
    std::fflush(stdout);
  }
  return 0;
}

} // namespace cli
} // namespace leaven
