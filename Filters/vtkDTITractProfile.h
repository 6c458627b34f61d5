/**
 * @class vtkDTITractProfile
 * @brief The tract profile of a bundle (AFQ): a point array summarized node by node along it,
 * as DIPY 1.6's afq_profile with gaussian_weights.
 *
 * Input: fibers as polylines (vtkPolyData lines) with a one-component point array, chosen with
 * SetInputArrayToProcess(0, ...); with nothing chosen, "FA" when the fibers have it, else the
 * active point scalars. Each fiber is oriented (as the first fiber, or with its end nearer to
 * OrientTowards first), resampled to NumberOfNodes points at equal arc length with the array
 * interpolated linearly along it, and weighted at each node by its inverse Mahalanobis
 * distance to the bundle's points there (Filters/Core/DTITractProfile.h has every rule).
 *
 * Output port 0: a vtkTable, one row per node: Node, Position (arc length along the core fiber
 * from node 0, mm), Mean (weighted), StandardDeviation (weighted), Median, Percentile5,
 * Percentile95 (unweighted), FiberCount (fibers with a finite value at the node). Output port
 * 1: the core fiber (the mean of the oriented resampled fibers) as one polyline with those
 * columns as point arrays. Both carry field data SkippedFibers (fibers of fewer than 2 points,
 * zero length or non-finite points, left out), FlippedFibers and the profiled array's name
 * (ProfiledArray). A node where no fiber has a finite value gets statistics 0 and
 * FiberCount 0, with a warning (never NaN).
 *
 * Fibers are resampled in parallel and nodes computed in parallel (vtkSMPTools), each into its
 * own slot: the output is the same whatever the number of threads.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkTableAlgorithm.h>

#include <string> // for SelectScalars

class vtkDataArray;
class vtkPolyData;

namespace dti
{
namespace profile
{
struct Bundle;
struct Orientation;
} // namespace profile
} // namespace dti

class DTIFIBERSFILTERS_EXPORT vtkDTITractProfile : public vtkTableAlgorithm
{
public:
  static vtkDTITractProfile* New();
  vtkTypeMacro(vtkDTITractProfile, vtkTableAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How fibers are oriented before they are resampled.
  enum OrientationModes
  {
    ORIENT_AS_FIRST_FIBER = 0, // DIPY's orient_by_streamline with the bundle's first fiber
    ORIENT_TOWARDS_POINT = 1   // the end nearer to OrientTowards becomes node 0
  };

  ///@{
  /// Nodes per fiber (and rows of the table), 2 to 10000 (other values: an error when the
  /// filter runs). Default 100 (AFQ's and DIPY's).
  vtkSetMacro(NumberOfNodes, int);
  vtkGetMacro(NumberOfNodes, int);
  ///@}

  ///@{
  /// ORIENT_AS_FIRST_FIBER (default) or ORIENT_TOWARDS_POINT (other values: an error).
  vtkSetMacro(Orientation, int);
  vtkGetMacro(Orientation, int);
  ///@}

  ///@{
  /// The point that ORIENT_TOWARDS_POINT orients the fibers towards (world coordinates;
  /// finite, or an error with that orientation).
  vtkSetVector3Macro(OrientTowards, double);
  vtkGetVector3Macro(OrientTowards, double);
  ///@}

protected:
  vtkDTITractProfile();
  ~vtkDTITractProfile() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The array to profile (see the class comment), or null with `error` saying why.
  vtkDataArray* SelectScalars(
    vtkInformationVector** inputVector, vtkPolyData* input, std::string& error);

  /// DIPY's standard (the first fiber that can be resampled) or the point, as chosen.
  dti::profile::Orientation MakeOrientation(vtkPolyData* input) const;

  /// Orients and resamples every fiber in parallel into `bundle` (the fibers that cannot be
  /// resampled left out); false when aborted.
  bool ResampleFibers(vtkPolyData* input, vtkDataArray* scalars, dti::profile::Bundle& bundle,
    vtkIdType& flipped);

  /// False, with `error`, for a NumberOfNodes, Orientation or OrientTowards out of range.
  bool CheckParameters(std::string& error) const;

  /// Warnings about skipped fibers and non-finite values.
  void WarnAboutInput(vtkIdType fibers, vtkIdType skipped, vtkDataArray* scalars);

private:
  vtkDTITractProfile(const vtkDTITractProfile&) = delete;
  void operator=(const vtkDTITractProfile&) = delete;

  int NumberOfNodes = 100;
  int Orientation = ORIENT_AS_FIRST_FIBER;
  double OrientTowards[3] = { 0.0, 0.0, 0.0 };
};
