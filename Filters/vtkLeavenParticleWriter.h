/**
 * @class   vtkLeavenParticleWriter
 * @brief   writes particles (a vtkPolyData's points and point arrays) in the format its file name's
 * extension names
 *
 * The particle writer of Leaven's command line and Python API. The format
 * follows the extension of FileName (case does not matter):
 *
 * - .vtp: VTK XML polydata through vtkXMLPolyDataWriter: binary, appended,
 *   raw (not base64, not compressed: the fastest to write and read; 64-bit
 *   block headers so arrays above 4 GiB work). Everything is kept: points,
 *   cells, point, cell and field data.
 * - .vtk: legacy VTK, binary (big endian, as the format wants), file version
 *   4.2 (the one older readers know, not VTK 9's 5.1), written by
 *   vtkUnstructuredGridWriter as an UNSTRUCTURED_GRID with one VERTEX cell per
 *   point: the layout SPlisHSPlasH's own particle export uses, which SPH tools
 *   such as splashsurf and every VTK reader read. Point and field data kept
 *   (vtkIdType arrays as 64-bit integers: the 4.2 writer would cut them to
 *   32 bits).
 * - .ply: PLY 1.0, binary_little_endian, one "vertex" element: double x y z,
 *   then every point array as properties of its own type (char, uchar, short,
 *   ushort, int, uint, float, double; 64-bit integer arrays as int when their
 *   values fit, as double otherwise), the active point normals as nx ny nz
 *   (the name PLY tools know), other arrays' components as name_x name_y
 *   name_z (2 or 3 components) or name_0 name_1 ... (more); field data as
 *   "comment field NAME VALUES" lines. VTK 9.2's vtkPLYWriter cannot be used:
 *   it drops every point array but colours, normals and texture coordinates
 *   and writes float positions. The one C++ PLY library Debian 12 packages,
 *   CGAL's, writes a CGAL Point_set_3, which would copy every array first;
 *   so this class writes the format itself (a header and the raw values) and
 *   the tests read its files back with CGAL's PLY reader.
 * - .csv: text, one header line naming the columns (x, y, z, then the point
 *   arrays' components named as for PLY, "Normals_x" style for normals too),
 *   one line per point; every value in the shortest form that reads back to
 *   the same float or double (std::to_chars: at most 9 significant digits for
 *   a float, 17 (max_digits10) for a double), so no precision is lost.
 * - .xyz: text, "x y z" per line (positions only, no header), same number
 *   form: the plain point-cloud format every tool reads; use .csv or .ply for
 *   the arrays.
 *
 * Names: spaces, commas and quotes in an array name become '_'. The text and
 * PLY formats are written in one pass over the points, buffered (O(points x
 * components) time, a few MiB of memory beyond the input).
 *
 * Every format is written to a temporary file in the destination's folder,
 * renamed onto FileName only when everything was written: an error (a full
 * disk, an abort) leaves no partial file and an existing file untouched.
 * Errors are reported with vtkErrorMacro and the error code; Write() returns
 * 0 then. The text and PLY writers report progress (ProgressEvent) and stop,
 * writing nothing, when AbortExecute is set.
 *
 * Houdini .bgeo is not offered: no library that writes it is packaged for
 * Debian 12 or on PyPI for this Python (partio's wheels stop at Python 3.9
 * and hold no C++ headers).
 */

#ifndef vtkLeavenParticleWriter_h
#define vtkLeavenParticleWriter_h

#include "LeavenFiltersModule.h" // for export macro
#include "vtkWriter.h"

class vtkPolyData;

class LEAVENFILTERS_EXPORT vtkLeavenParticleWriter : public vtkWriter
{
public:
  static vtkLeavenParticleWriter* New();
  vtkTypeMacro(vtkLeavenParticleWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The formats, chosen by extension.
  enum Formats
  {
    UNKNOWN = -1,
    VTP = 0,
    LEGACY_VTK = 1,
    PLY = 2,
    CSV = 3,
    XYZ = 4
  };

  ///@{
  /// The file to write; its extension chooses the format.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  /// The particles.
  vtkPolyData* GetInput();

  /// The format \p fileName's extension names, or UNKNOWN.
  static int GetFormatFromFileName(const char* fileName);

  /// The extensions written, for messages and help texts: ".vtp .vtk .ply .csv .xyz".
  static const char* GetSupportedExtensions();

protected:
  vtkLeavenParticleWriter();
  ~vtkLeavenParticleWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;

private:
  vtkLeavenParticleWriter(const vtkLeavenParticleWriter&) = delete;
  void operator=(const vtkLeavenParticleWriter&) = delete;
};

#endif
