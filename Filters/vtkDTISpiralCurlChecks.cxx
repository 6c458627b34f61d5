// vtkDTISpiralCurlChecks.cxx: what vtkDTISpiralCurl checks before it allocates anything: the
// parameters, the blocks of a composite input, the tensor array, the points, the output's
// vertex count and the memory that output needs against the budget of vtkDTIMemoryBudget.h;
// and what it asks of its input (the tracking's Tensors).
#include "vtkDTISpiralCurlInternals.h"

#include "DTISpiralCurl.h"
#include "vtkDTIFiberTracking.h" // REQUEST_TENSORS
#include "vtkDTIMemoryBudget.h"
#include "vtkDTITensorArrays.h"

#include <vtkBitArray.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkInformationIntegerRequestKey.h>
#include <vtkInformationVector.h>

#include <string>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPThreadLocalObject.h>

#include <cmath>
#include <cstdint>
#include <sstream>

using dtivtk::curl::InBlocks;
using dtivtk::curl::TupleReader;

namespace
{
// Vertex counts saturate here (no overflow for absurd input; far beyond any memory budget).
constexpr vtkIdType kCountLimit = vtkIdType(1) << 50;
constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

// True when every coordinate of `data` is finite (one parallel pass).
bool AllFinite(vtkDataArray* data)
{
  const TupleReader reader(data);
  vtkSMPThreadLocal<unsigned char> bad(0);
  dtivtk::curl::GuardedFor(0, data->GetNumberOfTuples(), 0, [&](vtkIdType begin, vtkIdType end) {
    double buffer[3];
    for (vtkIdType i = begin; i < end; ++i)
    {
      const double* x = reader.Read(i, buffer);
      if (!std::isfinite(x[0] + x[1] + x[2]) &&
        !(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2])))
      {
        bad.Local() = 1;
        return;
      }
    }
  });
  for (unsigned char b : bad)
    if (b)
      return false;
  return true;
}

// The cell array that was probably meant as the tensors: the one named `name`, else the active
// cell tensors, else the first of 9 or 6 components; null if none.
vtkDataArray* CellTensorsOf(vtkPolyData* input, const char* name)
{
  vtkCellData* cd = input->GetCellData();
  if (name && *name)
    return cd->GetArray(name);
  if (cd->GetTensors())
    return cd->GetTensors();
  for (int a = 0; a < cd->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = cd->GetArray(a);
    if (array && (array->GetNumberOfComponents() == 9 || array->GetNumberOfComponents() == 6))
      return array;
  }
  return nullptr;
}

const char* const kPointTensors = "a point array of 9 (row-major) or 6 (XX, YY, ZZ, XY, YZ, XZ) "
                                  "components, a tensor at every fiber vertex";

// Bytes per output vertex of the carried point arrays (plus the nearest-vertex ids of those
// copied serially).
double CarriedBytesPerVertex(vtkPointData* pd)
{
  double bytes = 0.0;
  bool serial = false;
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = pd->GetAbstractArray(a);
    const double components = array->GetNumberOfComponents();
    if (vtkBitArray::SafeDownCast(array))
      bytes += components / 8.0;
    else if (vtkDataArray::SafeDownCast(array))
      bytes += components * array->GetDataTypeSize();
    else
      bytes += components * 32.0; // strings, variants: an object each, and their text
    serial = serial || !vtkDataArray::SafeDownCast(array) || vtkBitArray::SafeDownCast(array);
  }
  return bytes + (serial ? sizeof(vtkIdType) : 0);
}
} // namespace

// "block 'name' (flat index i)", as ParaView's Multiblock Inspector shows it, for errors.
std::string dtivtk::curl::BlockName(vtkCompositeDataIterator* it)
{
  std::string name = "block";
  vtkInformation* meta = it->HasCurrentMetaData() ? it->GetCurrentMetaData() : nullptr;
  if (meta && meta->Has(vtkCompositeDataSet::NAME()))
  {
    name += std::string(" '") + meta->Get(vtkCompositeDataSet::NAME()) + "'";
  }
  return name + " (flat index " + std::to_string(it->GetCurrentFlatIndex()) + ")";
}

bool vtkDTISpiralCurl::CheckedParameters(dti::curl::Parameters& p)
{
  p.amplitude = this->Amplitude;
  p.frequency = this->Frequency;
  p.randomPhase = this->RandomPhase;
  p.randomSeed = static_cast<std::uint64_t>(static_cast<std::int64_t>(this->RandomSeed));
  p.samplesPerTurn = this->SamplesPerTurn;
  p.mapping = static_cast<dti::curl::AmplitudeMapping>(this->AmplitudeMapping);
  p.cpLow = this->CpRange[0];
  p.cpHigh = this->CpRange[1];
  const std::string badParameter = dti::curl::CheckParameters(p);
  if (!badParameter.empty())
  {
    vtkErrorMacro("Cannot compute spiral curls: " << badParameter << ".");
    return false;
  }
  return true;
}

bool vtkDTISpiralCurl::CheckedBlocks(
  vtkCompositeDataIterator* it, std::vector<vtkPolyData*>& leaves, vtkIdType& allFibers)
{
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    auto* polyData = vtkPolyData::SafeDownCast(leaf);
    if (!polyData)
    {
      vtkErrorMacro("The input's " << dtivtk::curl::BlockName(it) << " is a "
                                   << leaf->GetClassName()
                                   << ", expected polylines (vtkPolyData) in every block.");
      return false;
    }
    leaves.push_back(polyData);
    allFibers += polyData->GetNumberOfLines();
  }
  return true;
}

vtkDataArray* vtkDTISpiralCurl::CheckedInput(vtkPolyData* input, bool& noFibers)
{
  noFibers = false;
  const vtkIdType otherCells =
    input->GetNumberOfVerts() + input->GetNumberOfPolys() + input->GetNumberOfStrips();
  if (otherCells > 0)
  {
    vtkErrorMacro("Expected only lines (fibers) in the input, but it has "
      << input->GetNumberOfVerts() << " vertex, " << input->GetNumberOfPolys() << " polygon and "
      << input->GetNumberOfStrips() << " strip cells. Extract the fibers first.");
    return nullptr;
  }
  if (!input->GetLines() || input->GetLines()->GetNumberOfCells() == 0)
  {
    noFibers = true;
    return nullptr;
  }
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* selected = this->GetInputArrayToProcess(0, input, association);
  // The panel's first entry, "(active tensors)" (Plugin/DTISpiralCurl.xml), is chosen when the
  // input has no tensors yet: DTI Fiber Tracking makes them once this filter asks for them.
  const dtivtk::TensorChoice choice = dtivtk::ChooseTensors(selected, association,
    this->GetInputArrayInformation(0), input, false, dtivtk::MissingTensors::Fail);
  if (!choice.warning.empty())
    vtkWarningMacro(<< choice.warning);
  vtkDataArray* tensors = choice.array;
  association = choice.association;
  const char* selectedName = choice.requested.empty() ? nullptr : choice.requested.c_str();
  const bool onPoints = tensors && association == vtkDataObject::FIELD_ASSOCIATION_POINTS &&
    input->GetPointData()->GetAbstractArray(tensors->GetName()) == tensors;
  if (!onPoints)
  {
    // Only point tensors serve: say so, and how to get them from cell tensors.
    vtkDataArray* cellTensors = tensors ? tensors : CellTensorsOf(input, selectedName);
    const char* name = cellTensors && cellTensors->GetName() ? cellTensors->GetName() : "";
    if (cellTensors && input->GetCellData()->GetArray(name) == cellTensors)
    {
      vtkErrorMacro("Cannot compute spiral curls: the tensor array '"
        << name << "' is a cell array (one tensor per fiber), but the tensors must be "
        << kPointTensors
        << ". Apply Cell Data to Point Data (Filters > Alphabetical) to the fibers and curl its "
           "output, or choose a point array in Tensors.");
    }
    else if (selectedName && *selectedName)
    {
      vtkErrorMacro("Cannot compute spiral curls: the input has no point array '"
        << selectedName << "'; the tensors must be " << kPointTensors << ".");
    }
    else
    {
      vtkErrorMacro("Cannot compute spiral curls: no tensor array; the tensors must be "
        << kPointTensors << " (choose one in Tensors or make one the active tensors).");
    }
    return nullptr;
  }
  std::string why;
  if (!dtivtk::CheckTensorArray(tensors, why))
  {
    vtkErrorMacro("Cannot compute spiral curls: " << why << ".");
    return nullptr;
  }
  vtkPoints* inPoints = input->GetPoints();
  if (!inPoints || tensors->GetNumberOfTuples() != input->GetNumberOfPoints())
  {
    vtkErrorMacro("The tensor array has " << tensors->GetNumberOfTuples() << " tuples for "
                                          << input->GetNumberOfPoints() << " points.");
    return nullptr;
  }
  if (!AllFinite(inPoints->GetData()))
  {
    vtkErrorMacro("The input has points with NaN or Inf coordinates: fibers must be finite.");
    return nullptr;
  }
  return tensors;
}

bool vtkDTISpiralCurl::CountVertices(
  vtkPolyData* input, double h, std::vector<vtkIdType>& offsets, bool& verticesAreInputPoints)
{
  vtkCellArray* lines = input->GetLines();
  const TupleReader inPoints(input->GetPoints()->GetData());
  const vtkIdType fiberCount = lines->GetNumberOfCells();
  vtkSMPThreadLocalObject<vtkIdList> localIds;
  vtkSMPThreadLocal<std::vector<dti::Vector3>> localPoints;
  offsets.assign(static_cast<std::size_t>(fiberCount) + 1, 0);
  // First point id of each fiber whose curl is its own points, unresampled and numbered
  // consecutively; -1 otherwise. If that holds for all fibers in output order, the output
  // vertices are the input points and the point arrays pass unchanged.
  std::vector<vtkIdType> firstId(static_cast<std::size_t>(fiberCount), -1);
  if (!InBlocks(this, fiberCount, this->Progress(0.0), this->Progress(0.1), 5,
        [&](vtkIdType begin, vtkIdType end) {
        double buffer[3];
        for (vtkIdType c = begin; c < end; ++c)
        {
          vtkIdType n = 0;
          const vtkIdType* ids = nullptr;
          lines->GetCellAtId(c, n, ids, localIds.Local());
          std::vector<dti::Vector3>& points = localPoints.Local();
          points.resize(static_cast<std::size_t>(n));
          bool consecutive = true;
          for (vtkIdType i = 0; i < n; ++i)
          {
            const double* x = inPoints.Read(ids[i], buffer);
            points[i] = dti::Vector3(x[0], x[1], x[2]);
            consecutive = consecutive && ids[i] == ids[0] + i;
          }
          const std::int64_t m = dti::curl::ResampledCount(points.data(), n, h);
          offsets[c + 1] = static_cast<vtkIdType>(std::min<std::int64_t>(m, kCountLimit));
          if (consecutive && m == n && n > 0)
            firstId[c] = ids[0];
        }
      }))
  {
    return false;
  }
  verticesAreInputPoints = true;
  for (vtkIdType c = 0; c < fiberCount; ++c)
  {
    verticesAreInputPoints = verticesAreInputPoints &&
      (firstId[c] == offsets[c] || offsets[c + 1] == 0);
    offsets[c + 1] = std::min<vtkIdType>(offsets[c] + offsets[c + 1], kCountLimit);
  }
  verticesAreInputPoints =
    verticesAreInputPoints && offsets[fiberCount] == input->GetNumberOfPoints();
  return true;
}

bool vtkDTISpiralCurl::FitsMemory(vtkPolyData* input, const std::vector<vtkIdType>& offsets,
  bool verticesAreInputPoints, bool analyze)
{
  // Per output vertex, the arrays this execution makes: the curl points, Displacement, and on
  // an analysis the cached analysis, the connectivity and the carried point arrays.
  const vtkIdType fibers = static_cast<vtkIdType>(offsets.size()) - 1;
  const double total = static_cast<double>(offsets.back());
  double perVertex = 3 * sizeof(double) * (this->ComputeDisplacement ? 2 : 1);
  double scratch = 0.0;
  if (analyze)
  {
    perVertex += this->CacheAnalysis ? sizeof(dti::curl::Analysis) : 0;
    if (!verticesAreInputPoints)
      perVertex += sizeof(vtkIdType) + CarriedBytesPerVertex(input->GetPointData());
    // Per thread, the scratch of the longest fibers it may hold at once: per curl vertex its
    // source, eigen-system and resampled tensor (and analysis, if not cached); per input vertex
    // the gathered point and tensor and the per-segment data. Per fiber, three ids.
    const double perCurlVertex = sizeof(dti::curl::Source) + sizeof(dti::EigenSystem) +
      sizeof(dti::Tensor) + (this->CacheAnalysis ? 0 : sizeof(dti::curl::Analysis));
    const double perInputVertex =
      4 * sizeof(dti::Vector3) + sizeof(dti::Tensor) + sizeof(double) + sizeof(std::int64_t);
    std::vector<double> fiberScratch(static_cast<std::size_t>(fibers));
    vtkCellArray* lines = input->GetLines();
    for (vtkIdType c = 0; c < fibers; ++c)
    {
      fiberScratch[c] = static_cast<double>(offsets[c + 1] - offsets[c]) * perCurlVertex +
        static_cast<double>(lines->GetCellSize(c)) * perInputVertex;
    }
    const auto threads = std::min<std::size_t>(fiberScratch.size(),
      static_cast<std::size_t>(std::max(1, vtkSMPTools::GetEstimatedNumberOfThreads())));
    std::partial_sort(fiberScratch.begin(), fiberScratch.begin() + threads, fiberScratch.end(),
      [](double a, double b) { return a > b; });
    for (std::size_t t = 0; t < threads; ++t)
      scratch += fiberScratch[t];
    scratch += 3.0 * sizeof(vtkIdType) * fibers;
  }
  const double bytes = total * perVertex + scratch;
  this->PlannedVertices = offsets.back();
  this->PlannedBytes = bytes;

  std::ostringstream request;
  request << "The output of " << (offsets.back() >= kCountLimit ? "more than " : "")
          << offsets.back() << " vertices";
  if (fibers == 1)
    request << " (one fiber)";
  std::ostringstream parameters;
  parameters << " (SamplesPerTurn = " << this->SamplesPerTurn
             << " vertices per turn of 2 pi / Frequency = "
             << 2 * 3.14159265358979 / this->Frequency
             << " world units, about " << dtivtk::FormatBytes(total > 0 ? bytes / total : 0)
             << " per vertex)";
  std::string why;
  if (!dtivtk::FitsMemoryBudget(bytes, request.str(), why))
  {
    vtkErrorMacro("Cannot compute spiral curls: " << why << "." << parameters.str()
                                                  << " Lower Frequency or SamplesPerTurn.");
    return false;
  }
  const double budget = static_cast<double>(dtivtk::MemoryBudget());
  if (bytes > std::min(kGiB, 0.5 * budget))
  {
    vtkWarningMacro(<< request.str() << " needs about " << dtivtk::FormatBytes(bytes) << " of the "
                    << dtivtk::FormatBytes(budget) << " available: a large request"
                    << parameters.str()
                    << ". It can be aborted; lower Frequency or SamplesPerTurn for less.");
  }
  return true;
}

int vtkDTISpiralCurl::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->Superclass::RequestUpdateExtent(request, inputVector, outputVector))
    return 0;
  // Fibers from DTI Fiber Tracking carry no Tensors by default (its lean output): ask for them.
  // The key travels upstream through pass-through filters (ParaView's post filter among them);
  // other sources ignore it.
  for (int i = 0; i < inputVector[0]->GetNumberOfInformationObjects(); ++i)
    inputVector[0]->GetInformationObject(i)->Set(vtkDTIFiberTracking::REQUEST_TENSORS(), 1);
  return 1;
}
