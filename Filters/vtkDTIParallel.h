// vtkDTIParallel.h: the plugin's filters run on threads, chosen once, when the plugin loads.
//
// Debian's ParaView 5.11 ships vtkSMPTools with the Sequential backend selected by default
// (STDThread is built in but must be asked for with VTK_SMP_BACKEND_IN_USE), so a
// vtkSMPTools::For in a plugin would run on one thread unless the user knows about that
// variable. When the plugin's filter library is loaded (in the client, pvserver and pvbatch
// alike: a static initializer of vtkDTIParallel.cxx), and nobody chose a backend (the variable is
// unset) and the active one is Sequential, it selects STDThread for the whole process, once.
// A backend chosen by the user, through the variable, is left alone: VTK_SMP_BACKEND_IN_USE=
// Sequential runs everything on one thread. ParaView's own vtkSMPTools filters run threaded too
// from then on, as they would with the variable set.
//
// Once, not per filter pass: switching the backend around each pass (as the plugin did before)
// costs nothing measurable but is global state changed under other filters' feet, and
// vtkSMPThreadLocal storage belongs to the backend active when it is used.
//
// ForBlocks: the one loop of the plugin's long filters (measures, phantom, readers, tracking,
// tensor estimation): consecutive blocks, each run in parallel, with progress and abort between
// blocks; an allocation failure in a worker thread comes back to the caller as std::bad_alloc
// (an exception must not leave a worker thread: it would terminate ParaView).
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkAlgorithm.h>
#include <vtkSMPTools.h>
#include <vtkType.h>

#include <algorithm>
#include <atomic>
#include <new>
#include <utility>

namespace dtivtk
{
/// The backend that the plugin selected when it loaded: "STDThread" when it switched from
/// Sequential, "" when it left the backend alone (the user chose one, or it was parallel).
DTIFIBERSFILTERS_EXPORT const char* BackendSelectedAtLoad();

/// How ForBlocks splits its range and reports progress.
struct Blocks
{
  vtkIdType count = 1;       ///< number of blocks (at least 1; at most the range's size)
  double progressFrom = 0.0; ///< the algorithm's progress before the first block
  double progressTo = 1.0;   ///< and after the last

  /// `n` items in blocks of about `perBlock` (at least 1, at most `most` blocks).
  static Blocks Of(vtkIdType n, vtkIdType perBlock, vtkIdType most = 20)
  {
    Blocks b;
    b.count = std::max<vtkIdType>(1, std::min<vtkIdType>(most, n / std::max<vtkIdType>(1, perBlock)));
    return b;
  }
};

/// Runs work(begin, end) over [0, n) on vtkSMPTools threads, block after block (block b is
/// [b n / count, (b + 1) n / count)); after each block, between(begin, end) runs on the calling
/// thread (return false to stop: an error the caller reports) and the progress is updated.
/// Returns false when aborted or stopped. Rethrows std::bad_alloc from a worker thread.
template <class Work, class Between>
bool ForBlocks(vtkAlgorithm* algorithm, vtkIdType n, const Blocks& blocks, Work&& work,
  Between&& between)
{
  const vtkIdType count = std::max<vtkIdType>(1, std::min<vtkIdType>(blocks.count, n));
  std::atomic<bool> outOfMemory(false);
  auto guarded = [&](vtkIdType begin, vtkIdType end) {
    try
    {
      work(begin, end);
    }
    catch (const std::bad_alloc&)
    {
      outOfMemory = true;
    }
  };
  for (vtkIdType b = 0; b < count; ++b)
  {
    if (algorithm->CheckAbort())
      return false;
    const vtkIdType begin = b * n / count, end = (b + 1) * n / count;
    vtkSMPTools::For(begin, end, guarded);
    if (outOfMemory)
      throw std::bad_alloc();
    if (!between(begin, end))
      return false;
    const double done = static_cast<double>(b + 1) / count;
    algorithm->UpdateProgress(blocks.progressFrom + (blocks.progressTo - blocks.progressFrom) * done);
  }
  return true;
}

/// ForBlocks with nothing to do between blocks.
template <class Work>
bool ForBlocks(vtkAlgorithm* algorithm, vtkIdType n, const Blocks& blocks, Work&& work)
{
  return ForBlocks(algorithm, n, blocks, std::forward<Work>(work),
    [](vtkIdType, vtkIdType) { return true; });
}
} // namespace dtivtk
