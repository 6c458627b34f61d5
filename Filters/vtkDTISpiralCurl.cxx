#include "vtkDTISpiralCurlInternals.h"

#include "DTIMemory.h"
#include "DTISpiralCurl.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTITensorArrays.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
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
#include <memory>
#include <new>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDTISpiralCurl);

using dtivtk::curl::AllocateTuples;
using dtivtk::curl::Carried;
using dtivtk::curl::InBlocks;
using dtivtk::curl::TupleReader;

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
} // namespace

// Where the curls of an execution go: 3 doubles per output vertex each (displacement optional).
struct vtkDTISpiralCurl::Output
{
  double* curl = nullptr;
  double* displacement = nullptr;
};

namespace
{
// The skeleton: one polyline per fiber (same order, so cell data pass unchanged) and the
// carried point arrays; the points are the curls, filled in per execution. When the curl
// vertices are the input points in their order, the input's lines are exactly these polylines
// and are shared (as filters that keep the structure share it), with the input's point arrays.
vtkSmartPointer<vtkPolyData> Skeleton(vtkPolyData* input, const std::vector<vtkIdType>& offsets,
  const std::vector<Carried>& carried, bool verticesAreInputPoints)
{
  auto skeleton = vtkSmartPointer<vtkPolyData>::New();
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = skeleton->GetPointData();
  if (verticesAreInputPoints)
  {
    skeleton->SetLines(input->GetLines());
    outPD->ShallowCopy(inPD); // the same arrays and active attributes
    return skeleton;
  }
  const vtkIdType total = offsets.back();
  vtkNew<vtkIdTypeArray> cellOffsets;
  AllocateTuples(cellOffsets, static_cast<vtkIdType>(offsets.size()));
  std::copy(offsets.begin(), offsets.end(), cellOffsets->GetPointer(0));
  vtkNew<vtkIdTypeArray> connectivity;
  AllocateTuples(connectivity, total);
  vtkIdType* connectivityIds = connectivity->GetPointer(0);
  dtivtk::curl::GuardedFor(0, total, 0, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType k = begin; k < end; ++k)
      connectivityIds[k] = k;
  });
  vtkNew<vtkCellArray> outLines;
  outLines->SetData(cellOffsets, connectivity);
  skeleton->SetLines(outLines);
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
  // One per output vertex, in a DTIMemory block (huge pages: one page fault per 2 MiB on the
  // first touch, which is most of a first execution's cost on a VM). AnalyzeFiber writes every
  // entry, so nothing is filled first.
  std::unique_ptr<dti::curl::Analysis, dti::MemoryDeleter> analysis;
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
  return this->Superclass::ProcessRequest(request, in, out);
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
  // The size checks refuse what the memory budget cannot hold; what fails anyway (memory taken
  // meanwhile, an address-space limit under a raised budget) must not end the process: every
  // allocation throws std::bad_alloc (AllocateTuples, GuardedFor), caught here.
  this->PlannedVertices = 0;
  this->PlannedBytes = 0.0;
  std::string failure;
  try
  {
    return this->Execute(inputVector, outputVector);
  }
  catch (const std::bad_alloc&)
  {
    failure = "Out of memory while computing the spiral curls";
    if (this->PlannedVertices > 0)
    {
      failure += " (" + std::to_string(this->PlannedVertices) + " vertices, about " +
        dtivtk::FormatBytes(this->PlannedBytes) + ")";
    }
    failure += ": the memory budget allowed it but the process could not get it (other "
               "processes, or an address-space limit). Lower Frequency or SamplesPerTurn, free "
               "memory, or lower the budget with DTIFIBERS_MEMORY_LIMIT_MB (MiB).";
  }
  catch (const std::exception& e)
  {
    failure = std::string("Cannot compute spiral curls: ") + e.what() + ".";
  }
  this->Caches.clear(); // whatever was half built, and the memory it holds
  this->LastExecutionUsedCache = false;
  vtkDataObject* outputObject = vtkDataObject::GetData(outputVector, 0);
  if (outputObject)
  {
    outputObject->Initialize();
  }
  vtkErrorMacro(<< failure);
  return 0;
}

int vtkDTISpiralCurl::Execute(
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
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
  if (!this->CheckedParameters(p))
  {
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
  if (!this->CheckedBlocks(it, leaves, allFibers))
  {
    compositeOutput->Initialize();
    return 0;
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
      vtkErrorMacro("(The error above is in the input's " << dtivtk::curl::BlockName(it) << ".)");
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

bool vtkDTISpiralCurl::Plan(vtkPolyData* input, vtkDataArray* tensors,
  const dti::curl::Parameters& p, std::unique_ptr<AnalysisCache>& cache, AnalysisCache& key,
  bool& hit, bool& verticesAreInputPoints)
{
  // The cached analysis serves when neither the data nor the parameters it depends on changed.
  const double h = dti::curl::MaximumSegmentLength(p);
  auto depends = [&key](vtkObject* o) { key.sources.emplace_back(o, o->GetMTime()); };
  depends(input->GetPoints()->GetData());
  depends(input->GetLines());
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
  hit = cache && cache->SameKey(key);
  if (!(hit && cache->maximumSegmentLength == h))
  {
    if (!this->CountVertices(input, h, key.offsets, verticesAreInputPoints))
    {
      return false;
    }
    hit = hit && cache->offsets == key.offsets;
    if (hit)
    {
      cache->maximumSegmentLength = h;
    }
  }
  this->LastExecutionUsedCache = hit;
  return this->FitsMemory(input, hit ? cache->offsets : key.offsets, verticesAreInputPoints, !hit);

}

int vtkDTISpiralCurl::CurlPolyData(vtkPolyData* input, vtkPolyData* output,
  const dti::curl::Parameters& p, vtkIdType firstFiber, std::unique_ptr<AnalysisCache>& cache)
{
  this->LastExecutionUsedCache = false;
  bool noFibers = false;
  vtkDataArray* tensors = this->CheckedInput(input, noFibers);
  if (!tensors)
  {
    return noFibers ? 1 : 0; // no fibers: an empty output, not an error
  }
  const vtkIdType fiberCount = input->GetLines()->GetNumberOfCells();
  AnalysisCache key;
  bool hit = false;
  bool verticesAreInputPoints = false;
  if (!this->Plan(input, tensors, p, cache, key, hit, verticesAreInputPoints))
  {
    return this->CheckAbort() ? 1 : 0;
  }

  // The output points (and Displacement), filled fiber by fiber: by the analysis itself on a
  // miss (each fiber's curl is made while its analysis is in cache), else from the cache.
  const vtkIdType total = hit ? cache->offsets.back() : key.offsets.back();
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  AllocateTuples(coordinates, total);
  vtkNew<vtkPoints> outPoints;
  outPoints->SetData(coordinates);
  Output out;
  out.curl = coordinates->GetPointer(0);
  vtkNew<vtkDoubleArray> displacementArray;
  if (this->ComputeDisplacement)
  {
    displacementArray->SetName(kDisplacement);
    displacementArray->SetNumberOfComponents(3);
    AllocateTuples(displacementArray, total);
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
        const std::size_t n = static_cast<std::size_t>(std::max<vtkIdType>(total, 1));
        void* block = dti::GrowMemory(nullptr, n * sizeof(dti::curl::Analysis));
        if (!block)
          throw std::bad_alloc();
        key.analysis.reset(static_cast<dti::curl::Analysis*>(block));
        std::uninitialized_default_construct_n(key.analysis.get(), n); // no-op constructors
        key.capacity = total;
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
        },
          &cached.offsets))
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
  bool anySerial = false;
  const std::vector<Carried> carried = verticesAreInputPoints
    ? std::vector<Carried>()
    : dtivtk::curl::CarriedArrays(inPD, total, anySerial);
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
            if (array.inData)
              dtivtk::curl::CarryGeneric(array, ids, s.sources.data(), start, m);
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
      },
        &offsets))
  {
    return nullptr;
  }
  for (const Carried& array : carried)
  {
    if (!array.inData)
    {
      for (vtkIdType k = 0; k < total; ++k)
      {
        if (k % (1 << 20) == 0 && this->CheckAbort())
          return nullptr; // one thread, a virtual call per tuple: long on big outputs
        array.out->SetTuple(k, nearest[k], array.in);
      }
    }
  }

  return Skeleton(input, offsets, carried, verticesAreInputPoints);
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
