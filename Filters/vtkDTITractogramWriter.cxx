#include "vtkDTITractogramWriter.h"

#include "DTITractogram.h"
#include "vtkDTIMemoryBudget.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <cstdio>
#include <cstdlib>

vtkStandardNewMacro(vtkDTITractogramWriter);

vtkDTITractogramWriter::vtkDTITractogramWriter()
{
  this->SetReferenceVoxelOrder("RAS");
}

vtkDTITractogramWriter::~vtkDTITractogramWriter()
{
  this->SetFileName(nullptr);
  this->SetReferenceVoxelOrder(nullptr);
}

void vtkDTITractogramWriter::SetReferenceVoxelToRAS(const double matrix[16])
{
  if (!std::equal(matrix, matrix + 16, this->ReferenceVoxelToRAS))
  {
    std::copy(matrix, matrix + 16, this->ReferenceVoxelToRAS);
    this->Modified();
  }
}

vtkPolyData* vtkDTITractogramWriter::GetInput()
{
  return vtkPolyData::SafeDownCast(this->Superclass::GetInput());
}

int vtkDTITractogramWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

namespace
{
using dti::TractValueType;

bool TractTypeOf(int vtkType, TractValueType& type)
{
  switch (vtkType)
  {
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
      type = TractValueType::Int8;
      return true;
    case VTK_UNSIGNED_CHAR:
      type = TractValueType::UInt8;
      return true;
    case VTK_SHORT:
      type = TractValueType::Int16;
      return true;
    case VTK_UNSIGNED_SHORT:
      type = TractValueType::UInt16;
      return true;
    case VTK_INT:
      type = TractValueType::Int32;
      return true;
    case VTK_UNSIGNED_INT:
      type = TractValueType::UInt32;
      return true;
    case VTK_LONG:
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      type = TractValueType::Int64;
      return true;
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG:
      type = TractValueType::UInt64;
      return true;
    case VTK_FLOAT:
      type = TractValueType::Float32;
      return true;
    case VTK_DOUBLE:
      type = TractValueType::Float64;
      return true;
    default:
      return false;
  }
}

// Stores `value` as `type` at `at`.
void Store(unsigned char* at, TractValueType type, double value)
{
  auto put = [at](auto v) { std::memcpy(at, &v, sizeof(v)); };
  switch (type)
  {
    case TractValueType::Int8:
      return put(static_cast<std::int8_t>(value));
    case TractValueType::UInt8:
      return put(static_cast<std::uint8_t>(value));
    case TractValueType::Int16:
      return put(static_cast<std::int16_t>(value));
    case TractValueType::UInt16:
      return put(static_cast<std::uint16_t>(value));
    case TractValueType::Int32:
      return put(static_cast<std::int32_t>(value));
    case TractValueType::UInt32:
      return put(static_cast<std::uint32_t>(value));
    case TractValueType::Int64:
      return put(static_cast<std::int64_t>(value));
    case TractValueType::UInt64:
      return put(static_cast<std::uint64_t>(value));
    case TractValueType::Float32:
      return put(static_cast<float>(value));
    case TractValueType::Float64:
      return put(value);
  }
}

// The tuples `ids` of `source` (all components) as a TractArray of `type`; throws
// std::bad_alloc when the memory is not there.
dti::TractArray Gather(vtkDataArray* source, TractValueType type, const std::vector<vtkIdType>& ids)
{
  dti::TractArray out;
  out.name = source->GetName() ? source->GetName() : "";
  out.components = source->GetNumberOfComponents();
  out.type = type;
  const std::size_t width = dti::SizeOf(type), comps = static_cast<std::size_t>(out.components);
  if (!out.bytes.ReserveExactly(ids.size() * comps * width))
    throw std::bad_alloc();
  unsigned char* at = out.bytes.Data();
  const bool sameFloat = (type == TractValueType::Float32 && source->GetDataType() == VTK_FLOAT) ||
    (type == TractValueType::Float64 && source->GetDataType() == VTK_DOUBLE);
  for (vtkIdType id : ids)
  {
    if (sameFloat) // bit for bit, NaN payloads included
      std::memcpy(at, source->GetVoidPointer(id * out.components), comps * width);
    else
      for (std::size_t c = 0; c < comps; ++c)
        Store(at + c * width, type, source->GetComponent(id, static_cast<int>(c)));
    at += comps * width;
  }
  out.bytes.Resize(ids.size() * comps * width);
  return out;
}

bool OwnArray(const char* name)
{
  return name && std::strncmp(name, "Reference", 9) == 0;
}

// The shortest of %.15g and %.17g that reads back as `v` (0.100000001 stays 0.100000001).
std::string ShortestText(double v)
{
  char text[40];
  std::snprintf(text, sizeof(text), "%.15g", v);
  if (std::strtod(text, nullptr) != v)
    std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

// The header keys of a .tck read by vtkDTITractogramReader, back from the field data.
void HeaderFromFieldData(vtkFieldData* fd, dti::Tractogram& t)
{
  vtkStringArray* format = vtkStringArray::SafeDownCast(fd->GetAbstractArray("TractogramFormat"));
  if (!format || format->GetNumberOfValues() != 1 || format->GetValue(0) != "tck")
    return;
  for (int a = 0; a < fd->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = fd->GetAbstractArray(a);
    const char* name = array ? array->GetName() : nullptr;
    if (!name || !*name || OwnArray(name) || std::strcmp(name, "TractogramFormat") == 0)
      continue;
    if (auto* s = vtkStringArray::SafeDownCast(array))
    {
      for (vtkIdType i = 0; i < s->GetNumberOfValues(); ++i)
        t.header.push_back({ name, s->GetValue(i), {} });
    }
    else if (auto* d = vtkDataArray::SafeDownCast(array))
    {
      for (vtkIdType i = 0; i < d->GetNumberOfTuples(); ++i)
      {
        dti::TractHeaderEntry entry{ name, "", {} };
        for (int c = 0; c < d->GetNumberOfComponents(); ++c)
        {
          entry.numbers.push_back(d->GetComponent(i, c));
          entry.text += (c ? " " : "") + ShortestText(entry.numbers.back());
        }
        t.header.push_back(entry);
      }
    }
  }
}

// The input's reference (field data of a .trk / .trx read), if it has one.
bool ReferenceFromFieldData(vtkFieldData* fd, dti::TractReference& ref)
{
  vtkDataArray* dims = fd->GetArray("ReferenceDimensions");
  vtkDataArray* size = fd->GetArray("ReferenceVoxelSize");
  vtkDataArray* matrix = fd->GetArray("ReferenceVoxelToRAS");
  auto* order = vtkStringArray::SafeDownCast(fd->GetAbstractArray("ReferenceVoxelOrder"));
  if (!dims || !size || !matrix || !order || dims->GetNumberOfComponents() != 3 ||
    size->GetNumberOfComponents() != 3 || matrix->GetNumberOfComponents() != 16 ||
    dims->GetNumberOfTuples() < 1 || size->GetNumberOfTuples() < 1 ||
    matrix->GetNumberOfTuples() < 1 || order->GetNumberOfValues() < 1)
    return false;
  for (int i = 0; i < 3; ++i)
  {
    ref.dimensions[i] = static_cast<int>(dims->GetComponent(0, i));
    ref.voxelSize[i] = size->GetComponent(0, i);
  }
  for (int i = 0; i < 16; ++i)
    ref.voxelToRas[i] = matrix->GetComponent(0, i);
  ref.voxelOrder = order->GetValue(0);
  ref.valid = true;
  return true;
}

// 1 mm RAS voxels whose corner is the floor of the lowest point: voxmm = p - floor(min), which
// is exact in float32 where the coordinates are >= 0 (see docs/tractogram-formats.md).
bool ReferenceFromBounds(const double bounds[6], dti::TractReference& ref, std::string& error)
{
  ref = dti::TractReference();
  ref.valid = true;
  for (int i = 0; i < 3; ++i)
  {
    const bool empty = !(bounds[2 * i] <= bounds[2 * i + 1]);
    const double low = empty ? 0.0 : std::floor(bounds[2 * i]);
    const double extent = empty ? 1.0 : std::floor(bounds[2 * i + 1] - low) + 1.0;
    if (extent > std::numeric_limits<std::int16_t>::max())
    {
      error = "the fibers span " + std::to_string(extent) +
        " mm, more than the 32767 voxels of 1 mm a .trk grid holds: set ReferenceDimensions, "
        "ReferenceVoxelSize and ReferenceVoxelToRAS";
      return false;
    }
    ref.dimensions[i] = static_cast<int>(extent);
    ref.voxelToRas[4 * i + 3] = low + 0.5; // the centre of voxel 0
  }
  return true;
}
} // namespace

namespace
{
// The point ids of every line cell in order (their offsets into t.offsets) and the lines' cell
// ids. Throws std::bad_alloc.
void LineIds(vtkPolyData* input, dti::Tractogram& t, std::vector<vtkIdType>& pointIds,
  std::vector<vtkIdType>& cellIds)
{
  vtkCellArray* lines = input->GetLines();
  const vtkIdType nLines = lines ? lines->GetNumberOfCells() : 0;
  pointIds.reserve(lines ? static_cast<std::size_t>(lines->GetNumberOfConnectivityIds()) : 0);
  cellIds.reserve(static_cast<std::size_t>(nLines));
  if (!t.offsets.ReserveExactly(static_cast<std::size_t>(nLines) + 1) || !t.offsets.Push(0))
    throw std::bad_alloc();
  const vtkIdType firstLine = input->GetNumberOfVerts();
  if (lines)
  {
    auto it = vtk::TakeSmartPointer(lines->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n;
      const vtkIdType* ids;
      it->GetCurrentCell(n, ids);
      pointIds.insert(pointIds.end(), ids, ids + n);
      cellIds.push_back(firstLine + it->GetCurrentCellId());
      t.offsets.Push(pointIds.size());
    }
  }
}

// The streamlines of `input`: every line cell's points in order, its point and cell arrays
// (FiberId and group_ arrays aside; all float32 for .trk). Throws std::bad_alloc.
void Collect(vtkPolyData* input, const std::string& format, dti::Tractogram& t,
  std::vector<std::string>& skipped)
{
  std::vector<vtkIdType> pointIds, cellIds;
  LineIds(input, t, pointIds, cellIds);
  vtkDataArray* points = input->GetPoints() ? input->GetPoints()->GetData() : nullptr;
  const bool single = !points || points->GetDataType() == VTK_FLOAT;
  if (points)
    t.positions = Gather(points, single ? TractValueType::Float32 : TractValueType::Float64, pointIds);
  else
    t.positions.type = TractValueType::Float32;
  t.positions.name = "Points";
  t.positions.components = 3;
  const bool trk = format == "trk";
  for (int a = 0; a < input->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = input->GetPointData()->GetArray(a);
    TractValueType type;
    if (!array || !array->GetName() || !TractTypeOf(array->GetDataType(), type))
      continue;
    t.pointData.push_back(Gather(array, trk ? TractValueType::Float32 : type, pointIds));
  }
  for (int a = 0; a < input->GetCellData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = input->GetCellData()->GetArray(a);
    TractValueType type;
    const char* name = array ? array->GetName() : nullptr;
    if (!name || !TractTypeOf(array->GetDataType(), type) || std::strcmp(name, "FiberId") == 0)
      continue;
    if (std::strncmp(name, "group_", 6) == 0 && array->GetNumberOfComponents() == 1)
    {
      if (format != "trx")
      {
        skipped.push_back(name);
        continue;
      }
      dti::TractGroup group;
      group.name = name + 6;
      for (std::size_t s = 0; s < cellIds.size(); ++s)
        if (array->GetComponent(cellIds[s], 0) != 0 && !group.members.Push(static_cast<std::uint32_t>(s)))
          throw std::bad_alloc();
      t.groups.push_back(std::move(group));
      continue;
    }
    t.cellData.push_back(Gather(array, trk ? TractValueType::Float32 : type, cellIds));
  }
}

// .trk holds ten named scalars and ten properties, names of 20 bytes with their width.
void FitTrkNames(std::vector<dti::TractArray>& arrays, const char* what,
  std::vector<std::string>& notes)
{
  if (arrays.size() > 10)
  {
    notes.push_back(std::to_string(arrays.size() - 10) + " " + what +
      " beyond the ten a .trk names are not written");
    arrays.resize(10);
  }
  for (dti::TractArray& a : arrays)
  {
    const std::size_t room = a.components > 1 ? 19 - std::to_string(a.components).size() : 20;
    if (a.name.size() > room)
    {
      notes.push_back(std::string(what) + " '" + a.name + "' written as '" +
        a.name.substr(0, room) + "' (a .trk name holds 20 bytes)");
      a.name.resize(room);
    }
  }
}
} // namespace

void vtkDTITractogramWriter::WriteData()
{
  this->SetErrorCode(vtkErrorCode::NoError);
  vtkPolyData* input = this->GetInput();
  const std::string path = this->FileName ? this->FileName : "";
  const std::string format = path.empty() ? "" : dti::TractogramFormatOf(path);
  if (!input || format.empty())
  {
    vtkErrorMacro(<< (input ? "Cannot write '" + path +
                        "': expected a file name ending in .tck, .trk or .trx."
                            : std::string("No input polydata to write.")));
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  const vtkIdType others =
    input->GetNumberOfVerts() + input->GetNumberOfPolys() + input->GetNumberOfStrips();
  if (others > 0)
    vtkWarningMacro("Writing '" << path << "': " << others
                                << " cells that are not lines (vertices, polygons, strips) "
                                   "are skipped.");
  std::string error;
  const double bytes = 36.0 * input->GetNumberOfPoints() + 16.0 * input->GetNumberOfCells();
  if (!dtivtk::FitsMemoryBudget(bytes, "writing " + path, error))
  {
    vtkErrorMacro("Cannot write '" << path << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return;
  }
  dti::Tractogram t;
  std::vector<std::string> notes;
  try
  {
    Collect(input, format, t, notes);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Cannot write '" << path << "': not enough memory to gather the "
                                   << input->GetNumberOfPoints() << " points.");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return;
  }
  for (const std::string& name : notes)
    vtkWarningMacro("Writing '" << path << "': the cell array '" << name
                                << "' (a .trx group) is not written to a ." << format << ".");
  if (!this->Prepare(input, format, t, error) || !this->WriteAs(format, path, t, error))
  {
    vtkErrorMacro("Cannot write the tractogram '" << path << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
  }
}

bool vtkDTITractogramWriter::Prepare(
  vtkPolyData* input, const std::string& format, dti::Tractogram& t, std::string& error)
{
  if (format == "tck")
  {
    HeaderFromFieldData(input->GetFieldData(), t);
    if (t.positions.type == TractValueType::Float64)
      vtkWarningMacro("Writing '" << this->FileName
                                  << "': the points are double, a .tck holds float32: rounded.");
    return true;
  }
  dti::TractReference& ref = t.reference;
  const int* dims = this->ReferenceDimensions;
  if (dims[0] > 0 && dims[1] > 0 && dims[2] > 0)
  {
    ref.valid = true;
    for (int i = 0; i < 3; ++i)
    {
      ref.dimensions[i] = dims[i];
      ref.voxelSize[i] = this->ReferenceVoxelSize[i];
    }
    std::copy(this->ReferenceVoxelToRAS, this->ReferenceVoxelToRAS + 16, ref.voxelToRas.begin());
    ref.voxelOrder = this->ReferenceVoxelOrder ? this->ReferenceVoxelOrder : "RAS";
  }
  else if (!ReferenceFromFieldData(input->GetFieldData(), ref))
  {
    double bounds[6];
    input->GetBounds(bounds);
    if (!ReferenceFromBounds(bounds, ref, error))
      return false;
  }
  if (format == "trk")
  {
    std::vector<std::string> notes;
    FitTrkNames(t.pointData, "point array", notes);
    FitTrkNames(t.cellData, "cell array", notes);
    for (const std::string& note : notes)
      vtkWarningMacro("Writing '" << this->FileName << "': " << note << ".");
  }
  return true;
}

bool vtkDTITractogramWriter::WriteAs(
  const std::string& format, const std::string& path, dti::Tractogram& t, std::string& error)
{
  dti::TractWriteOptions options;
  options.offsets64 = this->Offsets64 != 0;
  options.pointDataAsTsf = this->WritePointArraysAsTsf != 0;
  if (format == "trk")
    return dti::WriteTrk(path, t, error, options);
  if (format == "trx")
    return dti::WriteTrx(path, t, error, options);
  if (!dti::WriteTck(path, t, error, options))
    return false;
  if (!this->WritePointArraysAsTsf)
    return true;
  const std::string stem = path.substr(0, path.size() - 4);
  for (const dti::TractArray& a : t.pointData)
  {
    if (a.components != 1)
    {
      vtkWarningMacro("Writing '" << path << "': the point array '" << a.name << "' has "
                                  << a.components
                                  << " components, a .tsf one value a vertex: not written.");
      continue;
    }
    if (!dti::WriteTsf(stem + "_" + a.name + ".tsf", t, a, error))
      return false;
  }
  return true;
}

void vtkDTITractogramWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "WritePointArraysAsTsf: " << this->WritePointArraysAsTsf << "\n";
  os << indent << "Offsets64: " << this->Offsets64 << "\n";
  os << indent << "ReferenceDimensions: " << this->ReferenceDimensions[0] << " "
     << this->ReferenceDimensions[1] << " " << this->ReferenceDimensions[2] << "\n";
  os << indent << "ReferenceVoxelOrder: "
     << (this->ReferenceVoxelOrder ? this->ReferenceVoxelOrder : "(none)") << "\n";
}
