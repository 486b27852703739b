/**
 * @file   LeavenDiagnostics.h
 * @brief  what the `leaven` command tells its user: VTK messages, progress, interruption
 *
 * - Diagnostics: installs itself as VTK's output window (and turns VTK's
 *   logger off), so that every VTK error and warning reaches it instead of
 *   the terminal. Errors are kept, cleaned to their text ("ERROR: In x.cxx,
 *   line 9\nvtkX (0x..): text" -> "text"); the first one is what the user
 *   sees. The executive's follow-up ("Algorithm ... returned failure for
 *   request") adds nothing and is kept only as a last resort. Warnings are
 *   printed at once as "leaven: warning: ...".
 * - ProgressBar: one line on stderr, redrawn at most ten times a second,
 *   drawn only when stderr is a terminal and the user did not ask for quiet.
 * - Interruption: SIGINT and SIGTERM set a flag the progress observers turn
 *   into AbortExecute, so that a run stops at the next progress report and
 *   writes nothing; a second signal ends the process at once.
 */

#ifndef LeavenDiagnostics_h
#define LeavenDiagnostics_h

#include <chrono>
#include <string>
#include <vector>

namespace leaven
{
namespace cli
{

class ProgressBar;

/// The messages of one run.
class Diagnostics
{
public:
  /// Routes VTK's messages here for the rest of the process.
  static void Install();
  static Diagnostics& Get();

  /// Forgets earlier errors.
  void Clear();
  bool HasError() const { return !this->Errors.empty() || !this->Secondary.empty(); }
  /// The message to show: the first error, or "" when there was none.
  std::string FirstError() const;

  void AddError(const std::string& vtkText);
  void AddWarning(const std::string& vtkText);

  /// The bar to clear before a warning is printed (nullptr: none).
  void SetProgressBar(ProgressBar* bar) { this->Bar = bar; }

private:
  std::vector<std::string> Errors;
  std::vector<std::string> Secondary;
  ProgressBar* Bar = nullptr;
};

/// "ERROR: In file.cxx, line 12\nvtkClass (0x1234): message\n\n" -> "message".
std::string CleanVtkMessage(const std::string& text);

/// A one-line progress bar on stderr.
class ProgressBar
{
public:
  /// Draws only when \p enabled and stderr is a terminal.
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  /// Shows \p fraction (0..1) of \p stage.
  void Update(const std::string& stage, double fraction);
  /// Erases the line (before other output).
  void Clear();

private:
  bool Enabled;
  bool Drawn = false;
  int LastPermille = -1;
  std::string LastStage;
  std::chrono::steady_clock::time_point Start;
  std::chrono::steady_clock::time_point LastDraw;
};

/// Installs the SIGINT / SIGTERM handlers.
void InstallInterruptHandlers();
/// True once the user asked to stop.
bool Interrupted();

} // namespace cli
} // namespace leaven

#endif
