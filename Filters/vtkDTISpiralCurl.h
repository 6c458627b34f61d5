/**
 * @class vtkDTISpiralCurl
 * @brief Spiral curls around DTI fibers (paper section 5, Eqs. 8-11): curves that wind around
 * each fiber and show the tensor's second and third eigendirections and eigenvalues.
 *
 * Input: vtkPolyData whose lines (polylines or two-point lines) are fibers, with a tensor point
 * array of 9 (row-major) or 6 (XX, YY, ZZ, XY, YZ, XZ) components chosen with
 * SetInputArrayToProcess(0, ...) (default: the active point tensors); or a composite dataset
 * (multiblock, partitioned) of such polydata, which gives a composite output of the same
 * structure, each block's curls made as for a polydata input, the fibers numbered across the
 * blocks in order (so every fiber gets its own phase) and each block's analysis cached.
 * Output: one polyline per input line, in the same order, through the points
 *
 *   C(t) = F(t) + a2 cos(W t) e2 + a3 sin(W t) e3,
 *
 * t = arc length along the fiber plus a per-fiber phase from RandomSeed; (a2, a3) = A (ln2, ln3)
 * (Eq. 10) or the CpRange mapping. Fibers with fewer than SamplesPerTurn vertices per turn are
 * resampled (positions and tensors interpolated linearly); dense fibers keep their vertices.
 * Every input point array is carried over (linearly interpolated at inserted vertices; arrays
 * that are not numeric take the nearer vertex's value), the cell and field data are passed, and
 * ComputeDisplacement adds the "Displacement" vector array C - F. All formulas and the rules for
 * degenerate tensors are in Filters/Core/DTISpiralCurl.h and docs/spiral-curl.md.
 *
 * Parallel over fibers (vtkSMPTools); every fiber is a pure function of its own data, its index
 * and the parameters, so the output is identical for any number of threads.
 *
 * Memory: before allocating, the output's size (its vertex count times the bytes per vertex of
 * the arrays it makes, and the threads' scratch) is checked against the memory budget of
 * vtkDTIMemoryBudget.h (DTIFIBERS_MEMORY_LIMIT_MB overrides it); what does not fit is refused
 * with an error, a request over half the budget (or over 1 GiB) warns. Allocation failure that
 * happens anyway (also in a worker thread) ends in an error and an empty output, not an abort.
 * Progress is reported and the abort flag checked between blocks of fibers (of about 250000
 * vertices each, where there are enough fibers).
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkPolyDataAlgorithm.h>

#include <vtkSmartPointer.h> // for the analysis

#include <memory> // for std::unique_ptr
#include <vector> // for the vertex offsets

class vtkCompositeDataIterator;
class vtkDataArray;
namespace dti
{
namespace curl
{
struct Parameters;
}
}

class DTIFIBERSFILTERS_EXPORT vtkDTISpiralCurl : public vtkPolyDataAlgorithm
{
public:
  static vtkDTISpiralCurl* New();
  vtkTypeMacro(vtkDTISpiralCurl, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Makes the output a vtkPolyData, or for a composite input a composite dataset of the input's
  /// type.
  vtkTypeBool ProcessRequest(
    vtkInformation* request, vtkInformationVector** in, vtkInformationVector* out) override;

  enum AmplitudeMappings
  {
    NORMALIZED_EIGENVALUES = 0, ///< Eq. 10: a2 = A ln2, a3 = A ln3 (default)
    CP_RANGE = 1                ///< a2 = A (cs/3 + s/2), a3 = A cs/3, s = cp stretched over CpRange
  };

  ///@{
  /// A: the largest displacement, in world units (mm). Default 2.
  vtkSetMacro(Amplitude, double);
  vtkGetMacro(Amplitude, double);
  ///@}

  ///@{
  /// W: radians per world unit of arc length (rad/mm); one turn is 2 pi / W long. Default 1.
  vtkSetMacro(Frequency, double);
  vtkGetMacro(Frequency, double);
  ///@}

  ///@{
  /// Whether each fiber gets its own phase t0 (from RandomSeed and its index). Default on.
  vtkSetMacro(RandomPhase, bool);
  vtkGetMacro(RandomPhase, bool);
  vtkBooleanMacro(RandomPhase, bool);
  ///@}

  ///@{
  /// Seed of the per-fiber phases. Default 0.
  vtkSetMacro(RandomSeed, int);
  vtkGetMacro(RandomSeed, int);
  ///@}

  ///@{
  /// Minimum number of vertices per turn; sparser segments are subdivided. Default 16.
  vtkSetMacro(SamplesPerTurn, int);
  vtkGetMacro(SamplesPerTurn, int);
  ///@}

  ///@{
  /// How the amplitudes follow the tensor (AmplitudeMappings). Default NORMALIZED_EIGENVALUES.
  vtkSetMacro(AmplitudeMapping, int);
  vtkGetMacro(AmplitudeMapping, int);
  ///@}

  ///@{
  /// [cpLow, cpHigh] of the CP_RANGE mapping. Default [0, 1] (= Eq. 10).
  vtkSetVector2Macro(CpRange, double);
  vtkGetVector2Macro(CpRange, double);
  ///@}

  ///@{
  /// Adds the point array "Displacement" (C - F, 3 components). Default off.
  vtkSetMacro(ComputeDisplacement, bool);
  vtkGetMacro(ComputeDisplacement, bool);
  vtkBooleanMacro(ComputeDisplacement, bool);
  ///@}

  ///@{
  /// Keeps the eigen-analysis of the last input (80 bytes per output vertex) so that changing
  /// only Amplitude, RandomPhase or RandomSeed recomputes the curls without it (about 10 times
  /// less CPU time than a first execution, docs/spiral-curl.md). The cache is keyed on the
  /// input's and the tensor array's modification times, the amplitude mapping and cp range, and
  /// the resampling (a new Frequency or SamplesPerTurn that resamples the fibers alike, e.g.
  /// dense fibers, keeps it). Off: nothing is kept. Default on.
  vtkSetMacro(CacheAnalysis, bool);
  vtkGetMacro(CacheAnalysis, bool);
  vtkBooleanMacro(CacheAnalysis, bool);
  ///@}

  /// Whether the last RequestData reused the cached analysis (of every block, for a composite
  /// input; for tests and benchmarks).
  vtkGetMacro(LastExecutionUsedCache, bool);

protected:
  vtkDTISpiralCurl();
  ~vtkDTISpiralCurl() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  /// Execute(), with allocation failure reported as an error and an empty output.
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Asks DTI Fiber Tracking upstream for its Tensors (vtkDTIFiberTracking::REQUEST_TENSORS).
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkDTISpiralCurl(const vtkDTISpiralCurl&) = delete;
  void operator=(const vtkDTISpiralCurl&) = delete;

  double Amplitude = 2.0;
  double Frequency = 1.0;
  bool RandomPhase = true;
  int RandomSeed = 0;
  int SamplesPerTurn = 16;
  int AmplitudeMapping = NORMALIZED_EIGENVALUES;
  double CpRange[2] = { 0.0, 1.0 };
  bool ComputeDisplacement = false;
  bool CacheAnalysis = true;
  bool LastExecutionUsedCache = false;

  // The curls (RequestData without its handling of allocation failure).
  int Execute(vtkInformationVector** inputVector, vtkInformationVector* outputVector);
  vtkIdType PlannedVertices = 0; // of the execution under way, for an out-of-memory error
  double PlannedBytes = 0.0;

  struct AnalysisCache;
  std::vector<std::unique_ptr<AnalysisCache>> Caches; // one per input block (one for polydata)

  // The curls of one polydata `input` into `output`, its fibers numbered from `firstFiber`;
  // progress goes from ProgressFrom to ProgressFrom + ProgressSpan. Returns 0 after an error
  // (reported), 1 otherwise (also after an abort: check CheckAbort).
  int CurlPolyData(vtkPolyData* input, vtkPolyData* output, const dti::curl::Parameters& p,
    vtkIdType firstFiber, std::unique_ptr<AnalysisCache>& cache);
  double ProgressFrom = 0.0;
  double ProgressSpan = 1.0;
  double Progress(double fraction) const
  {
    return this->ProgressFrom + this->ProgressSpan * fraction;
  }

  // vtkDTISpiralCurlChecks.cxx: the parameters in `p`; false after an error naming the bad one.
  bool CheckedParameters(dti::curl::Parameters& p);
  // The polydata leaves of a composite input (`it` traverses it) and their fiber count; false
  // after an error naming a block that is not polydata.
  bool CheckedBlocks(
    vtkCompositeDataIterator* it, std::vector<vtkPolyData*>& leaves, vtkIdType& allFibers);
  // The tensor array chosen (a point array of 9 or 6 components, one tuple per point, finite
  // points, only lines), or null: after an error saying what was wrong, or (noFibers) for an
  // input without lines, whose output is empty.
  vtkDataArray* CheckedInput(vtkPolyData* input, bool& noFibers);

  // The cache key of `input` into `key`, its vertex offsets (counted unless the cache has
  // them), whether the cached analysis serves (`hit`) and the memory check; false after an
  // error or an abort.
  bool Plan(vtkPolyData* input, vtkDataArray* tensors, const dti::curl::Parameters& p,
    std::unique_ptr<AnalysisCache>& cache, AnalysisCache& key, bool& hit,
    bool& verticesAreInputPoints);

  // Where each fiber starts in the output for the longest segment h (offsets has one entry per
  // fiber and the total at the end, saturated at 2^50), and whether the output vertices are
  // exactly the input points in their order (nothing resampled); false after an abort.
  bool CountVertices(vtkPolyData* input, double h, std::vector<vtkIdType>& offsets,
    bool& verticesAreInputPoints);

  // Whether the output of `offsets` fits the memory budget (an error if not, a warning if it is
  // large); `analyze`: the analysis runs too (else the curls come from the cached one).
  bool FitsMemory(vtkPolyData* input, const std::vector<vtkIdType>& offsets,
    bool verticesAreInputPoints, bool analyze);

  struct Output;
  // Resampling, eigen-analysis and carried arrays of `input` into `cache` (its offsets are set;
  // the analysis is kept in cache.analysis when that is allocated, else only used fiber by
  // fiber), and the curls of `out`. Returns the output's lines and point arrays (the input's own
  // arrays when verticesAreInputPoints), or null after an error or an abort.
  vtkSmartPointer<vtkPolyData> Analyze(vtkPolyData* input, vtkDataArray* tensors,
    const dti::curl::Parameters& p, vtkIdType firstFiber, bool verticesAreInputPoints,
    AnalysisCache& cache, const Output& out);
};
