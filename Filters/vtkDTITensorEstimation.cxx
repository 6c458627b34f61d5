#include "vtkDTITensorEstimation.h"

#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTITensorFit.h"
#include "vtkDTIArrayMemory.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTITensorArrays.h"

#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <new>
#include <type_traits>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkDTITensorEstimation);

// Raw pointers into the output arrays (null when off).
struct vtkDTITensorEstimationOutputs
{
  double* tensors = nullptr;
  double* s0 = nullptr;
  double* residual = nullptr;
  unsigned char* status = nullptr;
  double* fa = nullptr;
  double* md = nullptr;
};


namespace
{
namespace fit = dti::fit;

constexpr const char* kBValues = "DWIBValues";     // vtkDTINrrdReader's names
constexpr const char* kGradients = "DWIGradients"; // (and vtkDTINiftiReader's, with bvals)

// The scheme from the input's field data; false with `error` saying what is missing.
bool ReadScheme(vtkFieldData* fd, int volumes, fit::Scheme& scheme, std::string& error)
{
  vtkDataArray* b = fd ? vtkDataArray::SafeDownCast(fd->GetAbstractArray(kBValues)) : nullptr;
  vtkDataArray* g = fd ? vtkDataArray::SafeDownCast(fd->GetAbstractArray(kGradients)) : nullptr;
  if (!b || !g)
  {
    error = std::string("the input has no gradient scheme: expected the field arrays '") +
      kBValues + "' and '" + kGradients + "' (3 components), as the DTI Nrrd Reader writes " +
      "for a DWI file and the DTI Nifti Reader writes with its BValuesFile and BVectorsFile";
    return false;
  }
  if (b->GetNumberOfComponents() != 1 || g->GetNumberOfComponents() != 3)
  {
    error = std::string("'") + kBValues + "' has " + std::to_string(b->GetNumberOfComponents()) +
      " components and '" + kGradients + "' " + std::to_string(g->GetNumberOfComponents()) +
      ", expected 1 and 3";
    return false;
  }
  if (b->GetNumberOfTuples() != volumes || g->GetNumberOfTuples() != volumes)
  {
    error = "the scheme has " + std::to_string(b->GetNumberOfTuples()) + " b-values and " +
      std::to_string(g->GetNumberOfTuples()) + " gradients for " + std::to_string(volumes) +
      " volumes (components of the DWI array), expected one of each per volume";
    return false;
  }
  for (int i = 0; i < volumes; ++i)
  {
    scheme.bValues.push_back(b->GetComponent(i, 0));
    scheme.directions.emplace_back(g->GetComponent(i, 0), g->GetComponent(i, 1),
      g->GetComponent(i, 2));
  }
  return true;
}

using Outputs = vtkDTITensorEstimationOutputs;

// Voxels converted and fitted together (FitBatch's batches are 4; 64 keeps the converted
// signals in the first-level cache for up to ~60 volumes).
constexpr vtkIdType kChunk = 64;

// Per thread: the core's scratch and one chunk's signals, results and voxel ids. Deleted by the
// filter after the run (vtkSMPThreadLocal copies its exemplar, so no owning member here).
struct Local
{
  fit::Fitter::Workspace* workspace = nullptr;
  std::vector<double> signals;
  std::vector<fit::Result> results;
  std::vector<vtkIdType> voxels;
  std::array<vtkIdType, 4> counts{ { 0, 0, 0, 0 } }; // per fit::Status
  vtkIdType empty = 0; // failed voxels whose signals are all 0 (background), not warned about
};

// Fits voxels [begin, end). Each voxel is a pure function of its own signals (FitBatch gives a
// voxel the same bits in any batch): deterministic whatever the thread count.
template <typename T>
struct FitWork
{
  const T* Signals;
  int Volumes;
  const unsigned char* Mask; // 1 inside, 0 outside; null: no mask array
  const fit::Fitter& Fitter;
  std::vector<int> B0Volumes;
  double S0MaskThreshold;
  Outputs Out;
  vtkSMPThreadLocal<Local>& Locals;

  bool MaskedOut(vtkIdType i, const double* s) const
  {
    if (this->Mask && this->Mask[i] == 0)
      return true;
    if (this->S0MaskThreshold > 0.0 && !this->B0Volumes.empty())
    {
      double sum = 0.0;
      for (int v : this->B0Volumes)
        sum += s[v];
      return !(sum / static_cast<double>(this->B0Volumes.size()) > this->S0MaskThreshold);
    }
    return false;
  }

  void Store(vtkIdType i, const fit::Result& r) const
  {
    const Outputs& o = this->Out;
    for (int k = 0; k < 9; ++k)
      o.tensors[9 * i + k] = r.d(k / 3, k % 3);
    o.s0[i] = r.s0;
    o.residual[i] = r.residual;
    o.status[i] = static_cast<unsigned char>(r.status);
    if (o.fa)
      o.fa[i] = FractionalAnisotropy(r);
    if (o.md)
      o.md[i] = r.d.trace() / 3; // DTIMeasures' MD: the mean of the unclamped eigenvalues
  }

  // FA as DTI Tensor Measures computes it (DTIMeasures.h: from the eigenvalues clamped at 0).
  // A tensor fitted Ok has no negative eigenvalue (every principal minor >= 0), so there is
  // nothing to clamp and FA = sqrt(3/2 |D - MD I|^2 / |D|^2), the same number to rounding,
  // without the eigen-analysis (which took longer than the fit). Failed and masked: 0.
  static double FractionalAnisotropy(const fit::Result& r)
  {
    if (r.status == fit::Status::NonPositiveDefinite)
    {
      const dti::EigenSystem es = dti::ComputeEigenSystem(r.d);
      return es.Valid() ? dti::ComputeMeasures(es.values).fa : 0.0;
    }
    const double scale = r.d.cwiseAbs().maxCoeff(); // divided by it: no under- or overflow
    if (r.status != fit::Status::Ok || !(scale > 0))
      return 0.0;
    const dti::Tensor u = r.d / scale;
    const double mean = u.trace() / 3;
    const double deviation = (u - mean * dti::Tensor::Identity()).squaredNorm();
    return std::min(1.0, std::sqrt(1.5 * deviation / u.squaredNorm()));
  }

  // Voxels [begin, end) a chunk at a time: the signals of the unmasked ones side by side (as
  // doubles) for FitBatch, then their results stored back in place.
  void operator()(vtkIdType begin, vtkIdType end) const
  {
    Local& local = this->Locals.Local();
    if (!local.workspace)
      local.workspace = fit::Fitter::NewWorkspace();
    const std::size_t volumes = static_cast<std::size_t>(this->Volumes);
    local.signals.resize(kChunk * volumes);
    local.results.resize(kChunk);
    local.voxels.resize(kChunk);
    for (vtkIdType first = begin; first < end; first += kChunk)
    {
      std::size_t fitted = 0;
      for (vtkIdType i = first; i < std::min(end, first + kChunk); ++i)
      {
        double* s = local.signals.data() + fitted * volumes;
        const T* in = this->Signals + i * this->Volumes;
        for (std::size_t v = 0; v < volumes; ++v)
          s[v] = static_cast<double>(in[v]);
        if (this->MaskedOut(i, s))
        {
          fit::Result masked;
          masked.status = fit::Status::Masked;
          ++local.counts[static_cast<int>(masked.status)];
          this->Store(i, masked);
        }
        else
          local.voxels[fitted++] = i;
      }
      this->Fitter.FitBatch(local.signals.data(), fitted, *local.workspace, local.results.data());
      for (std::size_t k = 0; k < fitted; ++k)
      {
        const fit::Result& result = local.results[k];
        ++local.counts[static_cast<int>(result.status) & 3];
        const double* s = local.signals.data() + k * volumes;
        if (result.status == fit::Status::Failed &&
          std::all_of(s, s + volumes, [](double x) { return x == 0.0; }))
        {
          ++local.empty;
        }
        this->Store(local.voxels[k], result);
      }
    }
  }
};

double* AddDoubles(vtkPointData* pd, const char* name, int components, vtkIdType n)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(components);
  dtivtk::AllocateTuples(array, n);
  pd->AddArray(array);
  return array->GetPointer(0);
}
} // namespace

vtkDTITensorEstimation::vtkDTITensorEstimation()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

int vtkDTITensorEstimation::FillInputPortInformation(int, vtkInformation* info)
{
  // Any dataset is accepted so that a non-image input gets this filter's own error.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkDTITensorEstimation::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The output has the input's grid; the executive copies WHOLE_EXTENT, SPACING, ORIGIN and
  // DIRECTION of an image input. Only the scalars' description changes.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (!inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
  }
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_DOUBLE, 1);
  return 1;
}

vtkDTITensorEstimation::~vtkDTITensorEstimation()
{
  this->SetMaskArray(nullptr);
}

bool vtkDTITensorEstimation::SelectMask(vtkImageData* input, vtkDataArray*& mask)
{
  mask = nullptr;
  const char* name = this->MaskArray;
  if (!name || !*name || std::string(name) == "None")
    return true;
  mask = input->GetPointData()->GetArray(name);
  if (!mask || mask->GetNumberOfComponents() != 1 ||
    mask->GetNumberOfTuples() != input->GetNumberOfPoints())
  {
    vtkErrorMacro("The mask '" << name << "' is "
                               << (mask ? "not one value per point" : "not a point array")
                               << " of the input: expected a point array of 1 component "
                               << "(0 outside the brain), or None.");
    mask = nullptr;
    return false;
  }
  return true;
}

vtkDataArray* vtkDTITensorEstimation::SelectDWI(
  vtkInformationVector** inputVector, vtkImageData* input)
{
  vtkDataArray* dwi = this->GetInputArrayToProcess(0, inputVector);
  const char* chosen = this->GetInputArrayInformation(0)->Get(vtkDataObject::FIELD_NAME());
  if (!dwi && (!chosen || !*chosen))
  {
    // No array chosen (a pvpython proxy made before its input ran): the active scalars.
    dwi = input->GetPointData()->GetScalars();
  }
  else if (!dwi && input->GetPointData()->GetScalars())
  {
    // pvpython picks the default from the active source before Input= is applied, so a
    // choice can name an array of another dataset: the input's own DWI is meant.
    dwi = input->GetPointData()->GetScalars();
    vtkWarningMacro("The DWI array '" << chosen << "' is not a point array of the input: "
                                      << "using its active scalars '" << dwi->GetName()
                                      << "' instead.");
  }
  if (!dwi)
  {
    vtkErrorMacro("The input has no DWI point array: expected scalars with one component per "
                  "diffusion-weighted volume (the DTI Nrrd Reader's 'DWI').");
    return nullptr;
  }
  if (dwi->GetNumberOfTuples() != input->GetNumberOfPoints())
  {
    vtkErrorMacro("The DWI array '" << dwi->GetName() << "' has " << dwi->GetNumberOfTuples()
                                    << " tuples for " << input->GetNumberOfPoints()
                                    << " points: expected one per point.");
    return nullptr;
  }
  return dwi;
}

bool vtkDTITensorEstimation::PrepareFit(
  vtkImageData* input, vtkDataArray* dwi, dti::fit::Fitter& fitter, std::vector<int>& b0Volumes)
{
  fit::Scheme scheme;
  std::string error;
  if (!ReadScheme(input->GetFieldData(), dwi->GetNumberOfComponents(), scheme, error))
  {
    vtkErrorMacro("Cannot estimate tensors: " << error << ".");
    return false;
  }
  if (this->FitMethod < OLS || this->FitMethod > RESTORE || this->Iterations < 1)
  {
    vtkErrorMacro("FitMethod is " << this->FitMethod << " and Iterations " << this->Iterations
                                  << ": expected 0 (OLS) to 4 (RESTORE) and at least 1.");
    return false;
  }
  fit::Options options;
  options.method = static_cast<fit::Method>(this->FitMethod);
  options.iterations = this->Iterations;
  options.b0Threshold = this->B0Threshold;
  options.maximumB = this->MaximumB;
  options.noiseSigma = this->NoiseSigma;
  if (!fitter.Prepare(scheme, options, error))
  {
    vtkErrorMacro("Cannot estimate tensors from '" << dwi->GetName() << "': " << error << ".");
    return false;
  }
  this->SchemeInformation = fitter.DescribeScheme();
  for (std::size_t v = 0; v < scheme.bValues.size(); ++v)
    if (scheme.bValues[v] <= this->B0Threshold)
      b0Volumes.push_back(static_cast<int>(v));
  return true;
}

namespace
{
// The output arrays (after the memory budget's check); false with `error`.
bool AllocateOutputs(vtkPointData* pd, vtkIdType n, bool fa, bool md, bool mask, Outputs& out,
  std::string& error)
{
  // 9 + 2 doubles, one status byte, FA and MD, the mask's bytes; nothing per volume: the
  // signals are converted one voxel at a time.
  const double bytes = static_cast<double>(n) *
    ((11.0 + (fa ? 1 : 0) + (md ? 1 : 0)) * sizeof(double) + (mask ? 2.0 : 1.0));
  if (!dtivtk::FitsMemoryBudget(bytes, "the tensor estimation's output arrays", error))
    return false;
  try
  {
    out.tensors = AddDoubles(pd, dtivtk::kTensors, 9, n);
    pd->SetActiveTensors(dtivtk::kTensors);
    out.s0 = AddDoubles(pd, "S0", 1, n);
    out.residual = AddDoubles(pd, "Residual", 1, n);
    vtkNew<vtkUnsignedCharArray> status;
    status->SetName("FitStatus");
    dtivtk::AllocateTuples(status, n);
    pd->AddArray(status);
    out.status = status->GetPointer(0);
    out.fa = fa ? AddDoubles(pd, dtivtk::kFA, 1, n) : nullptr;
    out.md = md ? AddDoubles(pd, dtivtk::kMeanDiffusivity, 1, n) : nullptr;
  }
  catch (const std::bad_alloc&)
  {
    pd->Initialize();
    error = "not enough memory for the output arrays";
    return false;
  }
  pd->SetActiveScalars("S0");
  return true;
}
} // namespace

bool vtkDTITensorEstimation::FitVoxels(vtkDataArray* dwi, const dti::fit::Fitter& fitter,
  const unsigned char* mask, const std::vector<int>& b0Volumes, const Outputs& out)
{
  const vtkIdType n = dwi->GetNumberOfTuples();
  vtkSMPThreadLocal<Local> locals;
  bool ran = false;
  auto run = [&](auto* signals) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(signals)>>;
    const FitWork<T> work{ signals, dwi->GetNumberOfComponents(), mask, fitter, b0Volumes,
      this->S0MaskThreshold, out, locals };
    // Blocks one after the other, each in parallel: progress and abort between blocks.
    const vtkIdType blocks = std::max<vtkIdType>(1, std::min<vtkIdType>(20, n / 20000));
    for (vtkIdType b = 0; b < blocks && !this->CheckAbort(); ++b)
    {
      vtkSMPTools::For(b * n / blocks, (b + 1) * n / blocks, work);
      this->UpdateProgress(static_cast<double>(b + 1) / blocks);
    }
    ran = true;
  };
  vtkDataArray* contiguous = dwi;
  vtkSmartPointer<vtkDataArray> copy;
  if (!dwi->HasStandardMemoryLayout())
  {
    // A non-AOS array (rare: a generated one) is copied once into a plain one.
    copy.TakeReference(vtkDataArray::CreateDataArray(VTK_DOUBLE));
    copy->DeepCopy(dwi);
    contiguous = copy;
  }
  switch (contiguous->GetDataType())
  {
    vtkTemplateMacro(run(static_cast<const VTK_TT*>(contiguous->GetVoidPointer(0))));
  }
  vtkIdType failed = 0, empty = 0;
  for (Local& local : locals)
  {
    fit::Fitter::DeleteWorkspace(local.workspace);
    local.workspace = nullptr;
    failed += local.counts[static_cast<int>(fit::Status::Failed)];
    empty += local.empty;
  }
  if (!ran)
  {
    vtkErrorMacro("The DWI array '" << dwi->GetName() << "' is of type "
                                    << dwi->GetDataTypeAsString() << ", expected numbers.");
    return false;
  }
  // Voxels of zeros only are the background that scanners and Slicer write outside the head:
  // FitStatus 3 like the others, but no warning (every such file would give one).
  if (failed - empty > 0 && !this->GetAbortExecute())
  {
    vtkWarningMacro(<< failed - empty << " of " << n << " voxels have no usable signal (<= 0, "
                    << "NaN or Inf, not all 0): their tensors are 0 (FitStatus = 3).");
  }
  return true;
}

int vtkDTITensorEstimation::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* data = vtkDataSet::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkImageData* input = vtkImageData::SafeDownCast(data);
  this->SchemeInformation.clear();
  if (!input || !output)
  {
    vtkErrorMacro("Expected a vtkImageData input (a DWI volume), got "
      << (data ? data->GetClassName() : "nothing") << ".");
    return 0;
  }
  output->CopyStructure(input);
  output->GetFieldData()->ShallowCopy(input->GetFieldData());
  vtkDataArray* dwi = this->SelectDWI(inputVector, input);
  fit::Fitter fitter;
  std::vector<int> b0Volumes;
  vtkDataArray* mask = nullptr;
  if (!dwi || !this->PrepareFit(input, dwi, fitter, b0Volumes) || !this->SelectMask(input, mask))
    return 0;
  const vtkIdType n = input->GetNumberOfPoints();
  Outputs out;
  std::string error;
  if (!AllocateOutputs(output->GetPointData(), n, this->ComputeFA, this->ComputeMD, mask, out,
        error))
  {
    vtkErrorMacro("Cannot estimate tensors for " << n << " voxels: " << error << ".");
    return 0;
  }
  // The mask read once into bytes (vtkDataArray::GetComponent is not thread-safe for every
  // array kind): 1 where the mask is non-zero.
  std::vector<unsigned char> inside;
  if (mask)
  {
    inside.resize(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
      inside[i] = mask->GetComponent(i, 0) != 0.0 ? 1 : 0;
  }
  if (!this->FitVoxels(dwi, fitter, mask ? inside.data() : nullptr, b0Volumes, out))
    return 0;
  if (this->GetAbortExecute())
  {
    // Aborted by the user: an empty output rather than half-fitted arrays, and no error.
    output->Initialize();
  }
  return 1;
}

void vtkDTITensorEstimation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaskArray: " << (this->MaskArray ? this->MaskArray : "(none)") << "\n";
  os << indent << "FitMethod: " << this->FitMethod << "\n";
  os << indent << "Iterations: " << this->Iterations << "\n";
  os << indent << "NoiseSigma: " << this->NoiseSigma << "\n";
  os << indent << "B0Threshold: " << this->B0Threshold << "\n";
  os << indent << "MaximumB: " << this->MaximumB << "\n";
  os << indent << "S0MaskThreshold: " << this->S0MaskThreshold << "\n";
  os << indent << "ComputeFA: " << this->ComputeFA << "\n";
  os << indent << "ComputeMD: " << this->ComputeMD << "\n";
  os << indent << "SchemeInformation: " << this->SchemeInformation << "\n";
}
