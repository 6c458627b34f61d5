#include "vtkDTIFiberTracking.h"

#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTIRandom.h"
#include "DTIRegion.h"
#include "DTITensorField.h"
#include "DTITracker.h"
#include "vtkDTIFiberOutput.h"
#include "vtkDTIFiberSeeds.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTIParallel.h"
#include "vtkDTITensorArrays.h"

#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationIntegerKey.h>
#include <vtkInformationIntegerRequestKey.h>
#include <vtkInformationVector.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <new>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

vtkStandardNewMacro(vtkDTIFiberTracking);
vtkInformationKeyMacro(vtkDTIFiberTracking, DATA_TENSORS, Integer);

namespace
{
using dti::Vector3;

// The request key of REQUEST_TENSORS: its DataKey records, in the output's information, what
// the last execution was asked for, so that a new request re-executes the filter.
class TensorRequestKey : public vtkInformationIntegerRequestKey
{
public:
  TensorRequestKey()
    : vtkInformationIntegerRequestKey("REQUEST_TENSORS", "vtkDTIFiberTracking")
  {
    this->DataKey = vtkDTIFiberTracking::DATA_TENSORS();
  }
};

std::string Number(double x)
{
  std::ostringstream text;
  text << x; // %g-like: 1e-12, not 0.000000
  return text.str();
}

// Copies the tensors into the grid (6 doubles a voxel), typed, in parallel; marks non-finite
// voxels. Non-positive-definite tensors are judged where they are used, on the interpolated
// tensor (DTITracker.h), so identical physics gives identical fibers whatever cell a point on
// a voxel face is located in.
template <class Array>
double ComponentOf(Array* a, vtkIdType v, int c)
{
  return static_cast<double>(a->GetTypedComponent(v, c)); // float, double: no virtual call
}
inline double ComponentOf(vtkDataArray* a, vtkIdType v, int c)
{
  return a->GetComponent(v, c); // other types
}

template <class Array>
void FillGrid(Array* tensors, dti::ComponentOrder order, dti::TensorGrid& grid)
{
  const vtkIdType voxels = tensors->GetNumberOfTuples();
  const int n = tensors->GetNumberOfComponents();
  vtkSMPTools::For(0, voxels, [&](vtkIdType begin, vtkIdType end) {
    double values[9];
    for (vtkIdType v = begin; v < end; ++v)
    {
      for (int c = 0; c < n; ++c)
        values[c] = ComponentOf(tensors, v, c);
      grid.SetTensor(static_cast<std::size_t>(v), dti::ReadTensor(values, order));
    }
    grid.ClassifyVoxels(static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
  });
}

// Double tensors the grid can read where they are: 6 components, or 9 with the matrix exactly
// symmetric at every voxel (then the values read are bit for bit those a copy would hold:
// the copy stores (a + a) / 2 = a). NaN compares unequal: such a volume is copied.
bool IsExactlySymmetric(vtkDoubleArray* tensors)
{
  if (tensors->GetNumberOfComponents() == 6)
    return true;
  const double* t = tensors->GetPointer(0);
  std::atomic<bool> symmetric(true);
  vtkSMPTools::For(0, tensors->GetNumberOfTuples(), [&](vtkIdType begin, vtkIdType end) {
    bool ok = true;
    for (vtkIdType v = begin; v < end && ok; ++v)
    {
      const double* d = t + 9 * v;
      ok = d[1] == d[3] && d[2] == d[6] && d[5] == d[7];
    }
    if (!ok)
      symmetric = false;
  });
  return symmetric;
}

void BorrowGrid(vtkDoubleArray* tensors, dti::TensorGrid& grid)
{
  grid.BorrowTensors(tensors->GetPointer(0), tensors->GetNumberOfComponents());
  vtkSMPTools::For(0, tensors->GetNumberOfTuples(), [&](vtkIdType begin, vtkIdType end) {
    grid.ClassifyVoxels(static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
  });
}

// The largest number of points one seed can give: both halves at their step and length limits.
double PointsPerSeedBound(const dti::TrackingParameters& p)
{
  const double smallest =
    p.integrator == dti::Integrator::RungeKutta45 ? p.minimumStepSize : p.stepSize;
  const double perHalf = std::min(static_cast<double>(p.maximumSteps),
    std::ceil(p.maximumLength / smallest) + 1.0);
  return 2.0 * perHalf + 1.0;
}
} // namespace

vtkInformationIntegerRequestKey* vtkDTIFiberTracking::REQUEST_TENSORS()
{
  static vtkInformationIntegerRequestKey* key = new TensorRequestKey;
  return key;
}

vtkDTIFiberTracking::vtkDTIFiberTracking()
{
  this->SetNumberOfInputPorts(2);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::TENSORS);
}

vtkDTIFiberTracking::~vtkDTIFiberTracking()
{
  this->SetMaskArray(nullptr);
  this->SetIncludeRegion(nullptr);
  this->SetExcludeRegion(nullptr);
  this->SetEndRegion(nullptr);
}

void vtkDTIFiberTracking::SetSourceConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

int vtkDTIFiberTracking::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkDTIFiberTracking::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Both inputs whole: the tensor volume (a fiber goes anywhere in it) and the seed source,
  // whose extent has nothing to do with the volume's (a seed image of another size).
  for (int port = 0; port < 2; ++port)
  {
    if (inputVector[port]->GetNumberOfInformationObjects() == 0)
      continue;
    vtkInformation* in = inputVector[port]->GetInformationObject(0);
    // REQUEST_TENSORS is answered here; upstream it would only re-execute the sources.
    in->Remove(REQUEST_TENSORS());
    if (in->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
        in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
  return 1;
}

bool vtkDTIFiberTracking::CheckParameters()
{
  std::string why;
  auto range = [&why](const char* name, double value, double low, double high, const char* unit) {
    if (std::isfinite(value) && value >= low && value <= high)
      return true;
    why = std::string(name) + " is " + Number(value) + ": expected " + Number(low) + " to " +
      Number(high) + unit + ".";
    return false;
  };
  auto choice = [&why](const char* name, int value, int count, const char* names) {
    if (value >= 0 && value < count)
      return true;
    why = std::string(name) + " is " + std::to_string(value) + ": expected " + names + ".";
    return false;
  };
  // The ranges are those documented in Plugin/DTIFiberTracking.xml: beyond them a seed can
  // run for minutes and gigabytes (MaximumNumberOfSteps 2^31, StepSize 1e-12).
  const bool ok = choice("SeedingMode", this->SeedingMode, 2, "0 (volume) or 1 (slice)") &&
    choice("SeedSliceAxis", this->SeedSliceAxis, 3, "0 (x), 1 (y) or 2 (z)") &&
    range("SeedSliceIndex", this->SeedSliceIndex, -1, 1e9, " (-1: the middle slice)") &&
    range("SeedsPerVoxel", this->SeedsPerVoxel, 1, 1000, "") &&
    choice("IntegrationMethod", this->IntegrationMethod, 4,
      "0 (Euler), 1 (RK2), 2 (RK4) or 3 (RK45)") &&
    choice("StepUnit", this->StepUnit, 2, "0 (mm) or 1 (voxels)") &&
    range("StepSize", this->StepSize, 1e-4, 10, " (in the Step Unit)") &&
    range("MinimumStepSize", this->MinimumStepSize, 1e-4, 10, " (in the Step Unit)") &&
    range("MaximumStepSize", this->MaximumStepSize, this->MinimumStepSize, 100,
      " (at least MinimumStepSize)") &&
    range("Tolerance", this->Tolerance, 1e-12, 1, " (in the Step Unit)") &&
    choice("StoppingMeasure", this->StoppingMeasure, 2, "0 (FA) or 1 (cl)") &&
    range("StoppingThreshold", this->StoppingThreshold, 0, 1, "") &&
    range("MaximumAngle", this->MaximumAngle, 0.01, 90, " degrees") &&
    range("MaximumLength", this->MaximumLength, 0.001, 10000, " mm") &&
    range("MinimumLength", this->MinimumLength, 0, 2 * this->MaximumLength,
      " mm (a fiber is at most twice MaximumLength long)") &&
    range("MaximumNumberOfSteps", this->MaximumNumberOfSteps, 1, 1000000, "") &&
    choice("TrackingDirection", this->TrackingDirection, 3,
      "0 (both), 1 (forward) or 2 (backward)") &&
    range("NegativeEigenvalueTolerance", this->NegativeEigenvalueTolerance, 0, 1, "") &&
    choice("OutputPrecision", this->OutputPrecision, 2, "0 (single) or 1 (double)");
  if (!ok)
    vtkErrorMacro(<< why);
  return ok;
}

int vtkDTIFiberTracking::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const auto start = std::chrono::steady_clock::now();
  vtkImageData* image = vtkImageData::GetData(inputVector[0], 0);
  vtkDataSet* source = vtkDataSet::GetData(inputVector[1], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (!image || !output)
  {
    vtkErrorMacro("Expected a vtkImageData on input 0 and a vtkPolyData output.");
    return 0;
  }
  if (!this->CheckParameters() || image->GetNumberOfPoints() == 0)
    return 1; // an error reported, or an empty image (no fibers, not an error)
  try
  {
    dti::TensorGrid grid;
    if (!this->BuildGrid(image, inputVector, grid) || !this->ApplyMask(image, grid))
      return 1;
    dtivtk::FiberSeeds seeds;
    if (!this->MakeSeeds(image, source, grid, seeds))
      return 1;
    const bool requested = outInfo->Has(REQUEST_TENSORS()) && outInfo->Get(REQUEST_TENSORS());
    dti::RegionSet regions;
    if (!this->MakeRegions(regions))
      return 1;
    dti::TrackingParameters p = this->Parameters(grid, requested);
    p.regions = &regions;
    p.regionsOnFloatPoints = this->OutputPrecision == SINGLE_PRECISION;
    dtivtk::FiberOutputOptions options;
    options.doublePrecision = this->OutputPrecision == DOUBLE_PRECISION;
    options.tensors = p.recordTensors;
    options.fa = this->ComputeFA;
    options.arcLength = this->ComputeArcLength;
    dtivtk::FiberOutput fibers(options);
    const auto trackingStart = std::chrono::steady_clock::now();
    if (!this->Track(grid, p, seeds, fibers))
      return 1;
    const double trackingTime =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - trackingStart).count();
    this->WriteEigenOutputs(fibers, output);
    fibers.MoveTo(output, this->ComputeTensors || requested);
    this->WriteStatistics(fibers, seeds.Size(), p, trackingTime, start, output);
    this->ReportEmpty(fibers, seeds.Size(), output);
  }
  catch (const std::bad_alloc&)
  {
    output->Initialize();
    vtkErrorMacro("Out of memory while tracking fibers: the output is left empty. Reduce the "
                  "seeds or MaximumLength, or free memory.");
  }
  return 1;
}

bool vtkDTIFiberTracking::BuildGrid(
  vtkImageData* image, vtkInformationVector** inputVector, dti::TensorGrid& grid)
{
  const vtkIdType voxels = image->GetNumberOfPoints();
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* selected = this->GetInputArrayToProcess(0, inputVector, association);
  // ParaView's panel may default Tensors to the Seed Source's active tensors when the seed
  // source has some: the volume's own active tensors are what was meant.
  const dtivtk::TensorChoice choice = dtivtk::ChooseTensors(selected, association,
    this->GetInputArrayInformation(0), image, false, dtivtk::MissingTensors::UseActivePointTensors);
  if (!choice.warning.empty())
    vtkWarningMacro(<< choice.warning);
  vtkDataArray* tensors = choice.array;
  association = choice.association;
  std::string why;
  if (!dtivtk::CheckTensorArray(tensors, why))
  {
    vtkErrorMacro("Cannot track fibers: " << why << ".");
    return false;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS ||
    tensors->GetNumberOfTuples() != voxels)
  {
    vtkErrorMacro("Cannot track fibers: the tensor array '"
      << tensors->GetName() << "' must be a point array with one tensor per voxel (" << voxels
      << "); trilinear interpolation needs values at the voxel centres (Cell Data to Point "
         "Data makes one from a cell array).");
    return false;
  }
  int dims[3];
  image->GetDimensions(dims);
  std::array<double, 9> direction;
  std::copy(image->GetDirectionMatrix()->GetData(), image->GetDirectionMatrix()->GetData() + 9,
    direction.begin());
  const double* o = image->GetOrigin();
  const double* s = image->GetSpacing();
  vtkDoubleArray* doubles = vtkDoubleArray::FastDownCast(tensors);
  const bool borrow = doubles && IsExactlySymmetric(doubles);
  if (!grid.SetGeometry({ { dims[0], dims[1], dims[2] } }, { { o[0], o[1], o[2] } },
        { { s[0], s[1], s[2] } }, direction, why, !borrow))
  {
    vtkErrorMacro("Cannot track fibers: " << why << ".");
    return false;
  }
  const dti::ComponentOrder order = dtivtk::TensorOrder(tensors);
  if (borrow)
    BorrowGrid(doubles, grid); // no copy: 48 bytes a voxel and a pass over the volume saved
  else if (auto* f = vtkFloatArray::FastDownCast(tensors))
    FillGrid(f, order, grid);
  else if (doubles)
    FillGrid(doubles, order, grid);
  else
    FillGrid(tensors, order, grid);
  if (const std::size_t invalid = grid.FinishValidity())
  {
    vtkWarningMacro(<< invalid << " of " << voxels << " tensors of '" << tensors->GetName()
                    << "' are NaN or Inf: fibers stop before the cells around them.");
  }
  return true;
}

bool vtkDTIFiberTracking::ApplyMask(vtkImageData* image, dti::TensorGrid& grid)
{
  const std::string name = this->MaskArray ? this->MaskArray : "";
  if (name.empty() || name == "None") // "None": the panel's entry for no mask
    return true;
  vtkDataArray* mask = image->GetPointData()->GetArray(name.c_str());
  if (!mask || mask->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro("Cannot track fibers: the mask array '"
      << name << "' is " << (mask ? "not a 1-component point array" : "not a point array of the image")
      << ": expected one value per voxel, non-zero inside.");
    return false;
  }
  std::vector<unsigned char>& m = grid.Mask();
  m.resize(static_cast<std::size_t>(image->GetNumberOfPoints()));
  vtkSMPTools::For(0, image->GetNumberOfPoints(), [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType v = begin; v < end; ++v)
    {
      const double value = mask->GetComponent(v, 0);
      m[v] = std::isfinite(value) && value != 0.0 ? 1 : 0;
    }
  });
  return true;
}

bool vtkDTIFiberTracking::MakeSeeds(
  vtkImageData* image, vtkDataSet* source, const dti::TensorGrid& grid, dtivtk::FiberSeeds& seeds)
{
  int dims[3];
  image->GetDimensions(dims);
  seeds.grid = &grid;
  seeds.source = source;
  seeds.perVoxel = this->SeedsPerVoxel;
  seeds.key =
    dti::SplitMix64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(this->RandomSeed)));
  seeds.count = { { dims[0], dims[1], dims[2] } };
  if (!source && this->SeedingMode == SEED_SLICE)
  {
    const int axis = this->SeedSliceAxis;
    const int index = this->SeedSliceIndex < 0 ? (dims[axis] - 1) / 2 : this->SeedSliceIndex;
    if (index >= dims[axis])
    {
      vtkErrorMacro("SeedSliceIndex is " << index << " but the image has " << dims[axis]
                                         << " slices along axis " << axis << ".");
      return false;
    }
    seeds.lo[axis] = index;
    seeds.count[axis] = 1;
  }
  return true;
}

dti::TrackingParameters vtkDTIFiberTracking::Parameters(
  const dti::TensorGrid& grid, bool tensorsRequested) const
{
  dti::TrackingParameters p;
  const double unit = this->StepUnit == VOXELS ? grid.MinimumSpacing() : 1.0;
  p.integrator = static_cast<dti::Integrator>(this->IntegrationMethod);
  p.stepSize = this->StepSize * unit;
  p.minimumStepSize = this->MinimumStepSize * unit;
  p.maximumStepSize = this->MaximumStepSize * unit;
  p.tolerance = this->Tolerance * unit;
  p.measure = static_cast<dti::AnisotropyMeasure>(this->StoppingMeasure);
  p.threshold = this->StoppingThreshold;
  p.maximumAngle = this->MaximumAngle;
  p.maximumLength = this->MaximumLength;
  p.minimumLength = this->MinimumLength;
  p.maximumSteps = this->MaximumNumberOfSteps;
  p.forward = this->TrackingDirection != BACKWARD;
  p.backward = this->TrackingDirection != FORWARD;
  p.negativeTolerance = this->NegativeEigenvalueTolerance;
  p.recordTensors = this->ComputeTensors || tensorsRequested || this->EigenOutputs();
  p.recordFA = this->ComputeFA;
  return p;
}

bool vtkDTIFiberTracking::EigenOutputs() const
{
  return this->ComputeEigenvalues || this->ComputeE1 || this->ComputeE2 || this->ComputeE3 ||
    this->ComputeCl || this->ComputeCp || this->ComputeCs || this->ComputeNormalizedEigenvalues;
}

bool vtkDTIFiberTracking::CheckReach(const dti::TensorGrid& grid, const dti::TrackingParameters& p)
{
  // The farthest corner of the volume: a step must stay far above the rounding of positions
  // there (double: 2^-52 relative), or every fiber is copies of its seed.
  const std::array<int, 3>& n = grid.Dimensions();
  double reach = 0.0;
  for (int c = 0; c < 8; ++c)
  {
    const Vector3 corner = grid.IndexToWorld(
      Vector3((c & 1) * (n[0] - 1.0), ((c >> 1) & 1) * (n[1] - 1.0), ((c >> 2) & 1) * (n[2] - 1.0)));
    reach = std::max(reach, corner.cwiseAbs().maxCoeff());
  }
  const double step =
    p.integrator == dti::Integrator::RungeKutta45 ? p.minimumStepSize : p.stepSize;
  if (!(reach / step < 4294967296.0)) // 2^32: a step resolved to 2^-20 of itself
  {
    vtkErrorMacro("Cannot track fibers: the volume reaches " << Number(reach)
      << " mm from the origin, where positions cannot resolve a step of " << Number(step)
      << " mm (double precision); expected coordinates below " << Number(step * 4294967296.0)
      << " mm: move the image's origin nearer to 0.");
    return false;
  }
  if (this->OutputPrecision == SINGLE_PRECISION && reach / step > 65536.0)
  {
    vtkWarningMacro("The volume reaches " << Number(reach) << " mm from the origin: single "
      "precision points resolve a step of " << Number(step) << " mm only to 1/"
      << Number(std::floor(16777216.0 * step / reach)) << "; set OutputPrecision to Double.");
  }
  return true;
}

bool vtkDTIFiberTracking::Track(const dti::TensorGrid& grid, const dti::TrackingParameters& p,
  const dtivtk::FiberSeeds& seeds, dtivtk::FiberOutput& fibers)
{
  if (!this->CheckReach(grid, p))
    return false;
  const vtkIdType seedCount = seeds.Size();
  // Blocks: about 1/64 of the seeds each, at least 128 (progress, abort; fewer thread starts
  // on small work), so that the threads' buffers (one
  // block in double precision, up to 88 bytes a point) stay a few percent of the output and
  // warm in cache from block to block; at most 16384 seeds, and small enough that a block's
  // worst case fits an eighth of the memory budget.
  const double perSeed = PointsPerSeedBound(p) * 88.0;
  const double budget = static_cast<double>(dtivtk::MemoryBudget());
  const vtkIdType blockSize = std::max<vtkIdType>(16,
    std::min<vtkIdType>(std::min<vtkIdType>(16384, std::max<vtkIdType>(128, (seedCount + 63) / 64)),
      static_cast<vtkIdType>(std::min(1e9, budget / 8 / perSeed))));
  const double worst = perSeed / 88.0 * static_cast<double>(seedCount) * 24.0;
  if (worst > budget)
  {
    vtkWarningMacro("Up to " << Number(perSeed / 88.0 * seedCount) << " points ("
      << dtivtk::FormatBytes(worst) << ") may come out of " << seedCount
      << " seeds with these limits; the filter stops with an error if the output outgrows "
      << dtivtk::FormatBytes(budget) << ".");
  }
  const dti::Tracker<dti::TensorGrid> tracker(grid, p);
  vtkSMPThreadLocal<dti::FiberBuffer> buffers;
  // Blocks of at most blockSize seeds; each seed's record at s - blockBegin.
  dtivtk::Blocks blocks;
  blocks.count = std::max<vtkIdType>(1, (seedCount + blockSize - 1) / blockSize);
  const std::size_t most = static_cast<std::size_t>((seedCount + blocks.count - 1) / blocks.count);
  std::vector<dtivtk::FiberRecord> records(most);
  vtkIdType blockBegin = 0;
  std::string why;
  const auto track = [&](vtkIdType begin, vtkIdType end) {
    dti::FiberBuffer& buffer = buffers.Local();
    for (vtkIdType s = begin; s < end; ++s)
    {
      dtivtk::FiberRecord& r = records[static_cast<std::size_t>(s - blockBegin)];
      r.result = tracker.Track(seeds.At(s), buffer);
      r.buffer = &buffer;
    }
  };
  // After each block: its fibers into the output, in seed order; the threads' buffers cleared.
  const auto gather = [&](vtkIdType begin, vtkIdType end) {
    records.resize(static_cast<std::size_t>(end - begin));
    if (!fibers.AppendBlock(begin, records, why))
      return false;
    records.resize(most);
    if (begin == 0 && end < seedCount)
    {
      // The whole output estimated from the first block, 10% over; within the budget.
      const double estimate = 1.1 * fibers.PointCount() * (static_cast<double>(seedCount) / end);
      if (estimate * 24.0 < 0.5 * budget)
        fibers.ReserveFor(static_cast<vtkIdType>(estimate)); // a hint: failure costs nothing
    }
    for (dti::FiberBuffer& buffer : buffers)
      buffer.Clear();
    blockBegin = end;
    return true;
  };
  try
  {
    if (!dtivtk::ForBlocks(this, seedCount, blocks, track, gather))
    {
      if (!why.empty())
        vtkErrorMacro("Cannot track fibers (" << seedCount << " seeds): " << why
                                               << ". The output is left empty.");
      return false; // aborted (empty output) or the output did not fit
    }
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Cannot track fibers (" << seedCount << " seeds): out of memory in the "
                  "tracking threads after " << blockBegin << " seeds. The output is left empty.");
    return false;
  }
  return true;
}

