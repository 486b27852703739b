/**
 * @class   vtkLeavenMeshReader
 * @brief   reads a surface mesh from a file, the reader chosen by the extension
 *
 * The one mesh reader of Leaven's command line and Python API: a source
 * (no input) whose output is a vtkPolyData. The format follows the file
 * name's extension (case does not matter):
 *
 * | Extension | Read with |
 * |---|---|
 * | .obj | vtkOBJReader |
 * | .stl | vtkSTLReader (ASCII or binary) |
 * | .ply | vtkPLYReader |
 * | .vtp | vtkXMLPolyDataReader |
 * | .vtk | vtkGenericDataObjectReader (legacy VTK); a dataset other than polydata gives its outer
 * surface (vtkDataSetSurfaceFilter) | | .off | the core's leaven::readMesh() (Core/mesh/MeshIO.h):
 * polygons fan-triangulated |
 *
 * Every failure is an error (vtkErrorMacro, error code set, empty output),
 * never a crash and never a silently empty mesh: no file name, a missing or
 * unreadable file, an unknown extension, content the format's reader rejects
 * (its own message is passed on, prefixed with the file name and format),
 * and a file that holds no surface (no polygon or triangle strip) unless
 * RequireSurface is off. The messages of the VTK readers used inside are
 * collected and reported once, as this reader's error.
 */

#ifndef vtkLeavenMeshReader_h
#define vtkLeavenMeshReader_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <string> // for std::string

class LEAVENFILTERS_EXPORT vtkLeavenMeshReader : public vtkPolyDataAlgorithm
{
public:
  static vtkLeavenMeshReader* New();
  vtkTypeMacro(vtkLeavenMeshReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The file to read.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /**
   * Whether a file without any polygon or triangle strip is an error
   * (default on). Off: point sets (for instance particles saved as .vtp,
   * .vtk or .ply) are read as they are.
   */
  vtkSetMacro(RequireSurface, vtkTypeBool);
  vtkGetMacro(RequireSurface, vtkTypeBool);
  vtkBooleanMacro(RequireSurface, vtkTypeBool);
  ///@}

  /// True when \p fileName's extension is one this reader knows.
  static bool CanReadExtension(const char* fileName);

  /// The extensions read, for messages and help texts: ".obj .off .ply .stl .vtk .vtp".
  static const char* GetSupportedExtensions();

protected:
  vtkLeavenMeshReader();
  ~vtkLeavenMeshReader() override;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  char* FileName = nullptr;
  vtkTypeBool RequireSurface = 1;

private:
  vtkLeavenMeshReader(const vtkLeavenMeshReader&) = delete;
  void operator=(const vtkLeavenMeshReader&) = delete;
};

#endif
