#include "vtkLeavenFileUtilities.h"

#include "support/Errors.h"

#include "vtkAlgorithm.h"
#include "vtkErrorCode.h"
#include "vtkExecutive.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkXMLReader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace leaven
{
namespace filters
{
namespace
{

std::string FolderOf(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos)
  {
    return ".";
  }
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string BaseNameOf(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string Trim(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return "";
  }
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

} // namespace

//------------------------------------------------------------------------------
std::string FileExtension(const std::string& path)
{
  const std::string name = BaseNameOf(path);
  const auto dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0)
  {
    return "";
  }
  std::string ext = name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

//------------------------------------------------------------------------------
std::string CheckReadableFile(const std::string& path)
{
  if (path.empty())
  {
    return "no file name given";
  }
  struct stat info;
  if (::stat(path.c_str(), &info) != 0)
  {
    return std::strerror(errno);
  }
  if (S_ISDIR(info.st_mode))
  {
    return "is a directory";
  }
  if (::access(path.c_str(), R_OK) != 0)
  {
    return std::strerror(errno);
  }
  return "";
}

//------------------------------------------------------------------------------
std::string CheckWritableFolder(const std::string& path)
{
  if (path.empty())
  {
    return "no file name given";
  }
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
  {
    return "is a directory";
  }
  const std::string folder = FolderOf(path);
  if (::stat(folder.c_str(), &info) != 0)
  {
    return "folder '" + folder + "': " + std::strerror(errno);
  }
  if (!S_ISDIR(info.st_mode))
  {
    return "'" + folder + "' is not a directory";
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
  {
    return "folder '" + folder + "': " + std::strerror(errno);
  }
  return "";
}

//------------------------------------------------------------------------------
std::string CleanVtkMessage(const std::string& text)
{
  std::string message = text;
  // "ERROR: In file.cxx, line 12\n" or "Warning: In file.cxx, line 12\n"
  if (message.compare(0, 7, "ERROR: ") == 0 || message.compare(0, 9, "Warning: ") == 0 ||
      message.compare(0, 17, "Generic Warning: ") == 0)
  {
    const auto newline = message.find('\n');
    message = newline == std::string::npos ? "" : message.substr(newline + 1);
  }
  // "vtkClass (0x1234): " as written by vtkObject::GetObjectDescription()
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
MessageCollector* MessageCollector::New()
{
  return new MessageCollector;
}

MessageCollector::~MessageCollector()
{
  this->Release();
}

void MessageCollector::Watch(vtkObject* object)
{
  if (!object)
  {
    return;
  }
  Watched w;
  w.Object = object;
  w.ErrorTag = object->AddObserver(vtkCommand::ErrorEvent, this);
  w.WarningTag = object->AddObserver(vtkCommand::WarningEvent, this);
  this->Objects.push_back(w);
}

void MessageCollector::Release()
{
  for (const Watched& w : this->Objects)
  {
    w.Object->RemoveObserver(w.ErrorTag);
    w.Object->RemoveObserver(w.WarningTag);
  }
  this->Objects.clear();
}

void MessageCollector::Execute(vtkObject*, unsigned long event, void* callData)
{
  const std::string text = CleanVtkMessage(callData ? static_cast<const char*>(callData) : "");
  if (event == vtkCommand::ErrorEvent)
  {
    this->Errors.push_back(text.empty() ? "unknown error" : text);
  }
  else if (event == vtkCommand::WarningEvent && !text.empty())
  {
    this->Warnings.push_back(text);
  }
}

std::string MessageCollector::FirstError() const
{
  return this->Errors.empty() ? std::string() : this->Errors.front();
}

//------------------------------------------------------------------------------
RunResult RunCollectingErrors(vtkAlgorithm* algorithm, const std::function<int()>& run)
{
  vtkNew<MessageCollector> messages;
  vtkNew<MessageCollector> executive;
  messages->Watch(algorithm);
  executive->Watch(algorithm->GetExecutive());
  auto* xml = vtkXMLReader::SafeDownCast(algorithm);
  if (xml)
  {
    xml->SetReaderErrorObserver(messages);
    xml->SetParserErrorObserver(messages);
  }
  const int ok = run();
  messages->Release();
  executive->Release();
  if (xml)
  {
    xml->SetReaderErrorObserver(nullptr);
    xml->SetParserErrorObserver(nullptr);
  }
  RunResult result;
  result.Message = messages->FirstError();
  result.Ok = ok && messages->GetErrors().empty() && executive->GetErrors().empty() &&
              algorithm->GetErrorCode() == vtkErrorCode::NoError;
  return result;
}

//------------------------------------------------------------------------------
AtomicFile::AtomicFile(std::string destination)
  : Destination(std::move(destination))
{
  const std::string problem = CheckWritableFolder(this->Destination);
  if (!problem.empty())
  {
    throw InvalidInput("cannot write '" + this->Destination + "': " + problem);
  }
  // A hidden name beside the destination; O_EXCL makes it ours alone.
  const std::string stem =
    FolderOf(this->Destination) + "/." + BaseNameOf(this->Destination) + ".part-";
  std::random_device device;
  std::mt19937_64 random(device() ^ static_cast<std::uint64_t>(::getpid()));
  for (int attempt = 0; attempt < 100; ++attempt)
  {
    char suffix[17];
    std::snprintf(suffix, sizeof(suffix), "%016llx", static_cast<unsigned long long>(random()));
    const std::string candidate = stem + suffix;
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0)
    {
      ::close(fd);
      this->Temporary = candidate;
      return;
    }
    if (errno != EEXIST)
    {
      throw InvalidInput("cannot write '" + this->Destination + "': " + std::strerror(errno));
    }
  }
  throw InvalidInput("cannot write '" + this->Destination + "': no free temporary name");
}

AtomicFile::~AtomicFile()
{
  if (!this->Committed && !this->Temporary.empty())
  {
    ::unlink(this->Temporary.c_str());
  }
}

void AtomicFile::Commit()
{
  if (::rename(this->Temporary.c_str(), this->Destination.c_str()) != 0)
  {
    throw InvalidInput("cannot write '" + this->Destination + "': " + std::strerror(errno));
  }
  this->Committed = true;
}

} // namespace filters
} // namespace leaven
