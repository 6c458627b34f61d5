// DTIEigenWarmStepFma.cxx: the lockstep step of DTIEigenWarmStep.h compiled for AVX2
// with FMA contraction (CMake gives this file -mavx2 -mfma -ffp-contract=fast on x86-64 GCC and
// Clang): every a * b + c of the step becomes one fused multiply-add, ~30% fewer instructions
// and shorter dependency chains. Its results differ from the SSE2 / AVX2 step's in the last
// bits (one rounding instead of two), within the same error bounds (TestEigenWarmStart);
// on one machine every caller gets the same step, so results stay the same for any thread
// count. DTIEigenWarmStart.cxx calls it only where the CPU reports AVX2 and FMA.
#include "DTIEigenWarmStep.h"

namespace dti
{
namespace warm
{
#if defined(__AVX2__) && defined(__FMA__)
namespace
{
void StepLanesFma(Lanes& x)
{
  StepLanes(x);
}
} // namespace
void (*const kStepLanesFma)(Lanes&) = &StepLanesFma;
#else
void (*const kStepLanesFma)(Lanes&) = nullptr;
#endif
} // namespace warm
} // namespace dti
