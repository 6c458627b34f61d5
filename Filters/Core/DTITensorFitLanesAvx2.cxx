// DTITensorFitLanesAvx2.cxx: the batched fit's kernel (DTITensorFitLanesKernel.h) built for
// AVX2 with FMA contraction (CMake gives this file -mavx2 -mfma -ffp-contract=fast on x86-64 GCC
// and Clang). DTITensorFitBatch.cxx calls it only where the CPU reports AVX2 and FMA; on one
// machine every voxel gets the same kernel.
#if defined(__AVX2__) && defined(__FMA__)
#include "DTITensorFitLanesKernel.h"

namespace dti
{
namespace fit
{
const LaneKernel kFitLanesAvx2 = &FitLanes;
} // namespace fit
} // namespace dti
#else
#include "DTITensorFitLanes.h"

namespace dti
{
namespace fit
{
const LaneKernel kFitLanesAvx2 = nullptr;
} // namespace fit
} // namespace dti
#endif
