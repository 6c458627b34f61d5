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

  // First pass: which cells are fibers, and how many points they have in all.
  const vtkIdType numberOfCells = input->GetNumberOfCells();
  std::vector<vtkIdType> fibers;
  vtkIdType numberOfPoints = 0;
  vtkIdType skippedCells = 0;
  vtkIdType skippedFibers = 0;
  vtkNew<vtkIdList> ids;
  double p[3];
  for (vtkIdType c = 0; c < numberOfCells; ++c)
  {
    const int type = input->GetCellType(c);
    if (type != VTK_LINE && type != VTK_POLY_LINE)
    {
      ++skippedCells;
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
      ++skippedFibers;
      continue;
    }
    fibers.push_back(c);
    numberOfPoints += ids->GetNumberOfIds();
  }
  if (skippedCells || skippedFibers)
  {
    vtkWarningMacro(<< "Illuminated lines draw line and polyline cells only: left out "
                    << skippedCells << " other cells and " << skippedFibers
                    << " fibers with fewer than 2 points or a NaN/Inf coordinate.");
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(numberOfPoints);
  vtkNew<vtkCellArray> lines;
  lines->AllocateExact(static_cast<vtkIdType>(fibers.size()), numberOfPoints);

  vtkPointData* outPD = output->GetPointData();
  vtkCellData* outCD = output->GetCellData();
  outPD->CopyAllocate(input->GetPointData(), numberOfPoints);
  outCD->CopyAllocate(input->GetCellData(), static_cast<vtkIdType>(fibers.size()));

  vtkNew<vtkIdTypeArray> originalPointIds;
  originalPointIds->SetName("vtkOriginalPointIds");
  originalPointIds->SetNumberOfTuples(numberOfPoints);
  vtkNew<vtkIdTypeArray> originalCellIds;
  originalCellIds->SetName("vtkOriginalCellIds");
  originalCellIds->SetNumberOfTuples(static_cast<vtkIdType>(fibers.size()));

  vtkNew<vtkFloatArray> tangents;
  if (this->ComputeTangents)
  {
    tangents->SetName(TangentArrayName());
    tangents->SetNumberOfComponents(3);
    tangents->SetNumberOfTuples(numberOfPoints);
  }
  vtkNew<vtkFloatArray> fiberIds;
  std::vector<double> segmentLengths;
  if (this->ComputeFiberIds)
  {
    fiberIds->SetName(FiberIdArrayName());
    fiberIds->SetNumberOfComponents(3);
    fiberIds->SetNumberOfTuples(numberOfPoints);
    segmentLengths.reserve(static_cast<size_t>(numberOfPoints));
  }

  std::vector<double> fiberPoints;
  vtkIdType next = 0;
  const vtkIdType progressStep = std::max<vtkIdType>(1, static_cast<vtkIdType>(fibers.size()) / 20);
  for (size_t f = 0; f < fibers.size(); ++f)
  {
    if (f % progressStep == 0)
    {
      this->UpdateProgress(static_cast<double>(f) / static_cast<double>(fibers.size()));
      if (this->CheckAbort())
      {
        break;
      }
    }
    const vtkIdType cell = fibers[f];
    input->GetCellPoints(cell, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    fiberPoints.resize(static_cast<size_t>(3 * n));
    lines->InsertNextCell(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      input->GetPoint(ids->GetId(i), &fiberPoints[3 * i]);
      points->SetPoint(next + i, &fiberPoints[3 * i]);
      outPD->CopyData(input->GetPointData(), ids->GetId(i), next + i);
      originalPointIds->SetValue(next + i, ids->GetId(i));
      lines->InsertCellPoint(next + i);
    }
    outCD->CopyData(input->GetCellData(), cell, static_cast<vtkIdType>(f));
    originalCellIds->SetValue(static_cast<vtkIdType>(f), cell);

    if (this->ComputeTangents)
    {
      FiberTangents(fiberPoints, n, tangents->GetPointer(3 * next));
    }
    if (this->ComputeFiberIds)
    {
      const auto id = static_cast<unsigned long long>(f);
      float* out = fiberIds->GetPointer(3 * next);
      for (vtkIdType i = 0; i < n; ++i)
      {
        out[3 * i + 0] = static_cast<float>(id & 0xffffu);
        out[3 * i + 1] = static_cast<float>((id >> 16) & 0xffffu);
        // Indices above 2^24 would lose exactness in a float: no fiber is that long.
        out[3 * i + 2] = static_cast<float>(std::min<vtkIdType>(i, (1 << 24) - 1));
        if (i > 0)
        {
          segmentLengths.push_back(Distance(&fiberPoints[3 * (i - 1)], &fiberPoints[3 * i]));
        }
      }
    }
    next += n;
  }
  points->SetNumberOfPoints(next);

  output->SetPoints(points);
  output->SetLines(lines);
  // The copied attributes must not steer the mapper: input normals would switch VTK's own
  // lighting on, input tangents would become its "tangentMC" attribute.
  outPD->SetActiveAttribute(-1, vtkDataSetAttributes::NORMALS);
  outPD->SetActiveAttribute(-1, vtkDataSetAttributes::TANGENTS);
  outPD->AddArray(originalPointIds);
  outCD->AddArray(originalCellIds);
  if (this->ComputeTangents)
  {
    outPD->AddArray(tangents);
  }
  if (this->ComputeFiberIds)
  {
    outPD->AddArray(fiberIds);
    // A low percentile rather than the minimum: one duplicated point must not make every
    // segment of the data count as a neighbour.
    double typical = 0.0;
    if (!segmentLengths.empty())
    {
      auto nth = segmentLengths.begin() + static_cast<std::ptrdiff_t>(segmentLengths.size() / 10);
      std::nth_element(segmentLengths.begin(), nth, segmentLengths.end());
      typical = *nth;
    }
    vtkNew<vtkDoubleArray> length;
    length->SetName(SegmentLengthArrayName());
    length->InsertNextValue(typical);
    output->GetFieldData()->AddArray(length);
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkDTILineAttributes::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ComputeTangents: " << this->ComputeTangents << "\n";
  os << indent << "ComputeFiberIds: " << this->ComputeFiberIds << "\n";
}
