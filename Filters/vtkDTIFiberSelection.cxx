#include "vtkDTIFiberSelection.h"

#include "DTIRegion.h"
#include "vtkDTIArrayMemory.h"
#include "vtkDTIFiberSelectionCopy.h"
#include "vtkDTIFiberSelectionRegions.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkImplicitFunction.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>

#include <algorithm>
#include <atomic>
#include <new>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkDTIFiberSelection);
vtkCxxSetObjectMacro(vtkDTIFiberSelection, IncludeRegion, vtkImplicitFunction);
vtkCxxSetObjectMacro(vtkDTIFiberSelection, ExcludeRegion, vtkImplicitFunction);
vtkCxxSetObjectMacro(vtkDTIFiberSelection, EndRegion, vtkImplicitFunction);

namespace
{
using dtivtk::selection::AppendRun;
using dtivtk::selection::TupleRun;

// Whether the fiber's point ids are first, first + 1, ... (as DTI Fiber Tracking and the
// tractogram readers write them): then its points are read in place.
template <typename Id>
bool Contiguous(const Id* ids, vtkIdType count)
{
  for (vtkIdType j = 1; j < count; ++j)
  {
    if (ids[j] != ids[0] + j)
    {
      return false;
    }
  }
  return true;
}

// Each fiber's verdict, written to keep[fiber]: a pure function of its points and the regions.
template <typename Point, typename Id>
struct SelectWork
{
  const Point* Xyz;
  vtkIdType NumberOfPoints;
  const Id* Offsets;
  const Id* Connectivity;
  const dti::RegionSet& Regions;
  bool Invert;
  unsigned char* Keep;
  vtkSMPThreadLocal<std::vector<Point>>& Scratch;
  std::atomic<vtkIdType>& BadFibers;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    std::vector<Point>& gathered = this->Scratch.Local();
    for (vtkIdType f = begin; f < end; ++f)
    {
      const vtkIdType count = this->Offsets[f + 1] - this->Offsets[f];
      const Id* ids = this->Connectivity + this->Offsets[f];
      const Point* xyz = nullptr;
      if (count > 0 && ids[0] >= 0 && ids[0] + count <= this->NumberOfPoints &&
        Contiguous(ids, count))
      {
        xyz = this->Xyz + 3 * static_cast<vtkIdType>(ids[0]);
      }
      else if (!this->Gather(ids, count, gathered))
      {
        this->Keep[f] = 0;
        ++this->BadFibers;
        continue;
      }
      else
      {
        xyz = gathered.data();
      }
      const bool chosen = dti::Select(this->Regions, xyz, static_cast<std::size_t>(count));
      this->Keep[f] = chosen != this->Invert ? 1 : 0;
    }
  }

  bool Gather(const Id* ids, vtkIdType count, std::vector<Point>& out) const
  {
    out.resize(3 * static_cast<std::size_t>(count));
    for (vtkIdType j = 0; j < count; ++j)
    {
      if (ids[j] < 0 || ids[j] >= this->NumberOfPoints)
      {
        return false;
      }
      std::copy_n(this->Xyz + 3 * static_cast<vtkIdType>(ids[j]), 3, out.data() + 3 * j);
    }
    return true;
  }
};

// Calls work(offsets, connectivity) with the cell array's own id storage (32 or 64 bits).
template <typename Work>
void WithLineIds(vtkCellArray* lines, Work&& work)
{
  if (lines->IsStorage64Bit())
    work(lines->GetOffsetsArray64()->GetPointer(0), lines->GetConnectivityArray64()->GetPointer(0));
  else
    work(lines->GetOffsetsArray32()->GetPointer(0), lines->GetConnectivityArray32()->GetPointer(0));
}

// The source point runs and cell runs of the kept fibers, and their lengths, in input order.
template <typename Id>
void CollectRuns(const Id* offsets, const Id* connectivity, const std::vector<unsigned char>& keep,
  vtkIdType firstLineId, std::vector<TupleRun>& points, std::vector<TupleRun>& cells,
  std::vector<vtkIdType>& lengths)
{
  for (std::size_t f = 0; f < keep.size(); ++f)
  {
    if (!keep[f])
      continue;
    const vtkIdType count = offsets[f + 1] - offsets[f];
    const Id* ids = connectivity + offsets[f];
    if (count > 0 && Contiguous(ids, count))
      AppendRun(points, ids[0], count);
    else
      for (vtkIdType j = 0; j < count; ++j)
        AppendRun(points, ids[j], 1);
    AppendRun(cells, firstLineId + static_cast<vtkIdType>(f), 1);
    lengths.push_back(count);
  }
}

// Lines of the given lengths over points 0, 1, 2, ... (each fiber its own points), with ids in
// IdArray's type (32 bits while they fit, as DTI Fiber Tracking writes them).
template <typename IdArray>
vtkSmartPointer<vtkCellArray> OwnPointLines(const std::vector<vtkIdType>& lengths, vtkIdType total)
{
  using Id = typename IdArray::ValueType;
  vtkNew<IdArray> offsets, connectivity;
  offsets->SetNumberOfTuples(static_cast<vtkIdType>(lengths.size()) + 1);
  Id* o = offsets->GetPointer(0);
  o[0] = 0;
  for (std::size_t f = 0; f < lengths.size(); ++f)
    o[f + 1] = o[f] + static_cast<Id>(lengths[f]);
  dtivtk::AllocateTuples(connectivity, total); // huge pages; std::bad_alloc when short
  Id* c = connectivity->GetPointer(0);
  vtkSMPTools::For(0, total, [c](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
      c[i] = static_cast<Id>(i);
  });
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  lines->SetData(offsets, connectivity);
  return lines;
}

} // namespace

vtkDTIFiberSelection::vtkDTIFiberSelection()
{
  this->SetNumberOfInputPorts(2);
}

vtkDTIFiberSelection::~vtkDTIFiberSelection()
{
  this->SetIncludeRegion(nullptr);
  this->SetExcludeRegion(nullptr);
  this->SetEndRegion(nullptr);
}

void vtkDTIFiberSelection::SetNumberOfIncludeLabels(int count)
{
  if (count >= 0 && static_cast<std::size_t>(count) != this->IncludeLabels.size())
  {
    this->IncludeLabels.resize(static_cast<std::size_t>(count), 0.0);
    this->Modified();
  }
}

void vtkDTIFiberSelection::SetIncludeLabel(int index, double label)
{
  if (index < 0)
    return;
  if (static_cast<std::size_t>(index) >= this->IncludeLabels.size())
    this->IncludeLabels.resize(static_cast<std::size_t>(index) + 1, 0.0);
  if (!(this->IncludeLabels[index] == label)) // NaN compares unequal: set and re-run
  {
    this->IncludeLabels[index] = label;
    this->Modified();
  }
}

double vtkDTIFiberSelection::GetIncludeLabel(int index) const
{
  return index >= 0 && index < this->GetNumberOfIncludeLabels() ? this->IncludeLabels[index] : 0.0;
}

void vtkDTIFiberSelection::SetNumberOfExcludeLabels(int count)
{
  if (count >= 0 && static_cast<std::size_t>(count) != this->ExcludeLabels.size())
  {
    this->ExcludeLabels.resize(static_cast<std::size_t>(count), 0.0);
    this->Modified();
  }
}

void vtkDTIFiberSelection::SetExcludeLabel(int index, double label)
{
  if (index < 0)
    return;
  if (static_cast<std::size_t>(index) >= this->ExcludeLabels.size())
    this->ExcludeLabels.resize(static_cast<std::size_t>(index) + 1, 0.0);
  if (!(this->ExcludeLabels[index] == label))
  {
    this->ExcludeLabels[index] = label;
    this->Modified();
  }
}

double vtkDTIFiberSelection::GetExcludeLabel(int index) const
{
  return index >= 0 && index < this->GetNumberOfExcludeLabels() ? this->ExcludeLabels[index] : 0.0;
}

vtkMTimeType vtkDTIFiberSelection::GetMTime()
{
  return dtivtk::selection::LatestMTime(
    this->Superclass::GetMTime(), { this->IncludeRegion, this->ExcludeRegion, this->EndRegion });
}

int vtkDTIFiberSelection::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return this->Superclass::FillInputPortInformation(port, info);
}

namespace
{
// The fibers' verdicts over points of type Point, in blocks (progress and abort between them).
template <typename Point>
bool DecideAll(vtkDTIFiberSelection* self, vtkCellArray* lines, const Point* xyz,
  vtkIdType numberOfPoints, const dti::RegionSet& regions, bool invert,
  std::vector<unsigned char>& keep, vtkIdType& badFibers)
{
  const vtkIdType fibers = static_cast<vtkIdType>(keep.size());
  vtkSMPThreadLocal<std::vector<Point>> scratch;
  std::atomic<vtkIdType> bad(0);
  bool aborted = false;
  WithLineIds(lines, [&](const auto* offsets, const auto* connectivity) {
    using Id = std::remove_const_t<std::remove_pointer_t<decltype(offsets)>>;
    const SelectWork<Point, Id> work{ xyz, numberOfPoints, offsets, connectivity, regions, invert,
      keep.data(), scratch, bad };
    const vtkIdType blocks = std::max<vtkIdType>(1, std::min<vtkIdType>(20, fibers / 10000));
    for (vtkIdType b = 0; b < blocks; ++b)
    {
      vtkSMPTools::For(b * fibers / blocks, (b + 1) * fibers / blocks, work);
      self->UpdateProgress(0.9 * static_cast<double>(b + 1) / blocks);
      if (self->CheckAbort())
      {
        aborted = true;
        return;
      }
    }
  });
  badFibers = bad;
  return !aborted;
}

void AddCount(vtkFieldData* field, const char* name, vtkIdType value)
{
  vtkNew<vtkIdTypeArray> count;
  count->SetName(name);
  count->SetNumberOfTuples(1);
  count->SetValue(0, value);
  field->AddArray(count);
}
} // namespace

bool vtkDTIFiberSelection::Decide(
  vtkPolyData* input, const dti::RegionSet& regions, std::vector<unsigned char>& keep)
{
  vtkCellArray* lines = input->GetLines();
  keep.assign(lines ? static_cast<std::size_t>(lines->GetNumberOfCells()) : 0, 0);
  if (keep.empty())
  {
    return true;
  }
  if (regions.Empty()) // every fiber is selected
  {
    std::fill(keep.begin(), keep.end(), this->InvertSelection ? 0 : 1);
    return true;
  }
  vtkPoints* points = input->GetPoints();
  vtkSmartPointer<vtkDataArray> xyz = points ? points->GetData() : nullptr;
  if (!xyz)
  {
    xyz = vtkSmartPointer<vtkFloatArray>::New();
    xyz->SetNumberOfComponents(3);
  }
  else if (!vtkFloatArray::SafeDownCast(xyz) && !vtkDoubleArray::SafeDownCast(xyz))
  {
    auto widened = vtkSmartPointer<vtkDoubleArray>::New(); // points of another type, widened
    widened->DeepCopy(xyz);
    xyz = widened;
  }
  vtkIdType bad = 0;
  const vtkIdType n = xyz->GetNumberOfTuples();
  const bool done = vtkFloatArray::SafeDownCast(xyz)
    ? DecideAll(this, lines, vtkFloatArray::SafeDownCast(xyz)->GetPointer(0), n, regions,
        this->InvertSelection, keep, bad)
    : DecideAll(this, lines, vtkDoubleArray::SafeDownCast(xyz)->GetPointer(0), n, regions,
        this->InvertSelection, keep, bad);
  if (bad > 0)
  {
    vtkErrorMacro(<< bad << " lines refer to point ids outside the input's " << n
                  << " points: the input is not a valid polydata.");
    return false;
  }
  return done;
}

void vtkDTIFiberSelection::Extract(
  vtkPolyData* input, const std::vector<unsigned char>& keep, vtkPolyData* output)
{
  std::vector<TupleRun> pointRuns, cellRuns;
  std::vector<vtkIdType> lengths;
  WithLineIds(input->GetLines(), [&](const auto* offsets, const auto* connectivity) {
    CollectRuns(offsets, connectivity, keep, input->GetNumberOfVerts(), pointRuns, cellRuns,
      lengths);
  });
  const vtkIdType total = dtivtk::selection::TotalOf(pointRuns);
  vtkNew<vtkPoints> points;
  if (input->GetPoints())
  {
    vtkAbstractArray* xyz = dtivtk::selection::NewCopyByRuns(input->GetPoints()->GetData(), pointRuns);
    points->SetData(vtkDataArray::SafeDownCast(xyz));
    xyz->Delete();
  }
  output->SetPoints(points);
  dtivtk::selection::CopyAttributesByRuns(input->GetPointData(), output->GetPointData(), pointRuns);
  dtivtk::selection::CopyAttributesByRuns(input->GetCellData(), output->GetCellData(), cellRuns);
  output->SetLines(total < VTK_INT_MAX ? OwnPointLines<vtkTypeInt32Array>(lengths, total)
                                       : OwnPointLines<vtkTypeInt64Array>(lengths, total));
}

int vtkDTIFiberSelection::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkImageData* labels = vtkImageData::GetData(inputVector[1], 0);
  if (!input || !output)
  {
    vtkErrorMacro("Expected a vtkPolyData on input and output.");
    return 0;
  }
  output->Initialize();
  dti::RegionSet regions;
  std::string why, warning;
  if (!dtivtk::selection::BuildRegionSet(this->IncludeRegion, this->ExcludeRegion,
        this->EndRegion, labels, this->IncludeLabels, this->ExcludeLabels, regions, why, warning))
  {
    vtkErrorMacro("Cannot select fibers: " << why << ".");
    return 0;
  }
  if (!warning.empty())
  {
    vtkWarningMacro(<< warning);
  }
  const vtkIdType others =
    input->GetNumberOfVerts() + input->GetNumberOfPolys() + input->GetNumberOfStrips();
  if (others > 0)
  {
    vtkWarningMacro(<< others << " cells of the input are vertices, polygons or strips, not "
                    << "lines: they are not fibers and are left out of the output.");
  }
  std::vector<unsigned char> keep;
  if (!this->Decide(input, regions, keep))
  {
    output->Initialize(); // aborted, or invalid point ids (reported)
    return 1;
  }
  const vtkIdType fibers = static_cast<vtkIdType>(keep.size());
  const vtkIdType kept = static_cast<vtkIdType>(std::count(keep.begin(), keep.end(), 1));
  if (kept == fibers && others == 0)
  {
    output->ShallowCopy(input); // every fiber, nothing else: the input itself
  }
  else
  {
    try
    {
      this->Extract(input, keep, output);
    }
    catch (const std::bad_alloc&)
    {
      output->Initialize();
      vtkErrorMacro("Not enough memory for the " << kept << " selected fibers' points and "
                                                 << "arrays: the output is empty.");
      return 1;
    }
    output->GetFieldData()->PassData(input->GetFieldData());
  }
  AddCount(output->GetFieldData(), "SelectedCount", kept);
  AddCount(output->GetFieldData(), "RejectedCount", fibers - kept);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkDTIFiberSelection::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const std::pair<const char*, vtkImplicitFunction*> regions[] = { { "IncludeRegion",
                                                                     this->IncludeRegion },
    { "ExcludeRegion", this->ExcludeRegion }, { "EndRegion", this->EndRegion } };
  for (const auto& [name, function] : regions)
  {
    os << indent << name << ": " << (function ? function->GetClassName() : "(none)") << "\n";
  }
  os << indent << "IncludeLabels:";
  for (double label : this->IncludeLabels)
    os << " " << label;
  os << "\n" << indent << "ExcludeLabels:";
  for (double label : this->ExcludeLabels)
    os << " " << label;
  os << "\n" << indent << "InvertSelection: " << this->InvertSelection << "\n";
}
