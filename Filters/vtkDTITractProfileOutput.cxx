#include "vtkDTITractProfileOutput.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

using dti::profile::NodeStatistics;

namespace
{
vtkDoubleArray* NewColumn(const char* name, vtkIdType rows)
{
  vtkDoubleArray* column = vtkDoubleArray::New();
  column->SetName(name);
  column->SetNumberOfTuples(rows);
  return column;
}
} // namespace

namespace dtivtk
{
namespace profile
{
void AddProfileColumns(vtkFieldData* target, const std::vector<NodeStatistics>& nodes,
  const std::vector<double>& position)
{
  const vtkIdType rows = static_cast<vtkIdType>(nodes.size());
  vtkNew<vtkIntArray> node, count;
  node->SetName("Node");
  count->SetName("FiberCount");
  node->SetNumberOfTuples(rows);
  count->SetNumberOfTuples(rows);
  vtkDoubleArray* columns[6] = { NewColumn("Position", rows), NewColumn("Mean", rows),
    NewColumn("StandardDeviation", rows), NewColumn("Median", rows),
    NewColumn("Percentile5", rows), NewColumn("Percentile95", rows) };
  for (vtkIdType k = 0; k < rows; ++k)
  {
    const NodeStatistics& s = nodes[k];
    node->SetValue(k, static_cast<int>(k));
    count->SetValue(k, static_cast<int>(s.fiberCount));
    const double values[6] = { position[k], s.mean, s.standardDeviation, s.median,
      s.percentile5, s.percentile95 };
    for (int c = 0; c < 6; ++c)
      columns[c]->SetValue(k, values[c]);
  }
  target->AddArray(node);
  for (vtkDoubleArray* column : columns)
  {
    target->AddArray(column);
    column->Delete();
  }
  target->AddArray(count);
}

void AddSummary(vtkFieldData* fd, vtkIdType skipped, vtkIdType flipped, const char* arrayName)
{
  vtkNew<vtkIntArray> skippedArray, flippedArray;
  skippedArray->SetName("SkippedFibers");
  skippedArray->InsertNextValue(static_cast<int>(skipped));
  flippedArray->SetName("FlippedFibers");
  flippedArray->InsertNextValue(static_cast<int>(flipped));
  vtkNew<vtkStringArray> name;
  name->SetName("ProfiledArray");
  name->InsertNextValue(arrayName ? arrayName : "");
  fd->AddArray(skippedArray);
  fd->AddArray(flippedArray);
  fd->AddArray(name);
}

void WriteCoreFiber(vtkPolyData* out, const std::vector<NodeStatistics>& statistics,
  const std::vector<double>& position)
{
  const vtkIdType nodes = static_cast<vtkIdType>(statistics.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(nodes);
  vtkNew<vtkIdList> polyline;
  for (vtkIdType k = 0; k < nodes; ++k)
  {
    points->SetPoint(k, statistics[k].core.data());
    polyline->InsertNextId(k);
  }
  out->SetPoints(points);
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(polyline);
  out->SetLines(lines);
  AddProfileColumns(out->GetPointData(), statistics, position);
  out->GetPointData()->SetActiveScalars("Mean");
}
} // namespace profile
} // namespace dtivtk
