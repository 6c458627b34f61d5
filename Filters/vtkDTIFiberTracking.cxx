#include "vtkDTIFiberTracking.h"

#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTITensorField.h"
#include "DTITracker.h"
#include "vtkDTITensorArrays.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDTIFiberTracking);

namespace
{
using dti::Vector3;

// splitmix64: the jitter of seed k of voxel v is a pure function of (RandomSeed, v, k), so it
// does not depend on the thread that draws it.
std::uint64_t SplitMix(std::uint64_t z)
{
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double Uniform01(std::uint64_t key)
{
  return static_cast<double>(SplitMix(key) >> 11) * (1.0 / 9007199254740992.0);
}

// The seeds, generated on demand from their index (nothing per seed is stored).
struct Seeds
{
  vtkDataSet* source = nullptr; // points of the seed source, or null: built-in seeding
  const dti::TensorGrid* grid = nullptr;
  std::array<int, 3> lo{ { 0, 0, 0 } }, count{ { 0, 0, 0 } }; // voxel range of the region
  int perVoxel = 1;
  std::uint64_t key = 0;

  vtkIdType Size() const
  {
    if (this->source)
      return this->source->GetNumberOfPoints();
    return static_cast<vtkIdType>(this->count[0]) * this->count[1] * this->count[2] *
      this->perVoxel;
  }

  Vector3 At(vtkIdType s) const
  {
    if (this->source)
    {
      double x[3];
      this->source->GetPoint(s, x);
      return Vector3(x[0], x[1], x[2]);
    }
    const vtkIdType v = s / this->perVoxel;
    const int k = static_cast<int>(s % this->perVoxel);
    const vtkIdType i = v % this->count[0];
    const vtkIdType j = (v / this->count[0]) % this->count[1];
    const vtkIdType l = v / (static_cast<vtkIdType>(this->count[0]) * this->count[1]);
    Vector3 ijk(this->lo[0] + i, this->lo[1] + j, this->lo[2] + l);
    if (this->perVoxel > 1)
    {
      const std::uint64_t base = SplitMix(this->key ^ SplitMix(static_cast<std::uint64_t>(s)));
      const std::array<int, 3>& n = this->grid->Dimensions();
      for (int a = 0; a < 3; ++a)
      {
        // Uniform in the voxel's box, clipped to the domain (see DTITensorField.h).
        const double low = n[a] == 1 ? -0.5 : std::max(ijk[a] - 0.5, 0.0);
        const double high = n[a] == 1 ? 0.5 : std::min(ijk[a] + 0.5, n[a] - 1.0);
        ijk[a] = low + (high - low) * Uniform01(base + static_cast<std::uint64_t>(a));
      }
    }
    return this->grid->IndexToWorld(ijk);
  }
};

struct Record
{
  dti::FiberResult result;
  const dti::FiberBuffer* buffer = nullptr;
};

// The whole output, in seed order, before it becomes VTK arrays.
struct Output
{
  std::vector<double> points, arc, tensors, fa, length;
  std::vector<vtkIdType> offsets{ 0 }, seedIds;
  std::vector<unsigned char> reasons;
  std::array<vtkIdType, dti::kTerminationCount + 1> rejected{};
  vtkIdType steps = 0, retried = 0, adaptiveSteps = 0, shortFibers = 0;
  double errorSum = 0.0, errorMax = 0.0;

  void Append(vtkIdType seed, const Record& rec)
  {
    const dti::FiberResult& r = rec.result;
    this->steps += r.steps;
    this->retried += r.rejectedSteps;
    if (!r.kept)
    {
      if (r.tooShort)
        ++this->shortFibers;
      else
        ++this->rejected[std::min<int>(static_cast<int>(r.rejection), dti::kTerminationCount)];
      return;
    }
    const dti::FiberBuffer& b = *rec.buffer;
    const std::size_t f = r.firstPoint, n = r.pointCount;
    this->points.insert(this->points.end(), b.points.begin() + 3 * f, b.points.begin() + 3 * (f + n));
    this->arc.insert(this->arc.end(), b.arcLength.begin() + f, b.arcLength.begin() + f + n);
    if (!b.tensors.empty())
      this->tensors.insert(this->tensors.end(), b.tensors.begin() + 6 * f, b.tensors.begin() + 6 * (f + n));
    if (!b.fa.empty())
      this->fa.insert(this->fa.end(), b.fa.begin() + f, b.fa.begin() + f + n);
    this->offsets.push_back(this->offsets.back() + static_cast<vtkIdType>(n));
    this->seedIds.push_back(seed);
    this->length.push_back(r.length);
    this->reasons.push_back(static_cast<unsigned char>(r.startReason));
    this->reasons.push_back(static_cast<unsigned char>(r.endReason));
    this->adaptiveSteps += r.steps;
    this->errorSum += r.errorSum;
    this->errorMax = std::max(this->errorMax, r.errorMax);
  }
};

dti::Tensor TensorOf(const double* t)
{
  dti::Tensor d;
  d << t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2];
  return d;
}

template <class T>
vtkSmartPointer<vtkDoubleArray> DoubleArray(const char* name, int components, const T& values)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / components));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  return a;
}
} // namespace

vtkDTIFiberTracking::vtkDTIFiberTracking()
{
  this->SetNumberOfInputPorts(2);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::TENSORS);
}

vtkDTIFiberTracking::~vtkDTIFiberTracking()
{
  this->SetMaskArray(nullptr);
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

bool vtkDTIFiberTracking::CheckParameters()
{
  auto fail = [this](const std::string& what) {
    vtkErrorMacro(<< what);
    return false;
  };
  auto finite = [](double x) { return std::isfinite(x); };
  if (this->SeedingMode != SEED_VOLUME && this->SeedingMode != SEED_SLICE)
    return fail("SeedingMode is " + std::to_string(this->SeedingMode) + ": expected 0 (volume) or 1 (slice).");
  if (this->SeedSliceAxis < 0 || this->SeedSliceAxis > 2)
    return fail("SeedSliceAxis is " + std::to_string(this->SeedSliceAxis) + ": expected 0 (x), 1 (y) or 2 (z).");
  if (this->SeedSliceIndex < -1)
    return fail("SeedSliceIndex is " + std::to_string(this->SeedSliceIndex) + ": expected -1 (middle) or a slice index.");
  if (this->SeedsPerVoxel < 1 || this->SeedsPerVoxel > 1000)
    return fail("SeedsPerVoxel is " + std::to_string(this->SeedsPerVoxel) + ": expected 1 to 1000.");
  if (this->IntegrationMethod < EULER || this->IntegrationMethod > RUNGE_KUTTA_45)
    return fail("IntegrationMethod is " + std::to_string(this->IntegrationMethod) + ": expected 0 (Euler), 1 (RK2), 2 (RK4) or 3 (RK45).");
  if (this->StepUnit != MILLIMETRES && this->StepUnit != VOXELS)
    return fail("StepUnit is " + std::to_string(this->StepUnit) + ": expected 0 (mm) or 1 (voxels).");
  if (!finite(this->StepSize) || this->StepSize <= 0)
    return fail("StepSize is " + std::to_string(this->StepSize) + ": expected a finite value > 0.");
  if (!finite(this->MinimumStepSize) || this->MinimumStepSize <= 0 ||
    !finite(this->MaximumStepSize) || this->MaximumStepSize < this->MinimumStepSize)
    return fail("MinimumStepSize and MaximumStepSize are " + std::to_string(this->MinimumStepSize) +
      " and " + std::to_string(this->MaximumStepSize) + ": expected 0 < minimum <= maximum, finite.");
  if (!finite(this->Tolerance) || this->Tolerance <= 0)
    return fail("Tolerance is " + std::to_string(this->Tolerance) + ": expected a finite value > 0.");
  if (this->StoppingMeasure != FA && this->StoppingMeasure != CL)
    return fail("StoppingMeasure is " + std::to_string(this->StoppingMeasure) + ": expected 0 (FA) or 1 (cl).");
  if (!finite(this->StoppingThreshold) || this->StoppingThreshold < 0 || this->StoppingThreshold > 1)
    return fail("StoppingThreshold is " + std::to_string(this->StoppingThreshold) + ": expected a value in [0, 1].");
  if (!finite(this->MaximumAngle) || this->MaximumAngle <= 0 || this->MaximumAngle > 90)
    return fail("MaximumAngle is " + std::to_string(this->MaximumAngle) + ": expected degrees in (0, 90].");
  if (!finite(this->MaximumLength) || this->MaximumLength <= 0)
    return fail("MaximumLength is " + std::to_string(this->MaximumLength) + ": expected a finite length > 0 (mm).");
  if (!finite(this->MinimumLength) || this->MinimumLength < 0)
    return fail("MinimumLength is " + std::to_string(this->MinimumLength) + ": expected a finite length >= 0 (mm).");
  if (this->MaximumNumberOfSteps < 1)
    return fail("MaximumNumberOfSteps is " + std::to_string(this->MaximumNumberOfSteps) + ": expected at least 1.");
  if (this->TrackingDirection < BOTH || this->TrackingDirection > BACKWARD)
    return fail("TrackingDirection is " + std::to_string(this->TrackingDirection) + ": expected 0 (both), 1 (forward) or 2 (backward).");
  if (!finite(this->NegativeEigenvalueTolerance) || this->NegativeEigenvalueTolerance < 0)
    return fail("NegativeEigenvalueTolerance is " + std::to_string(this->NegativeEigenvalueTolerance) + ": expected a finite value >= 0.");
  return true;
}

int vtkDTIFiberTracking::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const auto start = std::chrono::steady_clock::now();
  vtkImageData* image = vtkImageData::GetData(inputVector[0], 0);
  vtkDataSet* source = vtkDataSet::GetData(inputVector[1], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!image || !output)
  {
    vtkErrorMacro("Expected a vtkImageData on input 0 and a vtkPolyData output.");
    return 0;
  }
  if (!this->CheckParameters())
  {
    return 1; // error reported; empty output
  }
  const vtkIdType voxels = image->GetNumberOfPoints();
  if (voxels == 0)
  {
    return 1; // an empty image: no fibers, not an error
  }

  // --- The tensor field, copied once into the core's contiguous grid. ---
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* tensors = this->GetInputArrayToProcess(0, inputVector, association);
  const char* selected = this->GetInputArrayInformation(0)->Get(vtkDataObject::FIELD_NAME());
  if (!tensors && (!selected || !*selected))
  {
    tensors = image->GetPointData()->GetTensors();
    association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  }
  std::string why;
  if (!dtivtk::CheckTensorArray(tensors, why))
  {
    vtkErrorMacro("Cannot track fibers: " << why << ".");
    return 1;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS ||
    tensors->GetNumberOfTuples() != voxels)
  {
    vtkErrorMacro("Cannot track fibers: the tensor array '"
      << tensors->GetName() << "' must be a point array with one tensor per voxel (" << voxels
      << "); trilinear interpolation needs values at the voxel centres.");
    return 1;
  }
  int dims[3];
  image->GetDimensions(dims);
  std::array<double, 9> direction;
  std::copy(image->GetDirectionMatrix()->GetData(), image->GetDirectionMatrix()->GetData() + 9,
    direction.begin());
  dti::TensorGrid grid;
  if (!grid.SetGeometry({ { dims[0], dims[1], dims[2] } },
        { { image->GetOrigin()[0], image->GetOrigin()[1], image->GetOrigin()[2] } },
        { { image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2] } }, direction,
        why))
  {
    vtkErrorMacro("Cannot track fibers: " << why << ".");
    return 1;
  }
  const dti::ComponentOrder order = dtivtk::TensorOrder(tensors);
  const double tolerance = this->NegativeEigenvalueTolerance;
  vtkSMPTools::For(0, voxels, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType v = begin; v < end; ++v)
      grid.SetTensor(static_cast<std::size_t>(v), dtivtk::ReadTensor(tensors, v, order));
    grid.ClassifyVoxels(static_cast<std::size_t>(begin), static_cast<std::size_t>(end), tolerance);
  });
  const std::size_t invalid = grid.FinishValidity();
  if (invalid > 0)
  {
    vtkWarningMacro(<< invalid << " of " << voxels << " tensors of '" << tensors->GetName()
                    << "' are NaN, Inf or have an eigenvalue below -" << tolerance
                    << " x the largest: fibers stop before the cells around them.");
  }

  // --- Optional mask (seeding and stopping). ---
  const std::string maskName = this->MaskArray ? this->MaskArray : "";
  if (!maskName.empty() && maskName != "None") // "None": the panel's entry for no mask
  {
    vtkDataArray* mask = image->GetPointData()->GetArray(maskName.c_str());
    if (!mask || mask->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("Cannot track fibers: the mask array '"
        << maskName << "' is " << (mask ? "not a 1-component point array" : "not a point array of the image")
        << ": expected one value per voxel, non-zero inside.");
      return 1;
    }
    std::vector<unsigned char>& m = grid.Mask();
    m.resize(static_cast<std::size_t>(voxels));
    vtkSMPTools::For(0, voxels, [&](vtkIdType begin, vtkIdType end) {
      for (vtkIdType v = begin; v < end; ++v)
      {
        const double value = mask->GetComponent(v, 0);
        m[v] = std::isfinite(value) && value != 0.0 ? 1 : 0;
      }
    });
  }

  // --- Seeds. ---
  Seeds seeds;
  seeds.grid = &grid;
  seeds.source = source;
  seeds.perVoxel = this->SeedsPerVoxel;
  seeds.key = SplitMix(static_cast<std::uint64_t>(static_cast<std::uint32_t>(this->RandomSeed)));
  seeds.count = { { dims[0], dims[1], dims[2] } };
  if (!source && this->SeedingMode == SEED_SLICE)
  {
    const int axis = this->SeedSliceAxis;
    const int index = this->SeedSliceIndex < 0 ? (dims[axis] - 1) / 2 : this->SeedSliceIndex;
    if (index >= dims[axis])
    {
      vtkErrorMacro("SeedSliceIndex is " << index << " but the image has " << dims[axis]
                                         << " slices along axis " << axis << ".");
      return 1;
    }
    seeds.lo[axis] = index;
    seeds.count[axis] = 1;
  }
  const vtkIdType seedCount = seeds.Size();

  // --- Tracking: blocks one after the other (progress, abort), seeds in parallel within. ---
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
  p.negativeTolerance = tolerance;
  const bool eigenOutputs = this->ComputeEigenvalues || this->ComputeE1 || this->ComputeE2 ||
    this->ComputeE3 || this->ComputeCl || this->ComputeCp || this->ComputeCs ||
    this->ComputeNormalizedEigenvalues;
  p.recordTensors = this->ComputeTensors || eigenOutputs;
  p.recordFA = this->ComputeFA;
  const dti::Tracker<dti::TensorGrid> tracker(grid, p);

  const auto trackingStart = std::chrono::steady_clock::now();
  Output out;
  vtkSMPThreadLocal<dti::FiberBuffer> buffers;
  const vtkIdType blockSize = std::max<vtkIdType>(4096, seedCount / 50);
  std::vector<Record> records(static_cast<std::size_t>(std::min(blockSize, seedCount)));
  bool aborted = false;
  for (vtkIdType first = 0; first < seedCount; first += blockSize)
  {
    if (this->CheckAbort())
    {
      aborted = true;
      break;
    }
    const vtkIdType last = std::min(seedCount, first + blockSize);
    vtkSMPTools::For(first, last, [&](vtkIdType begin, vtkIdType end) {
      dti::FiberBuffer& buffer = buffers.Local();
      for (vtkIdType s = begin; s < end; ++s)
      {
        Record& r = records[static_cast<std::size_t>(s - first)];
        r.result = tracker.Track(seeds.At(s), buffer);
        r.buffer = &buffer;
      }
    });
    for (vtkIdType s = first; s < last; ++s)
      out.Append(s, records[static_cast<std::size_t>(s - first)]);
    for (dti::FiberBuffer& buffer : buffers)
      buffer.Clear();
    this->UpdateProgress(static_cast<double>(last) / seedCount);
  }
  if (aborted)
  {
    return 1; // aborted: empty output
  }
  const double trackingTime =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - trackingStart).count();

  // --- VTK output. ---
  const vtkIdType points = static_cast<vtkIdType>(out.arc.size());
  const vtkIdType fibers = static_cast<vtkIdType>(out.seedIds.size());
  vtkNew<vtkPoints> pts;
  pts->SetData(DoubleArray("Points", 3, out.points));
  output->SetPoints(pts);
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(fibers + 1);
  std::copy(out.offsets.begin(), out.offsets.end(), offsets->GetPointer(0));
  connectivity->SetNumberOfTuples(points);
  for (vtkIdType i = 0; i < points; ++i)
    connectivity->SetValue(i, i);
  vtkNew<vtkCellArray> lines;
  lines->SetData(offsets, connectivity);
  output->SetLines(lines);

  vtkPointData* pd = output->GetPointData();
  if (this->ComputeTensors)
  {
    auto t9 = vtkSmartPointer<vtkDoubleArray>::New();
    t9->SetName(dtivtk::kTensors);
    t9->SetNumberOfComponents(9);
    t9->SetNumberOfTuples(points);
    double* d = t9->GetPointer(0);
    for (vtkIdType i = 0; i < points; ++i)
    {
      const double* t = &out.tensors[6 * i];
      const double row[9] = { t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2] };
      std::copy(row, row + 9, d + 9 * i);
    }
    pd->SetTensors(t9);
  }
  if (this->ComputeArcLength)
    pd->AddArray(DoubleArray(dtivtk::kArcLength, 1, out.arc));
  if (this->ComputeFA)
  {
    pd->AddArray(DoubleArray(dtivtk::kFA, 1, out.fa));
    pd->SetActiveScalars(dtivtk::kFA);
  }
  if (eigenOutputs)
  {
    // Full eigen-analysis of each point's tensor, frames made sign-continuous along each fiber.
    auto make = [&](bool on, const char* name, int components) -> double* {
      if (!on)
        return nullptr;
      vtkNew<vtkDoubleArray> a;
      a->SetName(name);
      a->SetNumberOfComponents(components);
      a->SetNumberOfTuples(points);
      pd->AddArray(a);
      return a->GetPointer(0);
    };
    double* values = make(this->ComputeEigenvalues, dtivtk::kEigenvalues, 3);
    double* e[3] = { make(this->ComputeE1, dtivtk::kE1, 3), make(this->ComputeE2, dtivtk::kE2, 3),
      make(this->ComputeE3, dtivtk::kE3, 3) };
    double* cl = make(this->ComputeCl, dtivtk::kCl, 1);
    double* cp = make(this->ComputeCp, dtivtk::kCp, 1);
    double* cs = make(this->ComputeCs, dtivtk::kCs, 1);
    double* normalized = make(this->ComputeNormalizedEigenvalues, dtivtk::kNormalizedEigenvalues, 3);
    vtkSMPTools::For(0, fibers, [&](vtkIdType begin, vtkIdType end) {
      for (vtkIdType f = begin; f < end; ++f)
      {
        Eigen::Matrix3d previous = Eigen::Matrix3d::Identity();
        for (vtkIdType i = out.offsets[f]; i < out.offsets[f + 1]; ++i)
        {
          const dti::EigenSystem es = dti::ComputeEigenSystem(TensorOf(&out.tensors[6 * i]));
          Eigen::Matrix3d frame = es.vectors;
          if (i > out.offsets[f])
            dti::AlignFrame(frame, previous);
          previous = frame;
          const dti::Measures m = dti::ComputeMeasures(es.values);
          for (int c = 0; c < 3; ++c)
          {
            if (values)
              values[3 * i + c] = es.values[c];
            for (int v = 0; v < 3; ++v)
              if (e[v])
                e[v][3 * i + c] = frame(c, v);
            if (normalized)
              normalized[3 * i + c] = m.normalized[c];
          }
          if (cl)
            cl[i] = m.cl;
          if (cp)
            cp[i] = m.cp;
          if (cs)
            cs[i] = m.cs;
        }
      }
    });
  }

  vtkCellData* cd = output->GetCellData();
  vtkNew<vtkIdTypeArray> fiberId, seedId;
  fiberId->SetName(dtivtk::kFiberId);
  seedId->SetName(dtivtk::kSeedId);
  fiberId->SetNumberOfTuples(fibers);
  seedId->SetNumberOfTuples(fibers);
  for (vtkIdType f = 0; f < fibers; ++f)
  {
    fiberId->SetValue(f, f);
    seedId->SetValue(f, out.seedIds[f]);
  }
  cd->AddArray(fiberId);
  cd->AddArray(seedId);
  cd->AddArray(DoubleArray(dtivtk::kLength, 1, out.length));
  vtkNew<vtkUnsignedCharArray> reasons;
  reasons->SetName(dtivtk::kTerminationReason);
  reasons->SetNumberOfComponents(2);
  reasons->SetComponentName(0, "Start");
  reasons->SetComponentName(1, "End");
  reasons->SetNumberOfTuples(fibers);
  std::copy(out.reasons.begin(), out.reasons.end(), reasons->GetPointer(0));
  cd->AddArray(reasons);

  vtkFieldData* fd = output->GetFieldData();
  auto scalar = [fd](const char* name, double value) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    fd->AddArray(a);
  };
  scalar("TrackingTime", trackingTime);
  scalar("TotalTime",
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  scalar("NumberOfSeeds", static_cast<double>(seedCount));
  scalar("NumberOfSteps", static_cast<double>(out.steps));
  scalar("ShortFibers", static_cast<double>(out.shortFibers));
  vtkNew<vtkStringArray> names;
  names->SetName("TerminationReasonNames");
  vtkNew<vtkDoubleArray> rejected;
  rejected->SetName("RejectedSeeds");
  rejected->SetNumberOfComponents(dti::kTerminationCount);
  rejected->SetNumberOfTuples(1);
  for (int r = 0; r < dti::kTerminationCount; ++r)
  {
    names->InsertNextValue(dti::TerminationName(static_cast<dti::Termination>(r)));
    rejected->SetComponent(0, r, static_cast<double>(out.rejected[r]));
    rejected->SetComponentName(r, dti::TerminationName(static_cast<dti::Termination>(r)));
  }
  fd->AddArray(names);
  fd->AddArray(rejected);
  if (p.integrator == dti::Integrator::RungeKutta45)
  {
    vtkNew<vtkDoubleArray> error;
    error->SetName("AdaptiveErrorEstimate");
    error->SetNumberOfComponents(2);
    error->SetComponentName(0, "Mean");
    error->SetComponentName(1, "Maximum");
    error->InsertNextTuple2(
      out.adaptiveSteps > 0 ? out.errorSum / out.adaptiveSteps : 0.0, out.errorMax);
    fd->AddArray(error);
    scalar("RetriedSteps", static_cast<double>(out.retried));
  }
  return 1;
}

void vtkDTIFiberTracking::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaskArray: " << (this->MaskArray ? this->MaskArray : "(none)") << "\n";
  os << indent << "SeedingMode: " << this->SeedingMode << " axis " << this->SeedSliceAxis
     << " index " << this->SeedSliceIndex << " per voxel " << this->SeedsPerVoxel
     << " random seed " << this->RandomSeed << "\n";
  os << indent << "IntegrationMethod: " << this->IntegrationMethod << " step " << this->StepSize
     << " (" << (this->StepUnit == VOXELS ? "voxels" : "mm") << ") min " << this->MinimumStepSize
     << " max " << this->MaximumStepSize << " tolerance " << this->Tolerance << "\n";
  os << indent << "Stopping: measure " << this->StoppingMeasure << " threshold "
     << this->StoppingThreshold << " angle " << this->MaximumAngle << " length "
     << this->MinimumLength << "-" << this->MaximumLength << " steps "
     << this->MaximumNumberOfSteps << " direction " << this->TrackingDirection << "\n";
}
