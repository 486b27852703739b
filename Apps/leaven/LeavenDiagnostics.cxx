#include "LeavenDiagnostics.h"

#include "vtkLogger.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkSmartPointer.h"

#include <atomic>
#include <csignal>
#include <cstdio>

#include <unistd.h>

namespace leaven
{
namespace cli
{
namespace
{

std::string Trim(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return "";
  }
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

/// VTK's output window, replaced: everything goes to Diagnostics.
class OutputWindow : public vtkOutputWindow
{
public:
  static OutputWindow* New();
  vtkTypeMacro(OutputWindow, vtkOutputWindow);
  void DisplayText(const char* text) override { std::fprintf(stderr, "%s\n", text ? text : ""); }
  void DisplayErrorText(const char* text) override
  {
    Diagnostics::Get().AddError(text ? text : "");
  }
  void DisplayWarningText(const char* text) override
  {
    Diagnostics::Get().AddWarning(text ? text : "");
  }
  void DisplayGenericWarningText(const char* text) override
  {
    Diagnostics::Get().AddWarning(text ? text : "");
  }
  void DisplayDebugText(const char*) override {}
};
vtkStandardNewMacro(OutputWindow);

std::atomic<int> InterruptCount{ 0 };

extern "C" void OnInterrupt(int)
{
  if (InterruptCount.fetch_add(1) > 0)
  {
    ::_exit(130); // a second signal: stop now (an unfinished file keeps its temporary name)
  }
}

} // namespace

//------------------------------------------------------------------------------
std::string CleanVtkMessage(const std::string& text)
{
  std::string message = text;
  if (message.compare(0, 7, "ERROR: ") == 0 || message.compare(0, 9, "Warning: ") == 0 ||
      message.compare(0, 17, "Generic Warning: ") == 0)
  {
    const auto newline = message.find('\n');
    message = newline == std::string::npos ? "" : message.substr(newline + 1);
  }
  // "vtkClass (0x1234): ", vtkObject::GetObjectDescription()
  const auto open = message.find(" (0x");
  const auto close = message.find("): ");
  if (open != std::string::npos && close != std::string::npos && open < close &&
      message.find_first_of(" \n") == open)
  {
    message = message.substr(close + 3);
  }
  return Trim(message);
}

//------------------------------------------------------------------------------
void Diagnostics::Install()
{
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  vtkSmartPointer<OutputWindow> window = vtkSmartPointer<OutputWindow>::New();
  vtkOutputWindow::SetInstance(window);
}

Diagnostics& Diagnostics::Get()
{
  static Diagnostics instance;
  return instance;
}

void Diagnostics::Clear()
{
  this->Errors.clear();
  this->Secondary.clear();
}

std::string Diagnostics::FirstError() const
{
  if (!this->Errors.empty())
  {
    return this->Errors.front();
  }
  return this->Secondary.empty() ? std::string() : this->Secondary.front();
}

void Diagnostics::AddError(const std::string& vtkText)
{
  const std::string message = CleanVtkMessage(vtkText);
  if (message.find("returned failure for request") != std::string::npos)
  {
    // The executive's follow-up: the algorithm's own error came first.
    this->Secondary.push_back(message.substr(0, message.find('\n')));
    return;
  }
  this->Errors.push_back(message.empty() ? std::string("unknown error") : message);
}

void Diagnostics::AddWarning(const std::string& vtkText)
{
  const std::string message = CleanVtkMessage(vtkText);
  if (message.empty())
  {
    return;
  }
  if (this->Bar)
  {
    this->Bar->Clear();
  }
  std::fprintf(stderr, "leaven: warning: %s\n", message.c_str());
}

//------------------------------------------------------------------------------
ProgressBar::ProgressBar(bool enabled)
  : Enabled(enabled && ::isatty(STDERR_FILENO))
  , Start(std::chrono::steady_clock::now())
{
}

ProgressBar::~ProgressBar()
{
  this->Clear();
}

void ProgressBar::Update(const std::string& stage, double fraction)
{
  if (!this->Enabled)
  {
    return;
  }
  fraction = fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction);
  const int permille = static_cast<int>(fraction * 1000);
  const auto now = std::chrono::steady_clock::now();
  if (this->Drawn && stage == this->LastStage &&
      (permille == this->LastPermille || now - this->LastDraw < std::chrono::milliseconds(100)))
  {
    return;
  }
  constexpr int width = 30;
  const int filled = static_cast<int>(fraction * width);
  const double seconds = std::chrono::duration<double>(now - this->Start).count();
  std::fprintf(stderr, "\r%-8s [%s%s] %5.1f %%  %6.1f s", stage.c_str(),
    std::string(static_cast<std::size_t>(filled), '#').c_str(),
    std::string(static_cast<std::size_t>(width - filled), '.').c_str(), permille / 10.0, seconds);
  std::fflush(stderr);
  this->Drawn = true;
  this->LastPermille = permille;
  this->LastStage = stage;
  this->LastDraw = now;
}

void ProgressBar::Clear()
{
  if (this->Drawn)
  {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    this->Drawn = false;
  }
}

//------------------------------------------------------------------------------
void InstallInterruptHandlers()
{
  struct sigaction action = {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

bool Interrupted()
{
  return InterruptCount.load() > 0;
}

} // namespace cli
} // namespace leaven
