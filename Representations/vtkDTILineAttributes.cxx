#include "vtkDTILineAttributes.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkDTILineAttributes);

namespace
{
bool IsFinite(const double p[3])
{
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

double Distance(const double a[3], const double b[3])
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
    (a[2] - b[2]) * (a[2] - b[2]));
}

// Unit tangents of one fiber (points p[0..n-1]) by central differences. Repeated points would
// give zero differences, so each side looks for the nearest point that is distinct.
void FiberTangents(const std::vector<double>& p, vtkIdType n, float* out)
{
  auto at = [&](vtkIdType i) { return &p[3 * i]; };
  for (vtkIdType i = 0; i < n; ++i)
  {
    vtkIdType before = i;
    while (before > 0 && Distance(at(before), at(i)) == 0.0)
    {
      --before;
    }
    vtkIdType after = i;
    while (after < n - 1 && Distance(at(after), at(i)) == 0.0)
    {
      ++after;
    }
    double d[3] = { at(after)[0] - at(before)[0], at(after)[1] - at(before)[1],
      at(after)[2] - at(before)[2] };
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int c = 0; c < 3; ++c)
    {
      out[3 * i + c] = length > 0.0 ? static_cast<float>(d[c] / length) : 0.0f;
    }
  }
}
// The input's fibers: its line and polyline cells with at least 2 points, all finite.
struct FiberSelection
{
  std::vector<vtkIdType> cells;
  vtkIdType points = 0;        ///< points of the selected cells
  vtkIdType skippedCells = 0;  ///< cells that are not lines
  vtkIdType skippedFibers = 0; ///< lines with < 2 points or a NaN/Inf point
};

FiberSelection SelectFibers(vtkDataSet* input)
{
  FiberSelection selection;
  vtkNew<vtkIdList> ids;
  double p[3];
  const vtkIdType numberOfCells = input->GetNumberOfCells();
  for (vtkIdType c = 0; c < numberOfCells; ++c)
  {
    const int type = input->GetCellType(c);
    if (type != VTK_LINE && type != VTK_POLY_LINE)
    {
      ++selection.skippedCells;
      continue;
    }
    input->GetCellPoints(c, ids);
    bool finite = ids->GetNumberOfIds() >= 2;
    for (vtkIdType i = 0; finite && i < ids->GetNumberOfIds(); ++i)
    {
      input->GetPoint(ids->GetId(i), p);
      finite = IsFinite(p);
    }
    if (!finite)
    {
      ++selection.skippedFibers;
      continue;
    }
    selection.cells.push_back(c);
    selection.points += ids->GetNumberOfIds();
  }
  return selection;
}

// The output's own arrays (beside the input's, copied along), sized for the selected fibers.
struct LineArrays
{
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkIdTypeArray> originalPointIds, originalCellIds;
  vtkNew<vtkFloatArray> tangents, fiberIds; ///< used only when switched on
  std::vector<double> segmentLengths;       ///< with the fiber ids
  bool withTangents = false, withFiberIds = false;

  LineArrays(vtkIdType fibers, vtkIdType points, bool computeTangents, bool computeFiberIds)
    : withTangents(computeTangents)
    , withFiberIds(computeFiberIds)
  {
    this->points->SetDataTypeToFloat();
    this->points->SetNumberOfPoints(points);
    this->lines->AllocateExact(fibers, points);
    this->originalPointIds->SetName("vtkOriginalPointIds");
    this->originalPointIds->SetNumberOfTuples(points);
    this->originalCellIds->SetName("vtkOriginalCellIds");
    this->originalCellIds->SetNumberOfTuples(fibers);
    if (this->withTangents)
    {
      this->tangents->SetName(vtkDTILineAttributes::TangentArrayName());
      this->tangents->SetNumberOfComponents(3);
      this->tangents->SetNumberOfTuples(points);
    }
    if (this->withFiberIds)
    {
      this->fiberIds->SetName(vtkDTILineAttributes::FiberIdArrayName());
      this->fiberIds->SetNumberOfComponents(3);
      this->fiberIds->SetNumberOfTuples(points);
      this->segmentLengths.reserve(static_cast<size_t>(points));
    }
  }
};

// Fiber f's ids on its n vertices from `first` on, and its segments' lengths.
void WriteFiberIds(LineArrays& out, std::size_t f, const std::vector<double>& fiberPoints,
  vtkIdType first, vtkIdType n)
{
  const auto id = static_cast<unsigned long long>(f);
  float* ids = out.fiberIds->GetPointer(3 * first);
  for (vtkIdType i = 0; i < n; ++i)
  {
    ids[3 * i + 0] = static_cast<float>(id & 0xffffu);
    ids[3 * i + 1] = static_cast<float>((id >> 16) & 0xffffu);
    // Indices above 2^24 would lose exactness in a float: no fiber is that long.
    ids[3 * i + 2] = static_cast<float>(std::min<vtkIdType>(i, (1 << 24) - 1));
    if (i > 0)
    {
      out.segmentLengths.push_back(Distance(&fiberPoints[3 * (i - 1)], &fiberPoints[3 * i]));
    }
  }
}

// A low percentile rather than the minimum: one duplicated point must not make every segment
// of the data count as a neighbour.
double TypicalSegmentLength(std::vector<double>& lengths)
{
  if (lengths.empty())
  {
    return 0.0;
  }
  auto nth = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 10);
  std::nth_element(lengths.begin(), nth, lengths.end());
  return *nth;
}

// Moves the arrays into `output`.
void Finish(LineArrays& arrays, vtkIdType points, vtkPolyData* output)
{
  arrays.points->SetNumberOfPoints(points);
  output->SetPoints(arrays.points);
  output->SetLines(arrays.lines);
  vtkPointData* outPD = output->GetPointData();
  // The copied attributes must not steer the mapper: input normals would switch VTK's own
  // lighting on, input tangents would become its "tangentMC" attribute.
  outPD->SetActiveAttribute(-1, vtkDataSetAttributes::NORMALS);
  outPD->SetActiveAttribute(-1, vtkDataSetAttributes::TANGENTS);
  outPD->AddArray(arrays.originalPointIds);
  output->GetCellData()->AddArray(arrays.originalCellIds);
  if (arrays.withTangents)
  {
    outPD->AddArray(arrays.tangents);
  }
  if (arrays.withFiberIds)
  {
    outPD->AddArray(arrays.fiberIds);
    vtkNew<vtkDoubleArray> length;
    length->SetName(vtkDTILineAttributes::SegmentLengthArrayName());
    length->InsertNextValue(TypicalSegmentLength(arrays.segmentLengths));
    output->GetFieldData()->AddArray(length);
  }
}
} // namespace

int vtkDTILineAttributes::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1); // nothing delivered yet: empty output
  return 1;
}

int vtkDTILineAttributes::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!output)
  {
    return 1;
  }
  if (!input)
  {
    output->Initialize();
    return 1;
  }

  const FiberSelection fibers = SelectFibers(input);
  if (fibers.skippedCells || fibers.skippedFibers)
  {
    vtkWarningMacro(<< "Illuminated lines draw line and polyline cells only: left out "
                    << fibers.skippedCells << " other cells and " << fibers.skippedFibers
                    << " fibers with fewer than 2 points or a NaN/Inf coordinate.");
  }
  const auto fiberCount = static_cast<vtkIdType>(fibers.cells.size());
  LineArrays arrays(fiberCount, fibers.points, this->ComputeTangents, this->ComputeFiberIds);
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  vtkCellData* outCD = output->GetCellData();
  outPD->CopyAllocate(inPD, fibers.points);
  outCD->CopyAllocate(input->GetCellData(), fiberCount);

  // One fiber at a time: its points (unshared), the input's arrays, tangents and ids.
  vtkNew<vtkIdList> ids;
  std::vector<double> fiberPoints;
  vtkIdType next = 0;
  const vtkIdType progressStep = std::max<vtkIdType>(1, fiberCount / 20);
  for (vtkIdType f = 0; f < fiberCount; ++f)
  {
    if (f % progressStep == 0)
    {
      this->UpdateProgress(static_cast<double>(f) / static_cast<double>(fiberCount));
      if (this->CheckAbort())
      {
        break;
      }
    }
    const vtkIdType cell = fibers.cells[static_cast<std::size_t>(f)];
    input->GetCellPoints(cell, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    fiberPoints.resize(static_cast<size_t>(3 * n));
    arrays.lines->InsertNextCell(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      input->GetPoint(ids->GetId(i), &fiberPoints[3 * i]);
      arrays.points->SetPoint(next + i, &fiberPoints[3 * i]);
      outPD->CopyData(inPD, ids->GetId(i), next + i);
      arrays.originalPointIds->SetValue(next + i, ids->GetId(i));
      arrays.lines->InsertCellPoint(next + i);
    }
    outCD->CopyData(input->GetCellData(), cell, f);
    arrays.originalCellIds->SetValue(f, cell);
    if (arrays.withTangents)
    {
      FiberTangents(fiberPoints, n, arrays.tangents->GetPointer(3 * next));
    }
    if (arrays.withFiberIds)
    {
      WriteFiberIds(arrays, static_cast<std::size_t>(f), fiberPoints, next, n);
    }
    next += n;
  }
  Finish(arrays, next, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkDTILineAttributes::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ComputeTangents: " << this->ComputeTangents << "\n";
  os << indent << "ComputeFiberIds: " << this->ComputeFiberIds << "\n";
}
