/**
 * @class   vtkLeavenImageWriter
 * @brief   writes a vtkImageData (a sampled signed distance field) in the format its file name's
 * extension names
 *
 * The image writer of Leaven's command line and Python API, for the output of
 * vtkSignedDistanceField. The format follows the extension of FileName (case
 * does not matter):
 *
 * - .vti: VTK XML image data through vtkXMLImageDataWriter: binary, appended,
 *   raw (neither base64 nor compressed), 64-bit block headers;
 * - .vtk: legacy VTK STRUCTURED_POINTS through vtkStructuredPointsWriter,
 *   binary, file version 4.2 (readable by older readers than VTK 9's 5.1),
 *   origin and spacing with 17 digits (VTK writes 6) so they read back exactly.
 *
 * Point, cell and field data are kept. As vtkLeavenParticleWriter does, it
 * writes a temporary file in the destination's folder and renames it onto
 * FileName only when everything was written: an error leaves no partial file
 * and an existing file untouched. Errors are vtkErrorMacro messages with the
 * error code set; Write() returns 0 then.
 */

#ifndef vtkLeavenImageWriter_h
#define vtkLeavenImageWriter_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkWriter.h"

class vtkImageData;

class LEAVENFILTERS_EXPORT vtkLeavenImageWriter : public vtkWriter
{
public:
  static vtkLeavenImageWriter* New();
  vtkTypeMacro(vtkLeavenImageWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The formats, chosen by extension.
  enum Formats
  {
    UNKNOWN = -1,
    VTI = 0,
    LEGACY_VTK = 1
  };

  ///@{
  /// The file to write; its extension chooses the format.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  /// The image.
  vtkImageData* GetInput();

  /// The format \p fileName's extension names, or UNKNOWN.
  static int GetFormatFromFileName(const char* fileName);

  /// The extensions written, for messages and help texts: ".vti .vtk".
  static const char* GetSupportedExtensions();

protected:
  vtkLeavenImageWriter();
  ~vtkLeavenImageWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;

private:
  vtkLeavenImageWriter(const vtkLeavenImageWriter&) = delete;
  void operator=(const vtkLeavenImageWriter&) = delete;
};

#endif
