/**
 * @class vtkDTIFiberTracking
 * @brief Streamline tractography along e1 of a trilinearly interpolated tensor field (paper
 * sections 2 and 3.1): one polyline per seed.
 *
 * Input 0: vtkImageData with a tensor point array of 9 (row-major) or 6 (XX YY ZZ XY YZ XZ)
 * components (SetInputArrayToProcess(0, ...), default the active tensors), in world
 * coordinates; origin, spacing and direction matrix are honoured. Optional MaskArray: the
 * name of a 1-component point array (non-zero = inside), which restricts both seeding and
 * tracking ("None" or empty: no mask). Input 1 (optional, SetSourceConnection): any vtkDataSet whose points are
 * the seeds; without it the built-in seeding applies (every voxel of the volume or of one slice,
 * SeedsPerVoxel jittered seeds per voxel reproducible from RandomSeed). A seed is tracked only
 * where it passes every stopping test itself (anisotropy threshold, mask, valid tensor).
 *
 * The integration (Euler, RK2, RK4, adaptive Dormand-Prince RK4(5)) and the stopping rules are
 * those of the VTK-free core, Filters/Core/DTITracker.h (tested stage by stage in
 * Testing/Cxx/TestTracking*.cxx).
 *
 * Output: vtkPolyData, one polyline per kept fiber, ordered by seed, each running from its
 * backward end through the seed to its forward end; byte-identical for any number of threads.
 * Lean by default (vtkDTIFiberOutput.h): single-precision points and arrays (OutputPrecision
 * Double keeps the tracker's doubles), 32-bit connectivity, only FA; 20 bytes a point.
 * Point arrays (each only if switched on): Tensors (6 components XX YY ZZ XY YZ XZ,
 * interpolated; also made whenever a downstream filter sets REQUEST_TENSORS, as DTI Spiral
 * Curl does), ArcLength (mm from the fiber's first point), FA (on by default), Eigenvalues,
 * E1, E2, E3 (sign-continuous along the fiber, right-handed), Cl, Cp, Cs,
 * NormalizedEigenvalues. Cell arrays: FiberId, SeedId, Length (mm),
 * TerminationReason (2 components: the first and the last end; values of dti::Termination,
 * names in the field array TerminationReasonNames). Field data: TrackingTime (s), NumberOfSeeds,
 * RejectedSeeds (by reason), NumberOfSteps, and for the adaptive method
 * AdaptiveErrorEstimate (mean and maximum accepted local error, mm).
 *
 * Regions of interest (optional; ParaView's Box, Sphere, Plane or Cylinder with their 3D
 * widgets, as DTI Fiber Selection takes them; Filters/Core/DTIRegion.h): a fiber that meets the
 * ExcludeRegion is dropped as soon as it does, its halves stop there (RejectedSeeds
 * ExcludeRegion); one that misses the IncludeRegion, or whose ends are both outside the
 * EndRegion, is dropped when it is complete (MissedRegion). The kept fibers are exactly those
 * that DTI Fiber Selection with the same regions keeps from the output without regions.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkPolyDataAlgorithm.h>

#include <chrono> // for the statistics' start time

class vtkImageData;
class vtkImplicitFunction;
class vtkInformationIntegerKey;
class vtkInformationIntegerRequestKey;
namespace dti
{
class TensorGrid;
struct TrackingParameters;
struct RegionSet;
}
namespace dtivtk
{
class FiberOutput;
struct FiberSeeds;
}

class DTIFIBERSFILTERS_EXPORT vtkDTIFiberTracking : public vtkPolyDataAlgorithm
{
public:
  static vtkDTIFiberTracking* New();
  vtkTypeMacro(vtkDTIFiberTracking, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;


  /// The seed points (port 1, optional). Without it, the built-in seeding applies.
  void SetSourceConnection(vtkAlgorithmOutput* output);

  /// Set to 1 on this filter's output information by a downstream filter's
  /// RequestUpdateExtent (DTI Spiral Curl does) to get the interpolated Tensors whatever
  /// ComputeTensors says: the lean default output stays lean until a consumer needs more. A
  /// changed request re-executes the filter (vtkInformationIntegerRequestKey).
  static vtkInformationIntegerRequestKey* REQUEST_TENSORS();
  /// Where the output's information records what the last execution was asked for.
  static vtkInformationIntegerKey* DATA_TENSORS();

  enum OutputPrecisions
  {
    SINGLE_PRECISION = 0, ///< float points and arrays (default: display, curls)
    DOUBLE_PRECISION = 1  ///< the tracker's doubles, unrounded
  };

  enum SeedingModes
  {
    SEED_VOLUME = 0, ///< every voxel of the image
    SEED_SLICE = 1   ///< every voxel of one slice (paper Fig. 5)
  };
  enum Integrators
  {
    EULER = 0,
    RUNGE_KUTTA_2 = 1,
    RUNGE_KUTTA_4 = 2,
    RUNGE_KUTTA_45 = 3
  };
  enum StepUnits
  {
    MILLIMETRES = 0, ///< world units
    VOXELS = 1       ///< multiples of the smallest voxel spacing
  };
  enum Measures
  {
    FA = 0,
    CL = 1
  };
  enum Directions
  {
    BOTH = 0,
    FORWARD = 1, ///< along +e1 of the seed (largest component positive)
    BACKWARD = 2
  };

  ///@{ Mask point array (non-zero = inside) for seeding and tracking; null, "" or "None": none.
  vtkSetStringMacro(MaskArray);
  vtkGetStringMacro(MaskArray);
  ///@}

  ///@{ Seeding (built-in, when no seed source is connected).
  vtkSetMacro(SeedingMode, int);
  vtkGetMacro(SeedingMode, int);
  vtkSetMacro(SeedSliceAxis, int); ///< 0 x (i), 1 y (j), 2 z (k)
  vtkGetMacro(SeedSliceAxis, int);
  vtkSetMacro(SeedSliceIndex, int); ///< index along the axis; -1 = the middle slice
  vtkGetMacro(SeedSliceIndex, int);
  vtkSetMacro(SeedsPerVoxel, int); ///< 1 = the voxel centre; more = uniform jitter in the voxel
  vtkGetMacro(SeedsPerVoxel, int);
  vtkSetMacro(RandomSeed, int);
  vtkGetMacro(RandomSeed, int);
  ///@}

  ///@{ Integration.
  vtkSetMacro(IntegrationMethod, int);
  vtkGetMacro(IntegrationMethod, int);
  vtkSetMacro(StepUnit, int);
  vtkGetMacro(StepUnit, int);
  vtkSetMacro(StepSize, double);
  vtkGetMacro(StepSize, double);
  vtkSetMacro(MinimumStepSize, double);
  vtkGetMacro(MinimumStepSize, double);
  vtkSetMacro(MaximumStepSize, double);
  vtkGetMacro(MaximumStepSize, double);
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{ Stopping.
  vtkSetMacro(StoppingMeasure, int);
  vtkGetMacro(StoppingMeasure, int);
  vtkSetMacro(StoppingThreshold, double);
  vtkGetMacro(StoppingThreshold, double);
  vtkSetMacro(MaximumAngle, double);
  vtkGetMacro(MaximumAngle, double);
  vtkSetMacro(MaximumLength, double);
  vtkGetMacro(MaximumLength, double);
  vtkSetMacro(MinimumLength, double);
  vtkGetMacro(MinimumLength, double);
  vtkSetMacro(MaximumNumberOfSteps, int);
  vtkGetMacro(MaximumNumberOfSteps, int);
  vtkSetMacro(TrackingDirection, int);
  vtkGetMacro(TrackingDirection, int);
  vtkSetMacro(NegativeEigenvalueTolerance, double);
  vtkGetMacro(NegativeEigenvalueTolerance, double);
  ///@}

  ///@{ Regions of interest (null: none); see the class documentation.
  void SetIncludeRegion(vtkImplicitFunction* region);
  vtkGetObjectMacro(IncludeRegion, vtkImplicitFunction);
  void SetExcludeRegion(vtkImplicitFunction* region);
  vtkGetObjectMacro(ExcludeRegion, vtkImplicitFunction);
  void SetEndRegion(vtkImplicitFunction* region);
  vtkGetObjectMacro(EndRegion, vtkImplicitFunction);
  ///@}
  /// Also the regions' modification times: moving a widget re-executes the filter.
  vtkMTimeType GetMTime() override;
  ///@{ Precision of the points and point arrays (OutputPrecisions), default single.
  vtkSetMacro(OutputPrecision, int);
  vtkGetMacro(OutputPrecision, int);
  ///@}

  ///@{ Output point arrays (an array that is off is not computed).
  vtkSetMacro(ComputeTensors, bool);
  vtkGetMacro(ComputeTensors, bool);
  vtkSetMacro(ComputeArcLength, bool);
  vtkGetMacro(ComputeArcLength, bool);
  vtkSetMacro(ComputeFA, bool);
  vtkGetMacro(ComputeFA, bool);
  vtkSetMacro(ComputeEigenvalues, bool);
  vtkGetMacro(ComputeEigenvalues, bool);
  vtkSetMacro(ComputeE1, bool);
  vtkGetMacro(ComputeE1, bool);
  vtkSetMacro(ComputeE2, bool);
  vtkGetMacro(ComputeE2, bool);
  vtkSetMacro(ComputeE3, bool);
  vtkGetMacro(ComputeE3, bool);
  vtkSetMacro(ComputeCl, bool);
  vtkGetMacro(ComputeCl, bool);
  vtkSetMacro(ComputeCp, bool);
  vtkGetMacro(ComputeCp, bool);
  vtkSetMacro(ComputeCs, bool);
  vtkGetMacro(ComputeCs, bool);
  vtkSetMacro(ComputeNormalizedEigenvalues, bool);
  vtkGetMacro(ComputeNormalizedEigenvalues, bool);
  ///@}

protected:
  vtkDTIFiberTracking();
  ~vtkDTIFiberTracking() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkDTIFiberTracking(const vtkDTIFiberTracking&) = delete;
  void operator=(const vtkDTIFiberTracking&) = delete;

  // The stages of RequestData, in order; each reports its own errors and returns false on one.
  bool CheckParameters();
  bool BuildGrid(vtkImageData* image, vtkInformationVector** inputVector, dti::TensorGrid& grid);
  bool ApplyMask(vtkImageData* image, dti::TensorGrid& grid);
  bool MakeSeeds(vtkImageData* image, vtkDataSet* source, const dti::TensorGrid& grid,
    dtivtk::FiberSeeds& seeds);
  dti::TrackingParameters Parameters(const dti::TensorGrid& grid, bool tensorsRequested) const;
  bool CheckReach(const dti::TensorGrid& grid, const dti::TrackingParameters& p);
  bool MakeRegions(dti::RegionSet& regions);
  bool Track(const dti::TensorGrid& grid, const dti::TrackingParameters& p,
    const dtivtk::FiberSeeds& seeds, dtivtk::FiberOutput& fibers);
  void WriteEigenOutputs(const dtivtk::FiberOutput& fibers, vtkPolyData* output);
  void WriteStatistics(const dtivtk::FiberOutput& fibers, vtkIdType seedCount,
    const dti::TrackingParameters& p, double trackingTime,
    std::chrono::steady_clock::time_point start, vtkPolyData* output);
  void ReportEmpty(const dtivtk::FiberOutput& fibers, vtkIdType seedCount, vtkPolyData* output);
  bool EigenOutputs() const;

  char* MaskArray = nullptr;
  vtkImplicitFunction* IncludeRegion = nullptr;
  vtkImplicitFunction* ExcludeRegion = nullptr;
  vtkImplicitFunction* EndRegion = nullptr;
  int SeedingMode = SEED_VOLUME;
  int SeedSliceAxis = 2;
  int SeedSliceIndex = -1;
  int SeedsPerVoxel = 1;
  int RandomSeed = 0;
  int IntegrationMethod = RUNGE_KUTTA_4;
  int StepUnit = VOXELS;
  double StepSize = 0.5;
  double MinimumStepSize = 0.01;
  double MaximumStepSize = 2.0;
  double Tolerance = 1e-4;
  int StoppingMeasure = FA;
  double StoppingThreshold = 0.2;
  double MaximumAngle = 45.0;
  double MaximumLength = 200.0;
  double MinimumLength = 0.0;
  int MaximumNumberOfSteps = 10000;
  int TrackingDirection = BOTH;
  double NegativeEigenvalueTolerance = 0.01;
  int OutputPrecision = SINGLE_PRECISION;
  bool ComputeTensors = false;
  bool ComputeArcLength = false;
  bool ComputeFA = true;
  bool ComputeEigenvalues = false;
  bool ComputeE1 = false;
  bool ComputeE2 = false;
  bool ComputeE3 = false;
  bool ComputeCl = false;
  bool ComputeCp = false;
  bool ComputeCs = false;
  bool ComputeNormalizedEigenvalues = false;
};
