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
// spiral curl): consecutive blocks, each run in parallel, with progress and abort between
// blocks; an exception in a worker thread comes back to the caller (GuardedFor: it must not
// leave a worker thread, where it would terminate ParaView).
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkAlgorithm.h>
#include <vtkSMPTools.h>
#include <vtkType.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace dtivtk
{
/// The backend that the plugin selected when it loaded: "STDThread" when it switched from
/// Sequential, "" when it left the backend alone (the user chose one, or it was parallel).
DTIFIBERSFILTERS_EXPORT const char* BackendSelectedAtLoad();

/// vtkSMPTools::For that lets no exception out of a worker: under the STDThread backend one
/// (std::bad_alloc when memory runs out) would end the process in std::terminate. The first one
/// is kept, the remaining chunks are skipped, and it is thrown again on the calling thread after
/// the loop (std::bad_alloc as itself, anything else as std::runtime_error with its message).
/// grain 0: vtkSMPTools' own.
template <typename Work>
void GuardedFor(vtkIdType first, vtkIdType last, vtkIdType grain, Work&& work)
{
  enum : int { kNone = 0, kOutOfMemory = 1, kOther = 2 };
  std::atomic<int> failure{ kNone };
  std::string message;
  auto fail = [&](int code, const char* what) {
    int expected = kNone;
    if (failure.compare_exchange_strong(expected, code) && what)
      message = what; // only the first failure writes it
  };
  auto guarded = [&](vtkIdType begin, vtkIdType end) {
    if (failure.load(std::memory_order_relaxed) != kNone)
      return;
    try
    {
      work(begin, end);
    }
    catch (const std::bad_alloc&)
    {
      fail(kOutOfMemory, nullptr);
    }
    catch (const std::exception& e)
    {
      fail(kOther, e.what());
    }
    catch (...)
    {
      fail(kOther, "an unknown exception in a worker thread");
    }
  };
  if (grain > 0)
    vtkSMPTools::For(first, last, grain, guarded);
  else
    vtkSMPTools::For(first, last, guarded);
  if (failure == kOutOfMemory)
    throw std::bad_alloc();
  if (failure == kOther)
    throw std::runtime_error(message);
}

/// How ForBlocks splits its range and reports progress.
struct Blocks
{
  vtkIdType count = 1;       ///< number of blocks (at least 1; at most the range's size)
  double progressFrom = 0.0; ///< the algorithm's progress before the first block
  double progressTo = 1.0;   ///< and after the last
  /// 0: vtkSMPTools' default chunks; k > 0: each block cut into about k chunks (an idle thread
  /// at the end of a block waits for at most one chunk).
  vtkIdType chunksPerBlock = 0;
  /// Where block b starts (null: b n / count); must be non-decreasing, 0 at 0, n at count.
  std::function<vtkIdType(vtkIdType b)> start;

  /// `n` items in blocks of about `perBlock` (at least 1, at most `most` blocks).
  static Blocks Of(vtkIdType n, vtkIdType perBlock, vtkIdType most = 20)
  {
    Blocks b;
    b.count = std::max<vtkIdType>(1, std::min<vtkIdType>(most, n / std::max<vtkIdType>(1, perBlock)));
    return b;
  }
};

/// Runs work(begin, end) over [0, n) on vtkSMPTools threads (GuardedFor), block after block;
/// after each block, between(begin, end) runs on the calling thread (return false to stop: an
/// error the caller reports) and the progress is updated. Returns false when aborted or
/// stopped. Rethrows a worker's exception as GuardedFor does.
template <class Work, class Between>
bool ForBlocks(vtkAlgorithm* algorithm, vtkIdType n, const Blocks& blocks, Work&& work,
  Between&& between)
{
  const vtkIdType count = std::max<vtkIdType>(1, std::min<vtkIdType>(blocks.count, std::max<vtkIdType>(n, 1)));
  vtkIdType begin = 0;
  for (vtkIdType b = 0; b < count; ++b)
  {
    if (algorithm->CheckAbort())
      return false;
    const vtkIdType next = b + 1 == count ? n : (blocks.start ? blocks.start(b + 1) : (b + 1) * n / count);
    const vtkIdType end = std::max(begin, std::min(next, n));
    const vtkIdType grain =
      blocks.chunksPerBlock > 0 ? std::max<vtkIdType>(1, (end - begin) / blocks.chunksPerBlock) : 0;
    GuardedFor(begin, end, grain, work);
    if (!between(begin, end))
      return false;
    const double done = static_cast<double>(b + 1) / count;
    algorithm->UpdateProgress(blocks.progressFrom + (blocks.progressTo - blocks.progressFrom) * done);
    begin = end;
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
