// vtkDTIFiberOutput.h: the fibers of vtkDTIFiberTracking, gathered block by block straight into
// the memory that becomes the output's arrays.
//
// Why a class of its own: the output is most of the filter's memory (a whole brain is 10^8
// points and more), so it is written once, in its final precision and layout, and never copied:
// - each column (points, FA, arc length, tensors) is one block of vtkDTIArrayMemory.h, grown
//   without a copy (mremap) and with huge pages (realloc's copies were over half of the
//   output's cost on the Circles slice when measured), filled in parallel from the threads' fiber buffers after
//   each block of seeds, and handed to a VTK array without a copy at the end;
// - single precision by default (12 bytes a point, 4 per scalar; the tracker's double results
//   are rounded once, to nearest), double on request (OutputPrecision);
// - tensors as 6 components (XX YY ZZ XY YZ XZ, VTK's symmetric order), not 9;
// - 32-bit cell offsets and connectivity while the points fit in 2^31 - 1.
// Default output (points + FA + connectivity): 20 bytes a point, plus 30 bytes a fiber.
#pragma once

#include "DTIColumn.h"
#include "DTITracker.h"

#include <vtkType.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

class vtkPolyData;

namespace dtivtk
{
/// One seed's result and the thread buffer that holds its points.
struct FiberRecord
{
  dti::FiberResult result;
  const dti::FiberBuffer* buffer = nullptr;
};

using dti::Column; ///< DTIColumn.h: the memory a VTK array adopts without a copy

struct FiberOutputOptions
{
  bool doublePrecision = false;
  bool tensors = false;   ///< keep the tensors (needed also for the eigen outputs)
  bool fa = true;
  bool arcLength = false;
};

/// Per-point columns in one precision.
template <class T>
struct PointColumns
{
  Column<T> points, tensors, fa, arc;
};

class FiberOutput
{
public:
  explicit FiberOutput(const FiberOutputOptions& options);

  /// Appends the kept fibers of seeds [first, first + records.size()) in seed order and adds
  /// up the statistics of all of them. The copy runs on vtkSMPTools threads. Returns false
  /// (with why) when the output would outgrow the memory budget (vtkDTIMemoryBudget.h) or an
  /// allocation fails; the output is then incomplete and must be dropped.
  bool AppendBlock(vtkIdType first, const std::vector<FiberRecord>& records, std::string& why);

  /// Room for about `points` points in every column (virtual memory: only what is written
  /// becomes resident), so that the columns seldom grow: each growth may move a column and
  /// cost it its huge-page alignment. False when the memory is not there (nothing changes).
  bool ReserveFor(vtkIdType points);

  vtkIdType PointCount() const { return this->Offsets.back(); }
  vtkIdType FiberCount() const { return static_cast<vtkIdType>(this->SeedIds.size()); }
  /// Bytes of the output so far (what the budget is checked against).
  double Bytes() const;

  /// Moves everything into `output`: points, lines, the point arrays switched on in the
  /// options, and the cell arrays FiberId, SeedId, Length, TerminationReason. Leaves this empty.
  /// `keepTensors` false drops the tensors after the caller has used them.
  void MoveTo(vtkPolyData* output, bool keepTensors);

  /// Tensor i as 6 doubles (for the eigen outputs, before MoveTo).
  void Tensor(vtkIdType i, double t[6]) const;
  const std::vector<vtkIdType>& FiberOffsets() const { return this->Offsets; }

  // Statistics of every seed appended.
  std::array<vtkIdType, dti::kTerminationCount + 1> rejected{};
  vtkIdType steps = 0, retried = 0, shortFibers = 0;
  vtkIdType keptSteps = 0; ///< steps of the kept fibers (the adaptive error's mean is over them)
  double errorSum = 0.0, errorMax = 0.0;

private:
  template <class T>
  bool Grow(PointColumns<T>& c, std::size_t points);
  template <class T>
  void Copy(PointColumns<T>& c, const FiberRecord& r, std::size_t at);
  template <class T>
  void MoveColumns(PointColumns<T>& c, vtkPolyData* output, bool keepTensors);

  FiberOutputOptions Options;
  PointColumns<float> Single;
  PointColumns<double> Double;
  std::vector<vtkIdType> Offsets{ 0 }, SeedIds;
  std::vector<double> Lengths;
  std::vector<unsigned char> Reasons;
  std::vector<std::size_t> Destination; ///< per record of the current block: first point
  double StartBudget = -1.0; ///< MemoryBudget() at the first block (bytes)
};
} // namespace dtivtk
