// DTITensorFitBatch.cxx: Fitter::FitBatch, the batched linear fits (DTITensorFitLanes.h) with
// the AVX2 kernel where the CPU has it, and the one-voxel fit for the rest.
#include "DTITensorFit.h"

#include "DTITensorFitData.h"
#include "DTITensorFitLanes.h"

#include <algorithm>

namespace dti
{
namespace fit
{
namespace
{
bool CpuHasAvx2Fma()
{
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

// The AVX2 kernel where the CPU has it and the options allow it, else null (one voxel a time).
LaneKernel ChooseKernel(const Options& options)
{
  static const bool avx2 = kFitLanesAvx2 && CpuHasAvx2Fma();
  return avx2 && !options.portableKernel ? kFitLanesAvx2 : nullptr;
}

// Lane v of the kernel's results as a Result.
void Assemble(const LaneResults& r, int v, double bScale, Result& out)
{
  double p[7];
  for (int k = 0; k < 7; ++k)
    p[k] = r.p[k][v];
  out.d = TensorOf(p, bScale);
  out.s0 = r.s0[v];
  out.residual = r.residual[v];
  out.status = PositiveSemiDefinite(out.d) ? Status::Ok : Status::NonPositiveDefinite;
}
} // namespace

void Fitter::FitBatch(const double* signals, std::size_t count, Workspace& ws, Result* out) const
{
  const LaneKernel kernel = this->D ? ChooseKernel(this->D->options) : nullptr;
  if (!kernel || this->D->options.method == Method::NLLS ||
    this->D->options.method == Method::RESTORE)
  {
    for (std::size_t v = 0; v < count; ++v)
      this->Fit(signals + v * static_cast<std::size_t>(this->Volumes), ws, out[v]);
    return;
  }
  const Data& data = *this->D;
  const std::size_t n = data.kept.size();
  if (ws.lanes.size() != 5 * n * kLanes)
    ws.lanes.assign(5 * n * kLanes, 0.0);
  double* scratch = ws.lanes.data();
  const std::size_t stride = n * kLanes;
  LaneScratch lanes{ scratch, scratch + stride, scratch + 2 * stride, scratch + 3 * stride,
    scratch + 4 * stride };
  LaneScheme scheme;
  scheme.rows = data.rows.data();
  scheme.pinv = data.pinv.data();
  scheme.outer = data.outer.data();
  scheme.kept = data.kept.data();
  scheme.n = static_cast<int>(n);
  scheme.method = static_cast<int>(data.options.method);
  scheme.iterations = data.options.iterations;
  scheme.pivotTolerance = kPivotTolerance;
  LaneResults results;
  for (std::size_t first = 0; first < count; first += kLanes)
  {
    // The last batch repeats its last voxel in the lanes left over.
    const double* voxel[kLanes];
    for (int v = 0; v < kLanes; ++v)
      voxel[v] = signals + std::min(first + v, count - 1) * static_cast<std::size_t>(this->Volumes);
    kernel(scheme, voxel, lanes, results);
    const int used = static_cast<int>(std::min<std::size_t>(kLanes, count - first));
    for (int v = 0; v < used; ++v)
    {
      if (results.done[v])
        Assemble(results, v, data.bScale, out[first + v]);
      else
        this->Fit(voxel[v], ws, out[first + v]);
    }
  }
}

std::string Fitter::BatchKernel() const
{
  const Options options = this->D ? this->D->options : Options();
  const bool linear = options.method != Method::NLLS && options.method != Method::RESTORE;
  return ChooseKernel(options) && linear ? "avx2-fma" : "one voxel a call";
}
} // namespace fit
} // namespace dti
