/**
 * @file   vtkLeavenFileUtilities.h
 * @brief  what the Leaven reader and writers share: file checks, captured VTK messages, atomic
 * files
 *
 * Internal to the Leaven::Filters module (neither wrapped nor installed):
 *
 * - FileExtension(), CheckReadableFile(), CheckWritableFolder(): plain file
 *   checks with messages a user understands;
 * - MessageCollector: collects the errors and warnings of the VTK readers and
 *   writers Leaven runs inside its own classes, so that they are reported once,
 *   cleanly, as the Leaven class's own message;
 * - CleanVtkMessage(): "ERROR: In x.cxx, line 9\nvtkX (0x..): text" -> "text";
 * - AtomicFile: a temporary file beside the destination, renamed onto it only
 *   when everything was written, removed otherwise.
 */

#ifndef vtkLeavenFileUtilities_h
#define vtkLeavenFileUtilities_h

#include "vtkCommand.h"

#include <functional>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkObject;

namespace leaven
{
namespace filters
{

/// The extension of \p path after its last dot, lower case, without the dot ("" if none).
std::string FileExtension(const std::string& path);

/// "" when \p path names a regular file this process can read, else why not
/// ("no such file", "is a directory", "permission denied", ...).
std::string CheckReadableFile(const std::string& path);

/// "" when a file can be created beside \p path (its folder exists and is
/// writable, and \p path is not a directory), else why not.
std::string CheckWritableFolder(const std::string& path);

/// "ERROR: In file.cxx, line 12\nvtkClass (0x1234): message\n\n" -> "message":
/// the text of a VTK error or warning without its source location and object.
std::string CleanVtkMessage(const std::string& text);

/**
 * Collects the ErrorEvent and WarningEvent messages of the objects it
 * watches instead of letting them print (VTK prints a message only when its
 * object has no observer for it). Also usable as the error observer of a
 * vtkXMLReader's parser (SetParserErrorObserver()).
 */
class MessageCollector : public vtkCommand
{
public:
  static MessageCollector* New();
  vtkTypeMacro(MessageCollector, vtkCommand);

  /// Observes \p object's errors and warnings until Release() or destruction.
  void Watch(vtkObject* object);
  /// Stops observing every watched object.
  void Release();

  void Execute(vtkObject* caller, unsigned long event, void* callData) override;

  const std::vector<std::string>& GetErrors() const { return this->Errors; }
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }
  /// The first error, or "" when there was none.
  std::string FirstError() const;

protected:
  MessageCollector() = default;
  ~MessageCollector() override;

private:
  struct Watched
  {
    vtkObject* Object;
    unsigned long ErrorTag;
    unsigned long WarningTag;
  };
  std::vector<Watched> Objects;
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};

/// What RunCollectingErrors() saw.
struct RunResult
{
  bool Ok = true;      ///< no error message, no error code, \p run returned non-zero
  std::string Message; ///< the algorithm's first error ("" if it gave none)
};

/**
 * Runs \p run (a reader's Update(), a writer's Write(), ...) with the errors
 * and warnings of \p algorithm, of its executive and, for VTK XML readers, of
 * their internal parser collected instead of printed. The executive's own
 * "returned failure" message makes the run fail but is not the Message.
 */
RunResult RunCollectingErrors(vtkAlgorithm* algorithm, const std::function<int()>& run);

/**
 * A file written under a temporary name in the destination's folder (so that
 * the final rename stays on one file system and is atomic) and renamed onto
 * the destination by Commit(). Until then the destination is untouched; a
 * file that is never committed is removed by the destructor, so a failed or
 * interrupted write leaves no partial file behind under the final name.
 * The temporary file is created with the permissions a new file gets
 * (0666 less the umask), which the destination then keeps.
 */
class AtomicFile
{
public:
  /// Creates the temporary file beside \p destination. \throw leaven::InvalidInput
  /// when it cannot be created.
  explicit AtomicFile(std::string destination);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Where to write: the temporary file.
  const std::string& GetTemporaryPath() const { return this->Temporary; }
  /// Renames the temporary file onto the destination. \throw leaven::InvalidInput on failure.
  void Commit();

private:
  std::string Destination;
  std::string Temporary;
  bool Committed = false;
};

} // namespace filters
} // namespace leaven

#endif
