#include "vtkLeavenParticleWriter.h"

#include "support/Errors.h"
#include "vtkLeavenFileUtilities.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkErrorCode.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridWriter.h"
#include "vtkXMLPolyDataWriter.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

vtkStandardNewMacro(vtkLeavenParticleWriter);

namespace
{
namespace lf = leaven::filters;

/// A write that failed; what() says why.
class WriteFailure : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

//------------------------------------------------------------------------------
// Value formatting. Each column is written by one function chosen once per
// array for its type, called once per point: (data, point, components, out)
// -> end of what it wrote.
using ValueWriter = char* (*)(const void* data, vtkIdType point, int components, char* out);

/// Room one value may take as text (a double needs at most 24 characters).
constexpr int MaxTextWidth = 32;

template<class T>
char* AppendNumber(char* out, T value)
{
  // Shortest round-trip form for floating point, exact for integers.
  return std::to_chars(out, out + MaxTextWidth, value).ptr;
}

/// Text: each component preceded by \p Separator.
template<class T, char Separator>
char* WriteText(const void* data, vtkIdType point, int components, char* out)
{
  const T* values = static_cast<const T*>(data) + point * components;
  for (int c = 0; c < components; ++c)
  {
    *out++ = Separator;
    if constexpr (std::is_same<T, char>::value || std::is_same<T, signed char>::value)
    {
      out = AppendNumber(out, static_cast<int>(values[c]));
    }
    else if constexpr (std::is_same<T, unsigned char>::value)
    {
      out = AppendNumber(out, static_cast<unsigned>(values[c]));
    }
    else
    {
      out = AppendNumber(out, values[c]);
    }
  }
  return out;
}

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
constexpr bool HostIsBigEndian = true;
#else
constexpr bool HostIsBigEndian = false;
#endif

/// Binary little endian: each component converted to \p Out.
template<class In, class Out>
char* WriteBinary(const void* data, vtkIdType point, int components, char* out)
{
  const In* values = static_cast<const In*>(data) + point * components;
  for (int c = 0; c < components; ++c)
  {
    const Out value = static_cast<Out>(values[c]);
    std::memcpy(out, &value, sizeof(Out));
    if (HostIsBigEndian)
    {
      std::reverse(out, out + sizeof(Out));
    }
    out += sizeof(Out);
  }
  return out;
}

//------------------------------------------------------------------------------
/// One point array as written: its values, names and writer.
struct Column
{
  vtkSmartPointer<vtkDataArray> Array; // a contiguous array of the type Writer reads
  std::vector<std::string> Names;      // one per component
  std::string PlyType;                 // PLY property type (PLY only)
  ValueWriter Writer = nullptr;
  int Bytes = 0; // per point (PLY only)
};

/// Names without white space (PLY property names are single words; CSV keeps it simple).
std::string SafeName(const std::string& name)
{
  std::string safe = name.empty() ? std::string("array") : name;
  for (char& c : safe)
  {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == '"')
    {
      c = '_';
    }
  }
  return safe;
}

/// name (1 component), name_x name_y [name_z] (2-3), name_0 name_1 ... (more).
std::vector<std::string> ComponentNames(const std::string& base, int components)
{
  if (components == 1)
  {
    return { base };
  }
  std::vector<std::string> names;
  for (int c = 0; c < components; ++c)
  {
    names.push_back(base + "_" + (components <= 3 ? std::string(1, "xyz"[c]) : std::to_string(c)));
  }
  return names;
}

/// A contiguous (array-of-structures) array of a type the writers read.
vtkSmartPointer<vtkDataArray> Contiguous(vtkDataArray* array)
{
  if (array->GetDataType() == VTK_BIT)
  {
    auto bytes = vtkSmartPointer<vtkUnsignedCharArray>::New();
    bytes->DeepCopy(array);
    return bytes;
  }
  return array; // GetVoidPointer() makes a contiguous copy of other layouts itself
}

template<char Separator>
ValueWriter TextWriterFor(int type)
{
  switch (type)
  {
    vtkTemplateMacro(return (&WriteText<VTK_TT, Separator>));
  }
  return nullptr;
}

/// The PLY type and writer for an array of VTK type \p type whose values lie in [lo, hi].
void ChoosePly(Column& column, int type, double lo, double hi)
{
  auto set = [&](const char* name, ValueWriter writer, int bytes)
  {
    column.PlyType = name;
    column.Writer = writer;
    column.Bytes = bytes * column.Array->GetNumberOfComponents();
  };
  const bool fitsInt = lo >= std::numeric_limits<std::int32_t>::min() &&
                       hi <= std::numeric_limits<std::int32_t>::max();
  const bool fitsUInt = lo >= 0 && hi <= std::numeric_limits<std::uint32_t>::max();
  switch (type)
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return set("char", &WriteBinary<signed char, std::int8_t>, 1);
    case VTK_UNSIGNED_CHAR:
      return set("uchar", &WriteBinary<unsigned char, std::uint8_t>, 1);
    case VTK_SHORT:
      return set("short", &WriteBinary<short, std::int16_t>, 2);
    case VTK_UNSIGNED_SHORT:
      return set("ushort", &WriteBinary<unsigned short, std::uint16_t>, 2);
    case VTK_INT:
      return set("int", &WriteBinary<int, std::int32_t>, 4);
    case VTK_UNSIGNED_INT:
      return set("uint", &WriteBinary<unsigned int, std::uint32_t>, 4);
    case VTK_FLOAT:
      return set("float", &WriteBinary<float, float>, 4);
    case VTK_DOUBLE:
      return set("double", &WriteBinary<double, double>, 8);
    case VTK_LONG:
      return fitsInt ? set("int", &WriteBinary<long, std::int32_t>, 4)
                     : set("double", &WriteBinary<long, double>, 8);
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      static_assert(sizeof(vtkIdType) == sizeof(long long), "64-bit vtkIdType expected");
      return fitsInt ? set("int", &WriteBinary<long long, std::int32_t>, 4)
                     : set("double", &WriteBinary<long long, double>, 8);
    case VTK_UNSIGNED_LONG:
      return fitsUInt ? set("uint", &WriteBinary<unsigned long, std::uint32_t>, 4)
                      : set("double", &WriteBinary<unsigned long, double>, 8);
    case VTK_UNSIGNED_LONG_LONG:
      return fitsUInt ? set("uint", &WriteBinary<unsigned long long, std::uint32_t>, 4)
                      : set("double", &WriteBinary<unsigned long long, double>, 8);
    default:
      column.Writer = nullptr;
  }
}

/// The position column (always double in PLY; the points' own type in text).
Column PositionColumn(vtkPolyData* input, int format)
{
  Column column;
  column.Names = { "x", "y", "z" };
  vtkPoints* points = input->GetPoints();
  if (points)
  {
    column.Array = Contiguous(points->GetData());
  }
  else
  {
    auto none = vtkSmartPointer<vtkDoubleArray>::New();
    none->SetNumberOfComponents(3);
    column.Array = none;
  }
  const int type = column.Array->GetDataType();
  if (format == vtkLeavenParticleWriter::PLY)
  {
    column.PlyType = "double";
    column.Bytes = 3 * 8;
    if (type == VTK_DOUBLE)
    {
      column.Writer = &WriteBinary<double, double>;
    }
    else if (type == VTK_FLOAT)
    {
      column.Writer = &WriteBinary<float, double>;
    }
  }
  else
  {
    column.Writer =
      format == vtkLeavenParticleWriter::CSV ? TextWriterFor<','>(type) : TextWriterFor<' '>(type);
  }
  if (!column.Writer)
  {
    throw WriteFailure(
      std::string("points of type ") + column.Array->GetDataTypeAsString() + " are not supported");
  }
  return column;
}

/// The point-array columns; arrays that are not numeric are skipped with \p warn.
template<class Warn>
std::vector<Column> ArrayColumns(vtkPolyData* input, int format, Warn&& warn)
{
  std::vector<Column> columns;
  vtkPointData* pd = input->GetPointData();
  vtkDataArray* normals = pd->GetNormals();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = pd->GetArray(a);
    if (!array)
    {
      const char* name = pd->GetAbstractArray(a)->GetName();
      warn(std::string("point array '") + (name ? name : "") + "' is not numeric; not written");
      continue;
    }
    Column column;
    column.Array = Contiguous(array);
    const int components = array->GetNumberOfComponents();
    const std::string base = SafeName(array->GetName() ? array->GetName() : "");
    if (format == vtkLeavenParticleWriter::PLY && array == normals && components == 3)
    {
      column.Names = { "nx", "ny", "nz" };
    }
    else
    {
      column.Names = ComponentNames(base, components);
    }
    const int type = column.Array->GetDataType();
    if (format == vtkLeavenParticleWriter::PLY)
    {
      double range[2] = { 0.0, 0.0 };
      if (column.Array->GetNumberOfTuples() > 0)
      {
        column.Array->GetRange(range, -1);
        // GetRange(-1) is the magnitude's range; the components' extremes are what matter.
        for (int c = 0; c < components; ++c)
        {
          double r[2];
          column.Array->GetRange(r, c);
          range[0] = c == 0 ? r[0] : std::min(range[0], r[0]);
          range[1] = c == 0 ? r[1] : std::max(range[1], r[1]);
        }
      }
      ChoosePly(column, type, range[0], range[1]);
    }
    else
    {
      column.Writer = format == vtkLeavenParticleWriter::CSV ? TextWriterFor<','>(type) : nullptr;
    }
    if (!column.Writer)
    {
      warn("point array '" + base + "' of type " + array->GetDataTypeAsString() +
           " cannot be written; skipped");
      continue;
    }
    columns.push_back(std::move(column));
  }
  return columns;
}

//------------------------------------------------------------------------------
/// A buffered file that reports any failure of the operating system.
class OutputFile
{
public:
  explicit OutputFile(const std::string& path)
    : File(std::fopen(path.c_str(), "wb"))
  {
    if (!this->File)
    {
      throw WriteFailure(std::string("cannot open for writing: ") + std::strerror(errno));
    }
    this->Buffer.reserve(Capacity + 4096);
  }
  ~OutputFile()
  {
    if (this->File)
    {
      std::fclose(this->File);
    }
  }
  /// Room for \p bytes more; flushes first when the buffer is full.
  char* Reserve(std::size_t bytes)
  {
    if (this->Used + bytes > this->Buffer.capacity())
    {
      this->Flush();
    }
    if (bytes > this->Buffer.capacity())
    {
      this->Buffer.reserve(bytes);
    }
    this->Buffer.resize(this->Buffer.capacity());
    return this->Buffer.data() + this->Used;
  }
  void Commit(char* end) { this->Used = static_cast<std::size_t>(end - this->Buffer.data()); }
  void Append(const std::string& text)
  {
    char* out = this->Reserve(text.size());
    std::memcpy(out, text.data(), text.size());
    this->Commit(out + text.size());
  }
  void Flush()
  {
    if (this->Used > 0 && std::fwrite(this->Buffer.data(), 1, this->Used, this->File) != this->Used)
    {
      throw WriteFailure(std::string("write failed: ") + std::strerror(errno));
    }
    this->Used = 0;
  }
  void Close()
  {
    this->Flush();
    FILE* file = this->File;
    this->File = nullptr;
    if (std::fflush(file) != 0 || std::ferror(file) || std::fclose(file) != 0)
    {
      throw WriteFailure(std::string("write failed: ") + std::strerror(errno));
    }
  }

private:
  static constexpr std::size_t Capacity = 1 << 22;
  FILE* File;
  std::vector<char> Buffer;
  std::size_t Used = 0;
};

/// "comment field NAME VALUES" lines for the field data (PLY only).
std::string FieldComments(vtkFieldData* fd)
{
  std::string text;
  for (int a = 0; fd && a < fd->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = fd->GetAbstractArray(a);
    if (!array || !array->GetName())
    {
      continue;
    }
    std::string line = "comment field " + SafeName(array->GetName());
    const vtkIdType count = std::min<vtkIdType>(array->GetNumberOfValues(), 64);
    for (vtkIdType i = 0; i < count; ++i)
    {
      line += ' ';
      if (auto* strings = vtkStringArray::SafeDownCast(array))
      {
        line += strings->GetValue(i);
      }
      else if (auto* numbers = vtkDataArray::SafeDownCast(array))
      {
        char buffer[MaxTextWidth];
        const int components = numbers->GetNumberOfComponents();
        const double v = numbers->GetComponent(i / components, static_cast<int>(i % components));
        const int type = numbers->GetDataType();
        char* end = type == VTK_DOUBLE  ? AppendNumber(buffer, v)
                    : type == VTK_FLOAT ? AppendNumber(buffer, static_cast<float>(v))
                                        : AppendNumber(buffer, static_cast<long long>(v));
        line.append(buffer, end);
      }
    }
    for (char& c : line)
    {
      c = (c == '\n' || c == '\r') ? ' ' : c;
    }
    text += line + "\n";
  }
  return text;
}

} // namespace

//------------------------------------------------------------------------------
// The writer's formats.
class vtkLeavenParticleWriterInternals
{
public:
  vtkLeavenParticleWriter* Self;
  vtkPolyData* Input;
  std::string Path; // the temporary file

  /// Reports progress and stops on AbortExecute.
  void Progress(vtkIdType done, vtkIdType total)
  {
    this->Self->UpdateProgress(total > 0 ? static_cast<double>(done) / total : 1.0);
    if (this->Self->GetAbortExecute())
    {
      throw leaven::Aborted();
    }
  }

  template<class Warn>
  void WriteRows(int format, Warn&& warn)
  {
    const Column positions = PositionColumn(this->Input, format);
    const std::vector<Column> arrays = format == vtkLeavenParticleWriter::XYZ
                                         ? std::vector<Column>()
                                         : ArrayColumns(this->Input, format, warn);
    OutputFile file(this->Path);
    file.Append(this->Header(format, positions, arrays));
    const vtkIdType n = this->Input->GetNumberOfPoints();
    std::size_t rowBytes = format == vtkLeavenParticleWriter::PLY ? positions.Bytes : 0;
    if (format != vtkLeavenParticleWriter::PLY)
    {
      rowBytes = 3 * (MaxTextWidth + 1) + 1;
    }
    for (const Column& c : arrays)
    {
      rowBytes += format == vtkLeavenParticleWriter::PLY
                    ? c.Bytes
                    : (MaxTextWidth + 1) * c.Array->GetNumberOfComponents();
    }
    const void* xyz = positions.Array->GetVoidPointer(0);
    std::vector<const void*> data;
    for (const Column& c : arrays)
    {
      data.push_back(c.Array->GetVoidPointer(0));
    }
    const bool text = format != vtkLeavenParticleWriter::PLY;
    for (vtkIdType i = 0; i < n; ++i)
    {
      char* row = file.Reserve(rowBytes);
      char* out = positions.Writer(xyz, i, 3, row);
      for (std::size_t a = 0; a < arrays.size(); ++a)
      {
        out = arrays[a].Writer(data[a], i, arrays[a].Array->GetNumberOfComponents(), out);
      }
      if (text)
      {
        // Every text value comes after a separator: drop the one before x, end the line.
        std::memmove(row, row + 1, static_cast<std::size_t>(out - row - 1));
        out[-1] = '\n';
      }
      file.Commit(out);
      if ((i & 0xFFFF) == 0xFFFF)
      {
        this->Progress(i, n);
      }
    }
    file.Close();
    this->Progress(n, n);
  }

  std::string Header(int format, const Column& positions, const std::vector<Column>& arrays)
  {
    if (format == vtkLeavenParticleWriter::XYZ)
    {
      return "";
    }
    if (format == vtkLeavenParticleWriter::CSV)
    {
      std::string line = "x,y,z";
      for (const Column& c : arrays)
      {
        for (const std::string& name : c.Names)
        {
          line += "," + name;
        }
      }
      return line + "\n";
    }
    std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by Leaven " +
                         std::string(LEAVEN_VERSION) + "\n";
    header += FieldComments(this->Input->GetFieldData());
    header += "element vertex " + std::to_string(this->Input->GetNumberOfPoints()) + "\n";
    for (const std::string& name : positions.Names)
    {
      header += "property double " + name + "\n";
    }
    for (const Column& c : arrays)
    {
      for (const std::string& name : c.Names)
      {
        header += "property " + c.PlyType + " " + name + "\n";
      }
    }
    return header + "end_header\n";
  }

  /// The legacy writer (file version 4.2) writes vtkIdType arrays as 32-bit int,
  /// which would cut 64-bit values: they go as vtkTypeInt64Array views of the same memory.
  static void AsInt64(vtkFieldData* data)
  {
    for (int a = 0; a < data->GetNumberOfArrays(); ++a)
    {
      auto* ids = vtkIdTypeArray::SafeDownCast(data->GetAbstractArray(a));
      if (!ids)
      {
        continue;
      }
      vtkNew<vtkTypeInt64Array> view;
      view->SetName(ids->GetName());
      view->SetNumberOfComponents(ids->GetNumberOfComponents());
      view->SetArray(
        reinterpret_cast<vtkTypeInt64*>(ids->GetPointer(0)), ids->GetNumberOfValues(), 1);
      data->RemoveArray(a);
      data->AddArray(view);
      --a; // the array list shifted; AddArray appended the view at the end
    }
  }

  /// Points, point data and field data as an unstructured grid of VERTEX cells.
  void WriteLegacy()
  {
    const vtkIdType n = this->Input->GetNumberOfPoints();
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfValues(n + 1);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfValues(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      offsets->SetValue(i, i);
      connectivity->SetValue(i, i);
    }
    offsets->SetValue(n, n);
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    vtkNew<vtkUnsignedCharArray> types;
    types->SetNumberOfValues(n);
    types->FillValue(VTK_VERTEX);

    vtkNew<vtkUnstructuredGrid> grid;
    if (this->Input->GetPoints())
    {
      grid->SetPoints(this->Input->GetPoints());
    }
    else
    {
      vtkNew<vtkPoints> none;
      none->SetDataTypeToDouble();
      grid->SetPoints(none);
    }
    grid->SetCells(types, cells);
    grid->GetPointData()->ShallowCopy(this->Input->GetPointData());
    grid->GetFieldData()->ShallowCopy(this->Input->GetFieldData());
    AsInt64(grid->GetPointData());
    AsInt64(grid->GetFieldData());

    vtkNew<vtkUnstructuredGridWriter> writer;
    writer->SetInputData(grid);
    writer->SetFileTypeToBinary();
    writer->SetFileVersion(vtkDataWriter::VTK_LEGACY_READER_VERSION_4_2);
    writer->SetHeader("Leaven particles");
    this->RunVtkWriter(writer.GetPointer());
  }

  void WriteXml()
  {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(this->Input);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetHeaderTypeToUInt64();
    writer->SetCompressorTypeToNone();
    this->RunVtkWriter(writer.GetPointer());
  }

  template<class Writer>
  void RunVtkWriter(Writer* writer)
  {
    writer->SetFileName(this->Path.c_str());
    const lf::RunResult result =
      lf::RunCollectingErrors(writer, [writer]() { return writer->Write(); });
    if (!result.Ok)
    {
      throw WriteFailure(
        result.Message.empty() ? std::string("the VTK writer failed") : result.Message);
    }
  }
};

//------------------------------------------------------------------------------
vtkLeavenParticleWriter::vtkLeavenParticleWriter() = default;

//------------------------------------------------------------------------------
vtkLeavenParticleWriter::~vtkLeavenParticleWriter()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
int vtkLeavenParticleWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

//------------------------------------------------------------------------------
vtkPolyData* vtkLeavenParticleWriter::GetInput()
{
  return vtkPolyData::SafeDownCast(this->Superclass::GetInput());
}

//------------------------------------------------------------------------------
int vtkLeavenParticleWriter::GetFormatFromFileName(const char* fileName)
{
  const std::string ext = lf::FileExtension(fileName ? fileName : "");
  if (ext == "vtp")
  {
    return VTP;
  }
  if (ext == "vtk")
  {
    return LEGACY_VTK;
  }
  if (ext == "ply")
  {
    return PLY;
  }
  if (ext == "csv")
  {
    return CSV;
  }
  if (ext == "xyz")
  {
    return XYZ;
  }
  return UNKNOWN;
}

//------------------------------------------------------------------------------
const char* vtkLeavenParticleWriter::GetSupportedExtensions()
{
  return ".vtp .vtk .ply .csv .xyz";
}

//------------------------------------------------------------------------------
void vtkLeavenParticleWriter::WriteData()
{
  const std::string path = this->FileName ? this->FileName : "";
  vtkPolyData* input = this->GetInput();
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
    return fail(vtkErrorCode::UnknownError, "no particles to write");
  }
  if (format == UNKNOWN)
  {
    const std::string ext = lf::FileExtension(path);
    return fail(vtkErrorCode::FileFormatError,
      "cannot write '" + path + "': unknown particle format " +
        (ext.empty() ? std::string("(no extension)") : "'." + ext + "'") +
        "; known: " + GetSupportedExtensions());
  }
  try
  {
    lf::AtomicFile file(path);
    vtkLeavenParticleWriterInternals internals{ this, input, file.GetTemporaryPath() };
    auto warn = [this](const std::string& message) { vtkWarningMacro(<< message); };
    switch (format)
    {
      case VTP:
        internals.WriteXml();
        break;
      case LEGACY_VTK:
        internals.WriteLegacy();
        break;
      default:
        internals.WriteRows(format, warn);
    }
    file.Commit();
  }
  catch (const leaven::Aborted&)
  {
    fail(vtkErrorCode::UserError, "writing '" + path + "' was aborted; nothing written");
  }
  catch (const leaven::Error& e)
  {
    fail(vtkErrorCode::CannotOpenFileError, e.what());
  }
  catch (const WriteFailure& e)
  {
    fail(vtkErrorCode::OutOfDiskSpaceError, "cannot write '" + path + "': " + e.what());
  }
  catch (const std::bad_alloc&)
  {
    fail(vtkErrorCode::UnknownError, "cannot write '" + path + "': out of memory");
  }
}

//------------------------------------------------------------------------------
void vtkLeavenParticleWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
