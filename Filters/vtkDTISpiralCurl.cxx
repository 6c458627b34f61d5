#include "vtkDTISpiralCurl.h"

#include "DTISpiralCurl.h"
#include "vtkDTIParallel.h"
#include "vtkDTITensorArrays.h"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkBitArray.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkMath.h>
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
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h> // madvise
#endif

vtkStandardNewMacro(vtkDTISpiralCurl);

namespace
{
constexpr const char* kDisplacement = "Displacement";

// Per-thread buffers, reused from fiber to fiber (they only grow): no allocation per vertex.
struct Scratch
{
  std::vector<dti::Vector3> points;
  std::vector<dti::Tensor> tensors;
  std::vector<dti::curl::Source> sources;
  std::vector<dti::curl::Analysis> analysis; // one fiber's, when the analysis is not kept
  dti::curl::Workspace workspace;
};

// Asks the kernel to back the 2 MiB-aligned interior of a fresh, not yet touched buffer with
// transparent huge pages (Linux, THP in "madvise" or "always" mode; a no-op elsewhere). The
// first touch of new memory is the largest single cost of a first execution on a VM (one page
// fault per 4 KiB: ~200 MB of analysis and output per million curl vertices); huge pages make
// that one fault per 2 MiB. Nothing changes in the data; failures are harmless and ignored.
void AdviseHugePages(void* data, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(1) << 21;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (data && end > begin)
  {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

void AdviseHugePages(vtkAbstractArray* array)
{
  if (array->GetArrayType() == vtkAbstractArray::AoSDataArrayTemplate &&
    array->GetNumberOfValues() > 0)
  {
    AdviseHugePages(array->GetVoidPointer(0),
      static_cast<std::size_t>(array->GetNumberOfValues()) * array->GetDataTypeSize());
  }
}

// Reads points and tensors without a virtual call per tuple when the array is a plain (AOS)
// double or float array, which is what readers and filters make; other arrays go through
// vtkDataArray::GetTuple.
struct TupleReader
{
  vtkDataArray* array = nullptr;
  const double* doubles = nullptr;
  const float* floats = nullptr;
  int components = 0;

  explicit TupleReader(vtkDataArray* a)
    : array(a)
    , components(a->GetNumberOfComponents())
  {
    if (a->GetNumberOfTuples() > 0)
    {
      if (auto* d = vtkAOSDataArrayTemplate<double>::FastDownCast(a))
        doubles = d->GetPointer(0);
      else if (auto* f = vtkAOSDataArrayTemplate<float>::FastDownCast(a))
        floats = f->GetPointer(0);
    }
  }

  // Tuple i; `buffer` (components values) is used unless the doubles are read in place.
  const double* Read(vtkIdType i, double* buffer) const
  {
    if (doubles)
      return doubles + i * components;
    if (floats)
    {
      const float* f = floats + i * components;
      for (int c = 0; c < components; ++c)
        buffer[c] = f[c];
      return buffer;
    }
    array->GetTuple(i, buffer);
    return buffer;
  }
};

// Carries one numeric AOS point array over the curl vertices of one fiber: vertex k of the fiber
// is input vertex ids[sources[k].first] or, with weight w > 0, interpolated towards the next
// one, rounded for integer types as vtkDataArray::InterpolateTuple does. Typed loops: the virtual
// per-tuple calls of the generic path cost as much as an eigen-analysis.
using CarryFiberFunction = void (*)(const void* in, void* out, int components,
  const vtkIdType* ids, const dti::curl::Source* sources, vtkIdType start, vtkIdType m);

template <typename T, int Components>
void CarryFiber(const void* in, void* out, int runtimeComponents, const vtkIdType* ids,
  const dti::curl::Source* sources, vtkIdType start, vtkIdType m)
{
  // A fixed component count (the common 1, 3 and 9) unrolls the loops over components.
  const int components = Components > 0 ? Components : runtimeComponents;
  const T* x = static_cast<const T*>(in);
  T* o = static_cast<T*>(out) + start * components;
  for (vtkIdType k = 0; k < m; ++k, o += components)
  {
    const double w = sources[k].weight;
    const T* a = x + ids[sources[k].first] * components;
    if (w > 0.0)
    {
      const T* b = x + ids[sources[k].first + 1] * components;
      for (int c = 0; c < components; ++c)
      {
        vtkMath::RoundDoubleToIntegralIfNecessary(
          static_cast<double>(a[c]) * (1.0 - w) + static_cast<double>(b[c]) * w, o + c);
      }
    }
    else
    {
      for (int c = 0; c < components; ++c)
        o[c] = a[c];
    }
  }
}

template <typename T>
CarryFiberFunction CarryFiberOf(int components)
{
  switch (components)
  {
    case 1:
      return &CarryFiber<T, 1>;
    case 3:
      return &CarryFiber<T, 3>;
    case 9:
      return &CarryFiber<T, 9>;
    default:
      return &CarryFiber<T, 0>;
  }
}

// The typed carry of `in` into `out` (same type), or null when either is not an AOS array of a
// numeric type (those take the generic path).
CarryFiberFunction CarryFunctionOf(vtkAbstractArray* in, vtkAbstractArray* out)
{
  if (in->GetArrayType() != vtkAbstractArray::AoSDataArrayTemplate ||
    out->GetArrayType() != vtkAbstractArray::AoSDataArrayTemplate ||
    in->GetDataType() != out->GetDataType() || in->GetNumberOfTuples() == 0 ||
    out->GetNumberOfTuples() == 0)
  {
    return nullptr;
  }
  switch (in->GetDataType())
  {
    vtkTemplateMacro(return CarryFiberOf<VTK_TT>(in->GetNumberOfComponents()));
    default:
      return nullptr;
  }
}

} // namespace

// Where the curls of an execution go: 3 doubles per output vertex each (displacement optional).
struct vtkDTISpiralCurl::Output
{
  double* curl = nullptr;
  double* displacement = nullptr;
};

namespace
{
struct Carried
{
  vtkAbstractArray* in = nullptr;
  vtkSmartPointer<vtkAbstractArray> out;
  vtkDataArray* inData = nullptr;  // numeric and parallel-safe, else null
  vtkDataArray* outData = nullptr;
  CarryFiberFunction carry = nullptr; // typed path (AOS arrays), else the virtual tuple calls
  const void* inPointer = nullptr;
  void* outPointer = nullptr;
};

// True when every coordinate of `data` is finite (one parallel pass).
bool AllFinite(vtkDataArray* data)
{
  const TupleReader reader(data);
  vtkSMPThreadLocal<unsigned char> bad(0);
  vtkSMPTools::For(0, data->GetNumberOfTuples(), [&](vtkIdType begin, vtkIdType end) {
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

// Blocks of fibers run one after the other, each in parallel: progress and abort in between.
// Each block is cut into kChunksPerBlock chunks that the threads take in turn (vtkSMPTools'
// default, 4 per thread, left a thread idle for up to a chunk of ~1 ms at the end of every
// block: 7-10 ms of idle per thread in the 65-80 ms analysis of the helix fibers on 2 threads,
// 3 ms with 64 chunks).
constexpr vtkIdType kChunksPerBlock = 64;
template <typename Work>
bool InBlocks(vtkDTISpiralCurl* self, vtkIdType n, double progressFrom, double progressTo,
  vtkIdType blockCount, Work&& work)
{
  const vtkIdType blocks = std::max<vtkIdType>(1, std::min<vtkIdType>(blockCount, n / 1000));
  for (vtkIdType b = 0; b < blocks; ++b)
  {
    if (self->CheckAbort())
    {
      return false;
    }
    const vtkIdType first = b * n / blocks, last = (b + 1) * n / blocks;
    vtkSMPTools::For(first, last, std::max<vtkIdType>(1, (last - first) / kChunksPerBlock), work);
    self->UpdateProgress(progressFrom + (progressTo - progressFrom) * (b + 1) / blocks);
  }
  return true;
}

// "block 'name' (flat index i)", as ParaView's Multiblock Inspector shows it, for errors.
std::string BlockName(vtkCompositeDataIterator* it)
{
  std::string name = "block";
  vtkInformation* meta = it->HasCurrentMetaData() ? it->GetCurrentMetaData() : nullptr;
  if (meta && meta->Has(vtkCompositeDataSet::NAME()))
  {
    name += std::string(" '") + meta->Get(vtkCompositeDataSet::NAME()) + "'";
  }
  return name + " (flat index " + std::to_string(it->GetCurrentFlatIndex()) + ")";
}
} // namespace

// What the analysis of one execution depends on, and its results.
struct vtkDTISpiralCurl::AnalysisCache
{
  // The objects the analysis read, with their modification times. Not the input data object
  // itself: ParaView hands filters a fresh shallow copy of their input on every update.
  std::vector<std::pair<const vtkObject*, vtkMTimeType>> sources;
  double maximumSegmentLength = 0.0; ///< h of the last execution (not part of SameKey)
  int mapping = 0;
  double cpRange[2] = { 0.0, 0.0 };

  std::vector<vtkIdType> offsets;                 ///< fiber c: [offsets[c], offsets[c + 1])
  // One per output vertex. A plain array: AnalyzeFiber writes every entry, so the (80 bytes per
  // vertex) storage is not zero-filled first.
  std::unique_ptr<dti::curl::Analysis[]> analysis;
  vtkIdType capacity = 0;                         ///< entries of `analysis`
  vtkSmartPointer<vtkPolyData> skeleton;          ///< output lines and carried point arrays

  bool SameKey(const AnalysisCache& o) const
  {
    return sources == o.sources &&
      mapping == o.mapping && cpRange[0] == o.cpRange[0] && cpRange[1] == o.cpRange[1];
  }
};

vtkDTISpiralCurl::~vtkDTISpiralCurl() = default;

vtkDTISpiralCurl::vtkDTISpiralCurl()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::TENSORS);
}

int vtkDTISpiralCurl::FillInputPortInformation(int, vtkInformation* info)
{
  // Any data object, so that a wrong one gets this filter's own explanation, not the pipeline's,
  // and a composite one is taken whole (its fibers numbered across the blocks).
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  return 1;
}

int vtkDTISpiralCurl::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject"); // made by RequestDataObject
  return 1;
}

vtkTypeBool vtkDTISpiralCurl::ProcessRequest(
  vtkInformation* request, vtkInformationVector** in, vtkInformationVector* out)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA_OBJECT()))
  {
    return this->RequestDataObject(request, in, out);
  }
  return dtivtk::WithThreads([&] { return this->Superclass::ProcessRequest(request, in, out); });
}

int vtkDTISpiralCurl::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = vtkDataObject::GetData(outInfo);
  if (vtkCompositeDataSet::SafeDownCast(input))
  {
    if (!output || std::strcmp(output->GetClassName(), input->GetClassName()) != 0)
    {
      outInfo->Set(
        vtkDataObject::DATA_OBJECT(), vtkSmartPointer<vtkDataObject>::Take(input->NewInstance()));
    }
  }
  else if (!vtkPolyData::SafeDownCast(output))
  {
    outInfo->Set(vtkDataObject::DATA_OBJECT(), vtkSmartPointer<vtkPolyData>::New());
  }
  return 1;
}

int vtkDTISpiralCurl::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* inputObject = vtkDataObject::GetData(inputVector[0], 0);
  vtkDataObject* outputObject = vtkDataObject::GetData(outputVector, 0);
  this->LastExecutionUsedCache = false;
  auto* compositeInput = vtkCompositeDataSet::SafeDownCast(inputObject);
  auto* compositeOutput = vtkCompositeDataSet::SafeDownCast(outputObject);
  vtkPolyData* input = vtkPolyData::SafeDownCast(inputObject);
  vtkPolyData* output = vtkPolyData::SafeDownCast(outputObject);
  if (compositeInput && compositeOutput)
  {
    compositeOutput->Initialize();
  }
  else if (output)
  {
    output->Initialize();
  }
  if (!(compositeInput && compositeOutput) && !(input && output))
  {
    vtkErrorMacro("Expected polylines (vtkPolyData) or a composite dataset of them as input, got "
      << (inputObject ? inputObject->GetClassName() : "nothing")
      << ". Fibers from DTI Fiber Tracking or a fiber reader are polylines; other data can be "
         "converted with Extract Surface.");
    return 0;
  }

  dti::curl::Parameters p;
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
    return 0;
  }
  this->ProgressFrom = 0.0;
  this->ProgressSpan = 1.0;
  if (input)
  {
    this->Caches.resize(1);
    return this->CurlPolyData(input, output, p, 0, this->Caches[0]);
  }

  // A composite input: every leaf must be polylines. Progress is shared by fiber count.
  compositeOutput->CopyStructure(compositeInput);
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(compositeInput->NewIterator());
  std::vector<vtkPolyData*> leaves;
  vtkIdType allFibers = 0;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    auto* polyData = vtkPolyData::SafeDownCast(leaf);
    if (!polyData)
    {
      vtkErrorMacro("The input's " << BlockName(it) << " is a " << leaf->GetClassName()
                                   << ", expected polylines (vtkPolyData) in every block.");
      compositeOutput->Initialize();
      return 0;
    }
    leaves.push_back(polyData);
    allFibers += polyData->GetNumberOfLines();
  }
  this->Caches.resize(leaves.size());
  vtkIdType firstFiber = 0;
  bool allCached = true;
  std::size_t k = 0;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem(), ++k)
  {
    const vtkIdType fibers = leaves[k]->GetNumberOfLines();
    this->ProgressFrom = allFibers > 0 ? double(firstFiber) / allFibers : 0.0;
    this->ProgressSpan = allFibers > 0 ? double(fibers) / allFibers : 0.0;
    vtkNew<vtkPolyData> curls;
    if (!this->CurlPolyData(leaves[k], curls, p, firstFiber, this->Caches[k]))
    {
      vtkErrorMacro("(The error above is in the input's " << BlockName(it) << ".)");
      compositeOutput->Initialize();
      return 0;
    }
    if (this->CheckAbort())
    {
      compositeOutput->Initialize();
      return 1;
    }
    allCached = allCached && (fibers == 0 || this->LastExecutionUsedCache);
    compositeOutput->SetDataSet(it, curls);
    firstFiber += fibers;
  }
  this->LastExecutionUsedCache = allCached && allFibers > 0;
  return 1;
}

int vtkDTISpiralCurl::CurlPolyData(vtkPolyData* input, vtkPolyData* output,
  const dti::curl::Parameters& p, vtkIdType firstFiber, std::unique_ptr<AnalysisCache>& cache)
{
  this->LastExecutionUsedCache = false;
  const vtkIdType otherCells = input->GetNumberOfVerts() + input->GetNumberOfPolys() +
    input->GetNumberOfStrips();
  if (otherCells > 0)
  {
    vtkErrorMacro("Expected only lines (fibers) in the input, but it has "
      << input->GetNumberOfVerts() << " vertex, " << input->GetNumberOfPolys() << " polygon and "
      << input->GetNumberOfStrips() << " strip cells. Extract the fibers first.");
    return 0;
  }
  vtkCellArray* lines = input->GetLines();
  const vtkIdType fiberCount = lines ? lines->GetNumberOfCells() : 0;
  if (fiberCount == 0)
  {
    return 1; // no fibers: an empty output, not an error
  }

  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* tensors = this->GetInputArrayToProcess(0, input, association);
  vtkInformation* selection = this->GetInputArrayInformation(0);
  const char* selectedName = selection->Get(vtkDataObject::FIELD_NAME());
  if (!tensors && (!selectedName || !*selectedName))
  {
    tensors = input->GetPointData()->GetTensors(); // none chosen: the active tensors
    association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  }
  std::string why;
  if (!dtivtk::CheckTensorArray(tensors, why))
  {
    vtkErrorMacro("Cannot compute spiral curls: " << why << ".");
    return 0;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS ||
    input->GetPointData()->GetAbstractArray(tensors->GetName()) != tensors)
  {
    vtkErrorMacro("The tensor array '" << (tensors->GetName() ? tensors->GetName() : "")
                                       << "' is not a point array: the curls need a tensor at "
                                          "every fiber vertex.");
    return 0;
  }
  vtkPoints* inPoints = input->GetPoints();
  if (!inPoints || tensors->GetNumberOfTuples() != input->GetNumberOfPoints())
  {
    vtkErrorMacro("The tensor array has " << tensors->GetNumberOfTuples() << " tuples for "
                                          << input->GetNumberOfPoints() << " points.");
    return 0;
  }
  if (!AllFinite(inPoints->GetData()))
  {
    vtkErrorMacro("The input has points with NaN or Inf coordinates: fibers must be finite.");
    return 0;
  }

  // The cached analysis serves when neither the data nor the parameters it depends on changed.
  const double h = dti::curl::MaximumSegmentLength(p);
  AnalysisCache key;
  auto depends = [&key](vtkObject* o) { key.sources.emplace_back(o, o->GetMTime()); };
  depends(inPoints->GetData());
  depends(lines);
  depends(tensors);
  for (int a = 0; a < input->GetPointData()->GetNumberOfArrays(); ++a)
  {
    depends(input->GetPointData()->GetAbstractArray(a)); // carried arrays
  }
  key.mapping = this->AmplitudeMapping;
  key.cpRange[0] = this->CpRange[0];
  key.cpRange[1] = this->CpRange[1];
  if (!this->CacheAnalysis)
  {
    cache.reset();
  }
  // The same data and h: the same resampling, nothing to count. Otherwise the resampling is
  // known from the positions alone (cheap): equal vertex counts per fiber mean equal parts per
  // segment (every segment's count moves the same way with h), so a new Frequency or
  // SamplesPerTurn that resamples alike keeps the analysis valid.
  key.maximumSegmentLength = h;
  bool hit = cache && cache->SameKey(key);
  bool verticesAreInputPoints = false;
  if (!(hit && cache->maximumSegmentLength == h))
  {
    if (!this->CountVertices(input, h, key.offsets, verticesAreInputPoints))
    {
      return this->CheckAbort() ? 1 : 0;
    }
    hit = hit && cache->offsets == key.offsets;
    if (hit)
    {
      cache->maximumSegmentLength = h;
    }
  }
  this->LastExecutionUsedCache = hit;

  // The output points (and Displacement), filled fiber by fiber: by the analysis itself on a
  // miss (each fiber's curl is made while its analysis is in cache), else from the cache.
  const vtkIdType total = hit ? cache->offsets.back() : key.offsets.back();
  vtkNew<vtkPoints> outPoints;
  outPoints->SetDataTypeToDouble();
  outPoints->SetNumberOfPoints(total);
  AdviseHugePages(outPoints->GetData());
  Output out;
  out.curl = static_cast<vtkDoubleArray*>(outPoints->GetData())->GetPointer(0);
  vtkNew<vtkDoubleArray> displacementArray;
  if (this->ComputeDisplacement)
  {
    displacementArray->SetName(kDisplacement);
    displacementArray->SetNumberOfComponents(3);
    displacementArray->SetNumberOfTuples(total);
    AdviseHugePages(displacementArray);
    out.displacement = displacementArray->GetPointer(0);
  }
  vtkSmartPointer<vtkPolyData> skeleton; // the output's lines and carried point arrays
  if (!hit)
  {
    // The previous execution's buffers serve again where they fit: fresh memory costs a page
    // fault and the kernel's zeroing of every page on its first touch.
    std::unique_ptr<AnalysisCache> previous = std::move(cache);
    if (this->CacheAnalysis)
    {
      if (previous && previous->capacity >= total && previous->capacity <= 2 * total + 4096)
      {
        key.analysis = std::move(previous->analysis);
        key.capacity = previous->capacity;
      }
      else
      {
        key.analysis.reset(new dti::curl::Analysis[static_cast<std::size_t>(total)]);
        key.capacity = total;
        AdviseHugePages(key.analysis.get(), sizeof(dti::curl::Analysis) * total);
      }
    }
    skeleton = this->Analyze(input, tensors, p, firstFiber, verticesAreInputPoints, key, out);
    previous.reset();
    if (!skeleton)
    {
      output->Initialize();
      return this->CheckAbort() ? 1 : 0;
    }
    if (this->CacheAnalysis)
    {
      key.skeleton = skeleton;
      cache.reset(new AnalysisCache(std::move(key)));
    }
  }
  else
  {
    skeleton = cache->skeleton;
    // The curls from the cached analysis: a few ns per vertex.
    AnalysisCache& cached = *cache;
    if (!InBlocks(this, fiberCount, this->Progress(0.0), this->Progress(1.0), 5,
          [&](vtkIdType begin, vtkIdType end) {
          for (vtkIdType c = begin; c < end; ++c)
          {
            const vtkIdType start = cached.offsets[c];
            dti::curl::SynthesizeFiber(p, static_cast<std::uint64_t>(firstFiber + c),
              cached.analysis.get() + start, cached.offsets[c + 1] - start, out.curl + 3 * start,
              out.displacement ? out.displacement + 3 * start : nullptr);
          }
        }))
    {
      return 1;
    }
  }
  output->SetPoints(outPoints);
  output->SetLines(skeleton->GetLines());
  output->GetPointData()->ShallowCopy(skeleton->GetPointData());
  if (out.displacement)
  {
    output->GetPointData()->AddArray(displacementArray);
  }
  output->GetCellData()->PassData(input->GetCellData());
  output->GetFieldData()->PassData(input->GetFieldData());
  return 1;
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
          offsets[c + 1] =
            static_cast<vtkIdType>(std::min<std::int64_t>(m, kMaximumOutputVertices + 1));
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
    offsets[c + 1] = std::min<vtkIdType>(offsets[c] + offsets[c + 1], kMaximumOutputVertices + 1);
  }
  const vtkIdType total = offsets[fiberCount];
  verticesAreInputPoints = verticesAreInputPoints && total == input->GetNumberOfPoints();
  if (total > kMaximumOutputVertices)
  {
    vtkErrorMacro("The curls would need more than "
      << kMaximumOutputVertices << " vertices (SamplesPerTurn = " << this->SamplesPerTurn
      << " vertices per turn of 2 pi / Frequency = " << 2 * 3.14159265358979 / this->Frequency
      << " world units). Lower Frequency or SamplesPerTurn.");
    return false;
  }
  return true;
}

vtkSmartPointer<vtkPolyData> vtkDTISpiralCurl::Analyze(vtkPolyData* input, vtkDataArray* tensors,
  const dti::curl::Parameters& p, vtkIdType firstFiber, bool verticesAreInputPoints,
  AnalysisCache& cache, const Output& out)
{
  vtkCellArray* lines = input->GetLines();
  const TupleReader inPoints(input->GetPoints()->GetData());
  const TupleReader inTensors(tensors);
  const vtkIdType fiberCount = lines->GetNumberOfCells();
  const dti::ComponentOrder order = dtivtk::TensorOrder(tensors);
  vtkSMPThreadLocalObject<vtkIdList> localIds;
  vtkSMPThreadLocal<Scratch> localScratch;

  // Gathers fiber `c` into the thread's buffers; returns its point ids.
  auto gather = [&](vtkIdType c, vtkIdType& n) -> const vtkIdType* {
    const vtkIdType* ids = nullptr;
    lines->GetCellAtId(c, n, ids, localIds.Local());
    Scratch& s = localScratch.Local();
    dti::curl::Grown(s.points, n);
    dti::curl::Grown(s.tensors, n);
    double buffer[9];
    for (vtkIdType i = 0; i < n; ++i)
    {
      const double* x = inPoints.Read(ids[i], buffer);
      s.points[i] = dti::Vector3(x[0], x[1], x[2]);
      const double* v = inTensors.Read(ids[i], buffer);
      if (order == dti::ComponentOrder::Vtk9)
      {
        // dti::ReadTensor's Vtk9 case, inlined (an out-of-line call per vertex showed in
        // profiles).
        const double xy = dti::MeanOfCopies(v[1], v[3]), xz = dti::MeanOfCopies(v[2], v[6]),
                     yz = dti::MeanOfCopies(v[5], v[7]);
        s.tensors[i] << v[0], xy, xz, xy, v[4], yz, xz, yz, v[8];
      }
      else
      {
        s.tensors[i] = dti::ReadTensor(v, order);
      }
    }
    return ids;
  };

  const std::vector<vtkIdType>& offsets = cache.offsets;
  const vtkIdType total = offsets[fiberCount];

  // 1. The carried point arrays. When the curl vertices are the input points (no resampling,
  // points numbered fiber after fiber), the input arrays are passed as they are: no copy.
  vtkPointData* inPD = input->GetPointData();
  std::vector<Carried> carried;
  bool anySerial = false;
  for (int a = 0; a < inPD->GetNumberOfArrays() && !verticesAreInputPoints; ++a)
  {
    Carried k;
    k.in = inPD->GetAbstractArray(a); // an input "Displacement" is replaced by ours, by name
    k.out.TakeReference(k.in->NewInstance());
    k.out->SetName(k.in->GetName());
    k.out->SetNumberOfComponents(k.in->GetNumberOfComponents());
    k.out->CopyComponentNames(k.in);
    k.out->SetNumberOfTuples(total);
    if (vtkDataArray::SafeDownCast(k.in) && !vtkBitArray::SafeDownCast(k.in))
    {
      k.inData = vtkDataArray::SafeDownCast(k.in);
      k.outData = vtkDataArray::SafeDownCast(k.out);
      k.carry = CarryFunctionOf(k.in, k.out);
      if (k.carry)
      {
        AdviseHugePages(k.out);
        k.inPointer = k.in->GetVoidPointer(0);
        k.outPointer = k.out->GetVoidPointer(0);
      }
    }
    anySerial = anySerial || !k.inData;
    carried.push_back(k);
  }
  // Input point ids of the nearer vertex, only for arrays copied serially.
  std::vector<vtkIdType> nearest(anySerial ? static_cast<std::size_t>(total) : 0);

  // 2. The analysis, fiber by fiber: resampling, eigen-analysis, frames, amplitudes, and the
  // fiber's curl right away, while its analysis is in cache. The analysis goes to the cache if
  // one is kept, else to the thread's scratch.
  if (!InBlocks(this, fiberCount, this->Progress(0.1), this->Progress(1.0), 20,
        [&](vtkIdType begin, vtkIdType end) {
        for (vtkIdType c = begin; c < end; ++c)
        {
          vtkIdType n = 0;
          const vtkIdType* ids = gather(c, n);
          Scratch& s = localScratch.Local();
          const vtkIdType start = offsets[c];
          const vtkIdType m = offsets[c + 1] - start;
          dti::curl::Grown(s.sources, m);
          dti::curl::Analysis* analysis = cache.analysis.get() + start;
          if (!cache.analysis)
          {
            dti::curl::Grown(s.analysis, m);
            analysis = s.analysis.data();
          }
          dti::curl::AnalyzeFiber(p, s.points.data(), s.tensors.data(), n, s.workspace, analysis,
            carried.empty() ? nullptr : s.sources.data());
          dti::curl::SynthesizeFiber(p, static_cast<std::uint64_t>(firstFiber + c), analysis, m,
            out.curl + 3 * start, out.displacement ? out.displacement + 3 * start : nullptr);
          for (const Carried& array : carried)
          {
            if (array.carry)
            {
              array.carry(array.inPointer, array.outPointer, array.in->GetNumberOfComponents(),
                ids, s.sources.data(), start, m);
              continue;
            }
            if (!array.inData)
              continue;
            for (vtkIdType k = 0; k < m; ++k)
            {
              const dti::curl::Source& source = s.sources[k];
              const vtkIdType a = ids[source.first];
              if (source.weight > 0.0)
                array.outData->InterpolateTuple(
                  start + k, a, array.inData, ids[source.first + 1], array.inData, source.weight);
              else
                array.outData->SetTuple(start + k, a, array.inData);
            }
          }
          if (anySerial)
          {
            for (vtkIdType k = 0; k < m; ++k)
            {
              const dti::curl::Source& source = s.sources[k];
              nearest[start + k] = ids[source.first + (source.weight < 0.5 ? 0 : 1)];
            }
          }
        }
      }))
  {
    return nullptr;
  }
  for (const Carried& array : carried)
  {
    if (!array.inData)
    {
      for (vtkIdType k = 0; k < total; ++k)
        array.out->SetTuple(k, nearest[k], array.in);
    }
  }

  // 3. The skeleton: one polyline per fiber (same order, so cell data pass unchanged) and the
  // carried point arrays; the points are the curls, filled in per execution. When the curl
  // vertices are the input points in their order, the input's lines are exactly these
  // polylines and are shared (as filters that keep the structure share it).
  auto skeleton = vtkSmartPointer<vtkPolyData>::New();
  if (verticesAreInputPoints)
  {
    skeleton->SetLines(lines);
  }
  else
  {
    vtkNew<vtkIdTypeArray> cellOffsets;
    cellOffsets->SetNumberOfTuples(fiberCount + 1);
    std::copy(offsets.begin(), offsets.end(), cellOffsets->GetPointer(0));
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfTuples(total);
    AdviseHugePages(connectivity);
    vtkIdType* connectivityIds = connectivity->GetPointer(0);
    vtkSMPTools::For(0, total, [&](vtkIdType begin, vtkIdType end) {
      for (vtkIdType k = begin; k < end; ++k)
        connectivityIds[k] = k;
    });
    vtkNew<vtkCellArray> outLines;
    outLines->SetData(cellOffsets, connectivity);
    skeleton->SetLines(outLines);
  }
  vtkPointData* outPD = skeleton->GetPointData();
  if (verticesAreInputPoints)
  {
    outPD->ShallowCopy(inPD); // the same arrays and active attributes
    return skeleton;
  }
  for (const Carried& array : carried)
  {
    outPD->AddArray(array.out);
  }
  for (int attribute = 0; attribute < vtkDataSetAttributes::NUM_ATTRIBUTES; ++attribute)
  {
    vtkAbstractArray* active = inPD->GetAbstractAttribute(attribute);
    if (active && active->GetName() && outPD->GetAbstractArray(active->GetName()))
    {
      outPD->SetActiveAttribute(active->GetName(), attribute);
    }
  }
  return skeleton;
}

void vtkDTISpiralCurl::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Amplitude: " << this->Amplitude << "\n";
  os << indent << "Frequency: " << this->Frequency << "\n";
  os << indent << "RandomPhase: " << this->RandomPhase << "\n";
  os << indent << "RandomSeed: " << this->RandomSeed << "\n";
  os << indent << "SamplesPerTurn: " << this->SamplesPerTurn << "\n";
  os << indent << "AmplitudeMapping: " << this->AmplitudeMapping << "\n";
  os << indent << "CpRange: " << this->CpRange[0] << " " << this->CpRange[1] << "\n";
  os << indent << "ComputeDisplacement: " << this->ComputeDisplacement << "\n";
}
