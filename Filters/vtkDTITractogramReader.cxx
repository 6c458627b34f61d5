#include "vtkDTITractogramReader.h"

#include "DTITractogram.h"
#include "vtkDTIArrayMemory.h"
#include "vtkDTIMemoryBudget.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <new>
#include <string>

vtkStandardNewMacro(vtkDTITractogramReader);

vtkDTITractogramReader::vtkDTITractogramReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkDTITractogramReader::~vtkDTITractogramReader()
{
  this->SetFileName(nullptr);
  this->SetScalarFileName(nullptr);
}

int vtkDTITractogramReader::CanReadFile(const char* name)
{
  if (!name)
    return 0;
  const std::string format = dti::TractogramFormatOf(name);
  if (format.empty())
    return 0;
  struct stat info;
  if (format == "trx" && ::stat(name, &info) == 0 && S_ISDIR(info.st_mode))
    return 1;
  std::ifstream file(name, std::ios::binary);
  char magic[13] = { 0 };
  file.read(magic, sizeof(magic));
  if (format == "tck")
    return std::memcmp(magic, "mrtrix tracks", 13) == 0 ? 1 : 0;
  if (format == "trk")
    return std::memcmp(magic, "TRACK", 5) == 0 ? 1 : 0;
  return std::memcmp(magic, "PK", 2) == 0 ? 1 : 0; // a zip file
}

namespace
{
int VtkTypeOf(dti::TractValueType type)
{
  switch (type)
  {
    case dti::TractValueType::Int8:
      return VTK_SIGNED_CHAR;
    case dti::TractValueType::UInt8:
      return VTK_UNSIGNED_CHAR;
    case dti::TractValueType::Int16:
      return VTK_SHORT;
    case dti::TractValueType::UInt16:
      return VTK_UNSIGNED_SHORT;
    case dti::TractValueType::Int32:
      return VTK_INT;
    case dti::TractValueType::UInt32:
      return VTK_UNSIGNED_INT;
    case dti::TractValueType::Int64:
      return VTK_LONG_LONG;
    case dti::TractValueType::UInt64:
      return VTK_UNSIGNED_LONG_LONG;
    case dti::TractValueType::Float32:
      return VTK_FLOAT;
    case dti::TractValueType::Float64:
      return VTK_DOUBLE;
  }
  return VTK_FLOAT;
}

// A VTK array that adopts the column of `array` (the column is empty afterwards).
vtkSmartPointer<vtkDataArray> Adopt(dti::TractArray& array)
{
  vtkSmartPointer<vtkDataArray> out;
  out.TakeReference(vtkDataArray::CreateDataArray(VtkTypeOf(array.type)));
  out->SetName(array.name.c_str());
  out->SetNumberOfComponents(array.components);
  const vtkIdType values = static_cast<vtkIdType>(array.Tuples() * array.components);
  dtivtk::AdoptMemory(out, array.bytes.Release(), values);
  return out;
}

// One polyline per streamline; false when the offsets break the contract (said in `error`).
// Throws std::bad_alloc when the connectivity cannot be allocated.
bool MakeLines(dti::Tractogram& t, vtkCellArray* lines, std::string& error)
{
  const std::size_t n = t.Streamlines(), vertices = t.Vertices();
  if (t.offsets.Empty() && !t.offsets.Push(0))
    throw std::bad_alloc();
  const std::uint64_t* offsets = t.offsets.Data();
  if (offsets[0] != 0 || offsets[n] != vertices)
  {
    error = "the streamline offsets do not span the " + std::to_string(vertices) + " vertices";
    return false;
  }
  for (std::size_t s = 0; s < n; ++s)
    if (offsets[s + 1] < offsets[s])
    {
      error = "streamline offset " + std::to_string(s + 1) + " decreases";
      return false;
    }
  auto fill = [&](auto offsetArray, auto connectivity, auto zero) {
    using Value = decltype(zero);
    dtivtk::AllocateTuples(connectivity, static_cast<vtkIdType>(vertices));
    Value* c = connectivity->GetPointer(0);
    for (std::size_t i = 0; i < vertices; ++i)
      c[i] = static_cast<Value>(i);
    lines->SetData(offsetArray, connectivity);
  };
  if (vertices < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    // 4 bytes a vertex instead of 8: the connectivity is the one array the reader must make.
    vtkNew<vtkTypeInt32Array> offsets32, connectivity;
    dtivtk::AllocateTuples(offsets32, static_cast<vtkIdType>(n + 1));
    for (std::size_t s = 0; s <= n; ++s)
      offsets32->SetValue(static_cast<vtkIdType>(s), static_cast<std::int32_t>(offsets[s]));
    t.offsets.Clear();
    fill(offsets32.GetPointer(), connectivity.GetPointer(), vtkTypeInt32());
  }
  else
  {
    vtkNew<vtkTypeInt64Array> offsets64, connectivity;
    dtivtk::AdoptMemory(offsets64, t.offsets.Release(), static_cast<vtkIdType>(n + 1));
    fill(offsets64.GetPointer(), connectivity.GetPointer(), vtkTypeInt64());
  }
  return true;
}

// The header: a key's occurrences as tuples of a double array when each has the same count of
// numbers, else as a string array; file order is kept among the first occurrences.
void AddHeader(const dti::Tractogram& t, vtkFieldData* fd)
{
  std::vector<std::string> keys;
  std::map<std::string, std::vector<const dti::TractHeaderEntry*>> byKey;
  for (const dti::TractHeaderEntry& entry : t.header)
  {
    if (!byKey.count(entry.key))
      keys.push_back(entry.key);
    byKey[entry.key].push_back(&entry);
  }
  for (const std::string& key : keys)
  {
    const auto& entries = byKey[key];
    const std::size_t width = entries[0]->numbers.size();
    bool numeric = width > 0;
    for (const auto* e : entries)
      numeric = numeric && e->numbers.size() == width;
    if (numeric)
    {
      vtkNew<vtkDoubleArray> array;
      array->SetName(key.c_str());
      array->SetNumberOfComponents(static_cast<int>(width));
      for (const auto* e : entries)
        array->InsertNextTuple(e->numbers.data());
      fd->AddArray(array);
      continue;
    }
    vtkNew<vtkStringArray> array;
    array->SetName(key.c_str());
    for (const auto* e : entries)
      array->InsertNextValue(e->text);
    fd->AddArray(array);
  }
}

void AddReference(const dti::TractReference& ref, vtkFieldData* fd)
{
  if (!ref.valid)
    return;
  vtkNew<vtkIntArray> dims;
  dims->SetName("ReferenceDimensions");
  dims->SetNumberOfComponents(3);
  dims->InsertNextTuple3(ref.dimensions[0], ref.dimensions[1], ref.dimensions[2]);
  vtkNew<vtkDoubleArray> size, matrix;
  size->SetName("ReferenceVoxelSize");
  size->SetNumberOfComponents(3);
  size->InsertNextTuple(ref.voxelSize.data());
  matrix->SetName("ReferenceVoxelToRAS");
  matrix->SetNumberOfComponents(16);
  matrix->InsertNextTuple(ref.voxelToRas.data());
  vtkNew<vtkStringArray> order;
  order->SetName("ReferenceVoxelOrder");
  order->InsertNextValue(ref.voxelOrder);
  fd->AddArray(dims);
  fd->AddArray(size);
  fd->AddArray(matrix);
  fd->AddArray(order);
}

std::string StemOf(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}
} // namespace

bool vtkDTITractogramReader::CheckFile(std::string& format)
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No file name: set FileName to a .tck, .trk or .trx file.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return false;
  }
  const std::string path = this->FileName;
  format = dti::TractogramFormatOf(path);
  if (format.empty())
  {
    vtkErrorMacro("Cannot read '" << path
                                  << "': the name does not end in .tck, .trk or .trx (and it is "
                                     "not a .trx directory with a header.json).");
    this->SetErrorCode(vtkErrorCode::UnrecognizedFileTypeError);
    return false;
  }
  // The output holds about the file's points plus a third for the connectivity: refused
  // before anything is read when that cannot fit (the parsers check their own columns too).
  std::string error;
  struct stat info;
  const double fileBytes = ::stat(path.c_str(), &info) == 0 ? double(info.st_size) : 0.0;
  if (!dtivtk::FitsMemoryBudget(fileBytes * 4.0 / 3.0, "reading " + path, error))
  {
    vtkErrorMacro("Cannot read '" << path << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return false;
  }
  return true;
}

int vtkDTITractogramReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  output->Initialize();
  this->SetErrorCode(vtkErrorCode::NoError);
  std::string format, error;
  if (!this->CheckFile(format))
    return 1;
  const std::string path = this->FileName;
  std::vector<std::string> warnings;
  dti::TractReadOptions options;
  options.memoryLimit = dtivtk::MemoryBudget();
  options.warnings = &warnings;
  options.progress = [this](double done) {
    this->UpdateProgress(0.9 * done);
    return !this->GetAbortExecute();
  };
  dti::Tractogram t;
  bool ok = format == "tck" ? dti::ReadTck(path, t, error, options)
    : format == "trk"       ? dti::ReadTrk(path, t, error, options)
                            : dti::ReadTrx(path, t, error, options);
  for (std::size_t w = 0; w < warnings.size() && w < 10; ++w)
    vtkWarningMacro(<< warnings[w]);
  if (!ok)
  {
    if (error != "aborted")
    {
      vtkErrorMacro("Cannot read the tractogram '" << path << "': " << error << ".");
      this->SetErrorCode(vtkErrorCode::FileFormatError);
    }
    return 1;
  }
  dti::TractArray tsf;
  if (!this->ReadScalars(path, format, t, tsf, options))
    return 1;
  try
  {
    vtkNew<vtkPolyData> fibers;
    if (!this->Assemble(t, tsf, fibers, error))
    {
      vtkErrorMacro("Cannot read the tractogram '" << path << "': " << error << ".");
      this->SetErrorCode(vtkErrorCode::FileFormatError);
      return 1;
    }
    vtkNew<vtkStringArray> formatArray;
    formatArray->SetName("TractogramFormat");
    formatArray->InsertNextValue(format);
    fibers->GetFieldData()->AddArray(formatArray);
    output->ShallowCopy(fibers);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Not enough memory for the lines of '" << path << "' ("
                                                         << t.Vertices() << " points).");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return 1;
  }
  this->UpdateProgress(1.0);
  return 1;
}

bool vtkDTITractogramReader::ReadScalars(const std::string& path, const std::string& format,
  const dti::Tractogram& t, dti::TractArray& tsf, dti::TractReadOptions& options)
{
  if (!this->ScalarFileName || !*this->ScalarFileName)
    return true;
  if (format != "tck")
  {
    vtkWarningMacro("ScalarFileName is for .tck files; '" << path << "' is a ." << format
                                                          << ": the .tsf is not read.");
    return true;
  }
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  std::string error;
  if (!dti::ReadTsf(this->ScalarFileName, t, tsf, error, options))
  {
    if (error != "aborted")
    {
      vtkErrorMacro("Cannot read the track scalar file '" << this->ScalarFileName << "' of '"
                                                          << path << "': " << error << ".");
      this->SetErrorCode(vtkErrorCode::FileFormatError);
    }
    return false;
  }
  for (std::size_t w = 0; w < warnings.size() && w < 10; ++w)
    vtkWarningMacro(<< warnings[w]);
  tsf.name = StemOf(this->ScalarFileName);
  return true;
}

bool vtkDTITractogramReader::Assemble(
  dti::Tractogram& t, dti::TractArray& tsf, vtkPolyData* fibers, std::string& error)
{
  const std::size_t n = t.Streamlines(), vertices = t.Vertices();
  vtkNew<vtkCellArray> lines;
  if (!MakeLines(t, lines, error))
    return false;
  vtkNew<vtkPoints> points;
  points->SetData(Adopt(t.positions));
  fibers->SetPoints(points);
  fibers->SetLines(lines);
  vtkNew<vtkTypeInt64Array> fiberId;
  fiberId->SetName("FiberId");
  dtivtk::AllocateTuples(fiberId, static_cast<vtkIdType>(n));
  for (std::size_t s = 0; s < n; ++s)
    fiberId->SetValue(static_cast<vtkIdType>(s), static_cast<vtkTypeInt64>(s));
  fibers->GetCellData()->AddArray(fiberId);
  for (dti::TractArray& a : t.pointData)
  {
    if (a.Tuples() != vertices)
    {
      error = "point array '" + a.name + "' has " + std::to_string(a.Tuples()) +
        " tuples for " + std::to_string(vertices) + " points";
      return false;
    }
    fibers->GetPointData()->AddArray(Adopt(a));
  }
  if (tsf.Tuples() == vertices && !tsf.name.empty())
    fibers->GetPointData()->AddArray(Adopt(tsf));
  for (dti::TractArray& a : t.cellData)
  {
    if (a.Tuples() != n)
    {
      error = "cell array '" + a.name + "' has " + std::to_string(a.Tuples()) +
        " tuples for " + std::to_string(n) + " streamlines";
      return false;
    }
    fibers->GetCellData()->AddArray(Adopt(a));
  }
  for (const dti::TractGroup& g : t.groups)
  {
    vtkNew<vtkUnsignedCharArray> member;
    member->SetName(("group_" + g.name).c_str());
    dtivtk::AllocateTuples(member, static_cast<vtkIdType>(n));
    std::memset(member->GetPointer(0), 0, n);
    for (std::size_t i = 0; i < g.members.Size(); ++i)
    {
      if (g.members[i] >= n)
      {
        error = "group '" + g.name + "' names streamline " + std::to_string(g.members[i]) +
          " of " + std::to_string(n);
        return false;
      }
      member->SetValue(g.members[i], 1);
    }
    fibers->GetCellData()->AddArray(member);
  }
  AddHeader(t, fibers->GetFieldData());
  AddReference(t.reference, fibers->GetFieldData());
  return true;
}

void vtkDTITractogramReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "ScalarFileName: " << (this->ScalarFileName ? this->ScalarFileName : "(none)")
     << "\n";
}
