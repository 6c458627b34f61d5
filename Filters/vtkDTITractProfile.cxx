#include "vtkDTITractProfile.h"

#include "DTITractProfile.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTITractProfileOutput.h"

#include <vtkCellArray.h>
#include <vtkDataObject.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPThreadLocalObject.h>
#include <vtkSMPTools.h>
#include <vtkTable.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDTITractProfile);

namespace
{
using dti::profile::Bundle;
using dti::profile::NodeStatistics;
using dti::profile::Orientation;
using dti::profile::Point;

// What became of each input fiber.
enum FiberFate : unsigned char
{
  Skipped = 0,
  Kept = 1,
  Flipped = 2
};

// One fiber's points (and values) as the core reads them, copied into `xyz` and `values`.
dti::profile::Fiber ReadFiber(vtkCellArray* lines, vtkPoints* points, vtkDataArray* scalars,
  vtkIdType fiber, vtkIdList* ids, std::vector<double>& xyz, std::vector<double>& values)
{
  vtkIdType n = 0;
  const vtkIdType* pointIds = nullptr;
  lines->GetCellAtId(fiber, n, pointIds, ids);
  xyz.resize(3 * n);
  values.resize(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->GetPoint(pointIds[i], xyz.data() + 3 * i);
    values[i] = scalars ? scalars->GetComponent(pointIds[i], 0) : 0.0;
  }
  dti::profile::Fiber f;
  f.xyz = xyz.data();
  f.values = values.data();
  f.count = static_cast<std::size_t>(n);
  return f;
}

// Orients and resamples fibers [begin, end) into their own slots of `bundle` (fiber-major,
// one slot per input fiber): the result does not depend on how the range is split.
struct ResampleWork
{
  vtkCellArray* Lines;
  vtkPoints* Points;
  vtkDataArray* Scalars;
  const Orientation& Orient;
  Bundle& Slots;
  unsigned char* Fate;
  vtkSMPThreadLocalObject<vtkIdList> Ids;
  vtkSMPThreadLocal<std::vector<double>> Xyz, Values;

  ResampleWork(vtkCellArray* lines, vtkPoints* points, vtkDataArray* scalars,
    const Orientation& orient, Bundle& slots, unsigned char* fate)
    : Lines(lines)
    , Points(points)
    , Scalars(scalars)
    , Orient(orient)
    , Slots(slots)
    , Fate(fate)
  {
  }

  void operator()(vtkIdType begin, vtkIdType end)
  {
    const int nodes = this->Slots.nodes;
    for (vtkIdType f = begin; f < end; ++f)
    {
      const dti::profile::Fiber fiber = ReadFiber(this->Lines, this->Points, this->Scalars, f,
        this->Ids.Local(), this->Xyz.Local(), this->Values.Local());
      bool flipped = false;
      const bool ok = dti::profile::PrepareFiber(fiber, nodes, this->Orient,
        this->Slots.points.data() + f * nodes, this->Slots.values.data() + f * nodes, &flipped);
      this->Fate[f] = ok ? (flipped ? Flipped : Kept) : Skipped;
    }
  }
};

// Moves the kept fibers' slots to the front, in input order.
void CompactBundle(Bundle& bundle, const std::vector<unsigned char>& fate)
{
  const std::size_t nodes = static_cast<std::size_t>(bundle.nodes);
  std::size_t kept = 0;
  for (std::size_t f = 0; f < fate.size(); ++f)
  {
    if (fate[f] == Skipped)
      continue;
    if (kept != f)
    {
      std::copy_n(bundle.points.begin() + f * nodes, nodes, bundle.points.begin() + kept * nodes);
      std::copy_n(bundle.values.begin() + f * nodes, nodes, bundle.values.begin() + kept * nodes);
    }
    ++kept;
  }
  bundle.fibers = kept;
  bundle.points.resize(kept * nodes);
  bundle.values.resize(kept * nodes);
}

// The weights and statistics of nodes [begin, end), each into its own slot.
struct NodeWork
{
  const Bundle& Fibers;
  NodeStatistics* Out;
  vtkSMPThreadLocal<dti::profile::NodeSamples> Samples;

  NodeWork(const Bundle& fibers, NodeStatistics* out)
    : Fibers(fibers)
    , Out(out)
  {
  }

  void operator()(vtkIdType begin, vtkIdType end)
  {
    dti::profile::NodeSamples& samples = this->Samples.Local();
    for (vtkIdType k = begin; k < end; ++k)
      this->Out[k] = dti::profile::ProfileNode(this->Fibers, static_cast<int>(k), samples);
  }
};

vtkIdType CountNonFinite(vtkDataArray* scalars)
{
  vtkIdType bad = 0;
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
    bad += std::isfinite(scalars->GetComponent(i, 0)) ? 0 : 1;
  return bad;
}
} // namespace

vtkDTITractProfile::vtkDTITractProfile()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(2);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

int vtkDTITractProfile::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkDTITractProfile::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkTable" : "vtkPolyData");
  return 1;
}

vtkDataArray* vtkDTITractProfile::SelectScalars(
  vtkInformationVector** inputVector, vtkPolyData* input, std::string& error)
{
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector, association);
  vtkInformation* selection = this->GetInputArrayInformation(0);
  const char* name = selection->Get(vtkDataObject::FIELD_NAME());
  if (!name || !*name)
  {
    // Nothing chosen (a proxy made before its input ran): FA, else the active scalars.
    scalars = input->GetPointData()->GetArray("FA");
    scalars = scalars ? scalars : input->GetPointData()->GetScalars();
    association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    if (!scalars)
      error = "no array chosen, and the fibers have neither an 'FA' point array nor active "
              "point scalars: choose a point array with Scalars";
  }
  else if (!scalars)
  {
    error = std::string("the fibers have no point array '") + name + "'";
  }
  else if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS)
  {
    error = std::string("'") + name + "' is not a point array: expected a point array with "
                                      "one value per fiber point";
    scalars = nullptr;
  }
  if (scalars && scalars->GetNumberOfTuples() < input->GetNumberOfPoints())
  {
    error = std::string("the point array '") + (scalars->GetName() ? scalars->GetName() : "") +
      "' has " + std::to_string(scalars->GetNumberOfTuples()) + " values for " +
      std::to_string(input->GetNumberOfPoints()) + " points: expected one value per point";
    scalars = nullptr;
  }
  if (scalars && scalars->GetNumberOfComponents() != 1)
  {
    error = std::string("'") + (scalars->GetName() ? scalars->GetName() : "") + "' has " +
      std::to_string(scalars->GetNumberOfComponents()) +
      " components: expected a one-component point array (a scalar such as FA, MD, cl)";
    scalars = nullptr;
  }
  return scalars;
}

dti::profile::Orientation vtkDTITractProfile::MakeOrientation(vtkPolyData* input) const
{
  dti::profile::Orientation orientation;
  if (this->Orientation == ORIENT_TOWARDS_POINT)
  {
    orientation.mode = dti::profile::Orientation::Mode::TowardsPoint;
    orientation.target =
      Point(this->OrientTowards[0], this->OrientTowards[1], this->OrientTowards[2]);
    return orientation;
  }
  // The standard: the first fiber that can be resampled (a short scan, serial).
  vtkNew<vtkIdList> ids;
  std::vector<double> xyz, values;
  const vtkIdType fibers = input->GetLines()->GetNumberOfCells();
  for (vtkIdType f = 0; f < fibers && orientation.standard.empty(); ++f)
  {
    orientation.standard = dti::profile::Standard(
      { ReadFiber(input->GetLines(), input->GetPoints(), nullptr, f, ids, xyz, values) });
  }
  return orientation;
}

bool vtkDTITractProfile::ResampleFibers(
  vtkPolyData* input, vtkDataArray* scalars, Bundle& bundle, vtkIdType& flipped)
{
  const vtkIdType fibers = input->GetLines()->GetNumberOfCells();
  std::vector<unsigned char> fate(fibers, Skipped);
  bundle.nodes = this->NumberOfNodes;
  bundle.points.resize(static_cast<std::size_t>(fibers) * bundle.nodes);
  bundle.values.resize(static_cast<std::size_t>(fibers) * bundle.nodes);
  const dti::profile::Orientation orientation = this->MakeOrientation(input);
  ResampleWork work(
    input->GetLines(), input->GetPoints(), scalars, orientation, bundle, fate.data());
  // Blocks one after the other, each in parallel: progress and abort between blocks.
  const vtkIdType blocks = std::max<vtkIdType>(1, std::min<vtkIdType>(10, fibers / 2000));
  for (vtkIdType b = 0; b < blocks; ++b)
  {
    if (this->CheckAbort())
      return false;
    vtkSMPTools::For(b * fibers / blocks, (b + 1) * fibers / blocks, work);
    this->UpdateProgress(0.8 * (b + 1) / blocks);
  }
  CompactBundle(bundle, fate);
  flipped = std::count(fate.begin(), fate.end(), Flipped);
  return true;
}


int vtkDTITractProfile::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkTable* table = vtkTable::GetData(outputVector, 0);
  vtkPolyData* coreFiber = vtkPolyData::GetData(outputVector, 1);
  if (!input || !table || !coreFiber)
  {
    vtkErrorMacro("Expected fibers (vtkPolyData) on input, a table and a polydata on output.");
    return 0;
  }
  const vtkIdType fibers = input->GetLines() ? input->GetLines()->GetNumberOfCells() : 0;
  if (fibers == 0 || !input->GetPoints())
  {
    vtkErrorMacro("The input has no fibers (no lines): expected a bundle of polylines, e.g. "
                  "DTI Fiber Tracking's output or a loaded tractogram.");
    return 0;
  }
  std::string why;
  if (!this->CheckParameters(why))
  {
    vtkErrorMacro("Cannot profile the bundle: " << why << ".");
    return 0;
  }
  vtkDataArray* scalars = this->SelectScalars(inputVector, input, why);
  // Resampled points and values of every fiber (the rest is per node or per fiber byte).
  const double bytes =
    static_cast<double>(fibers) * this->NumberOfNodes * (sizeof(Point) + sizeof(double));
  if (!scalars || !dtivtk::FitsMemoryBudget(bytes, "the resampled bundle", why))
  {
    vtkErrorMacro("Cannot profile the bundle: " << why << ".");
    return 0;
  }
  Bundle bundle;
  vtkIdType flipped = 0;
  if (!this->ResampleFibers(input, scalars, bundle, flipped))
    return 1; // aborted: empty outputs
  const vtkIdType skipped = fibers - static_cast<vtkIdType>(bundle.fibers);
  if (bundle.fibers == 0)
  {
    vtkErrorMacro("None of the " << fibers << " fibers can be profiled: each has fewer than 2 "
                                 << "points, zero length or a non-finite point.");
    return 0;
  }
  this->WarnAboutInput(fibers, skipped, scalars);

  std::vector<NodeStatistics> statistics(bundle.nodes);
  NodeWork nodeWork(bundle, statistics.data());
  vtkSMPTools::For(0, bundle.nodes, nodeWork);
  std::vector<Point> core(bundle.nodes);
  int emptyNodes = 0;
  for (int k = 0; k < bundle.nodes; ++k)
  {
    core[k] = statistics[k].core;
    emptyNodes += statistics[k].fiberCount == 0 ? 1 : 0;
  }
  if (emptyNodes > 0)
  {
    vtkWarningMacro(<< emptyNodes << " of " << bundle.nodes << " nodes have no finite value of '"
                    << scalars->GetName() << "': their statistics are 0, FiberCount 0.");
  }
  const std::vector<double> position = dti::profile::ArcPositions(core);
  dtivtk::profile::AddProfileColumns(table->GetRowData(), statistics, position);
  dtivtk::profile::AddSummary(table->GetFieldData(), skipped, flipped, scalars->GetName());
  dtivtk::profile::WriteCoreFiber(coreFiber, statistics, position);
  dtivtk::profile::AddSummary(
    coreFiber->GetFieldData(), skipped, flipped, scalars->GetName());
  this->UpdateProgress(1.0);
  return 1;
}

bool vtkDTITractProfile::CheckParameters(std::string& error) const
{
  if (this->NumberOfNodes < 2 || this->NumberOfNodes > 10000)
  {
    error = "NumberOfNodes is " + std::to_string(this->NumberOfNodes) + ", expected 2 to 10000";
    return false;
  }
  if (this->Orientation != ORIENT_AS_FIRST_FIBER && this->Orientation != ORIENT_TOWARDS_POINT)
  {
    error = "Orientation is " + std::to_string(this->Orientation) +
      ", expected 0 (As First Fiber) or 1 (Towards Point)";
    return false;
  }
  const double* p = this->OrientTowards;
  if (this->Orientation == ORIENT_TOWARDS_POINT &&
    !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
  {
    error = "OrientTowards has a NaN or infinite coordinate, expected a point to orient the "
            "fibers towards";
    return false;
  }
  return true;
}

void vtkDTITractProfile::WarnAboutInput(
  vtkIdType fibers, vtkIdType skipped, vtkDataArray* scalars)
{
  if (skipped > 0)
  {
    vtkWarningMacro(<< skipped << " of " << fibers << " fibers have fewer than 2 points, zero "
                    << "length or a non-finite point: left out of the profile.");
  }
  const vtkIdType nonFinite = CountNonFinite(scalars);
  if (nonFinite > 0)
  {
    vtkWarningMacro(<< nonFinite << " values of '" << scalars->GetName() << "' are NaN or Inf: "
                    << "the nodes they reach leave those fibers out (FiberCount).");
  }
}

void vtkDTITractProfile::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfNodes: " << this->NumberOfNodes << "\n";
  os << indent << "Orientation: " << this->Orientation << "\n";
  os << indent << "OrientTowards: " << this->OrientTowards[0] << " " << this->OrientTowards[1]
     << " " << this->OrientTowards[2] << "\n";
}
