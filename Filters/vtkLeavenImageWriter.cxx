#include "vtkLeavenImageWriter.h"

#include "support/Errors.h"
#include "vtkLeavenFileUtilities.h"

#include "vtkErrorCode.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkStructuredPointsWriter.h"
#include "vtkXMLImageDataWriter.h"

#include <new>
#include <string>

vtkStandardNewMacro(vtkLeavenImageWriter);

namespace lf = leaven::filters;

namespace
{
/// vtkStructuredPointsWriter writes the image's origin and spacing as text
/// with the stream's default 6 digits; this one with 17, so they read back exactly.
class PreciseStructuredPointsWriter : public vtkStructuredPointsWriter
{
public:
  static PreciseStructuredPointsWriter* New();
  vtkTypeMacro(PreciseStructuredPointsWriter, vtkStructuredPointsWriter);
  ostream* OpenVTKFile() override
  {
    ostream* stream = this->Superclass::OpenVTKFile();
    if (stream)
    {
      stream->precision(17);
    }
    return stream;
  }
};
vtkStandardNewMacro(PreciseStructuredPointsWriter);
}

//------------------------------------------------------------------------------
vtkLeavenImageWriter::vtkLeavenImageWriter() = default;

//------------------------------------------------------------------------------
vtkLeavenImageWriter::~vtkLeavenImageWriter()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
int vtkLeavenImageWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
vtkImageData* vtkLeavenImageWriter::GetInput()
{
  return vtkImageData::SafeDownCast(this->Superclass::GetInput());
}

//------------------------------------------------------------------------------
int vtkLeavenImageWriter::GetFormatFromFileName(const char* fileName)
{
  const std::string ext = lf::FileExtension(fileName ? fileName : "");
  if (ext == "vti")
  {
    return VTI;
  }
  return ext == "vtk" ? LEGACY_VTK : UNKNOWN;
}

//------------------------------------------------------------------------------
const char* vtkLeavenImageWriter::GetSupportedExtensions()
{
  return ".vti .vtk";
}

//------------------------------------------------------------------------------
void vtkLeavenImageWriter::WriteData()
{
  const std::string path = this->FileName ? this->FileName : "";
  vtkImageData* input = this->GetInput();
  const int format = GetFormatFromFileName(path.c_str());
  auto fail = [&](unsigned long code, const std::string& message)
  {
    this->SetErrorCode(code);
    vtkErrorMacro(<< message);
  };
  if (path.empty())
  {
    return fail(vtkErrorCode::NoFileNameError, "no output file name given");
  }
  if (!input)
  {
    return fail(vtkErrorCode::UnknownError, "no image to write");
  }
  if (format == UNKNOWN)
  {
    const std::string ext = lf::FileExtension(path);
    return fail(vtkErrorCode::FileFormatError,
      "cannot write '" + path + "': unknown image format " +
        (ext.empty() ? std::string("(no extension)") : "'." + ext + "'") +
        "; known: " + GetSupportedExtensions());
  }
  try
  {
    lf::AtomicFile file(path);
    lf::RunResult result;
    if (format == VTI)
    {
      vtkNew<vtkXMLImageDataWriter> writer;
      writer->SetInputData(input);
      writer->SetDataModeToAppended();
      writer->EncodeAppendedDataOff();
      writer->SetHeaderTypeToUInt64();
      writer->SetCompressorTypeToNone();
      writer->SetFileName(file.GetTemporaryPath().c_str());
      result = lf::RunCollectingErrors(writer, [&]() { return writer->Write(); });
    }
    else
    {
      vtkNew<PreciseStructuredPointsWriter> writer;
      writer->SetInputData(input);
      writer->SetFileTypeToBinary();
      writer->SetFileVersion(vtkDataWriter::VTK_LEGACY_READER_VERSION_4_2);
      writer->SetHeader("Leaven image");
      writer->SetFileName(file.GetTemporaryPath().c_str());
      result = lf::RunCollectingErrors(writer, [&]() { return writer->Write(); });
    }
    if (!result.Ok)
    {
      return fail(vtkErrorCode::OutOfDiskSpaceError,
        "cannot write '" + path +
          "': " + (result.Message.empty() ? std::string("the VTK writer failed") : result.Message));
    }
    file.Commit();
  }
  catch (const leaven::Error& e)
  {
    fail(vtkErrorCode::CannotOpenFileError, e.what());
  }
  catch (const std::bad_alloc&)
  {
    fail(vtkErrorCode::UnknownError, "cannot write '" + path + "': out of memory");
  }
}

//------------------------------------------------------------------------------
void vtkLeavenImageWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
