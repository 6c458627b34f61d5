// DTIPhantomNoise.h: the phantom's noise (DTIPhantom.h, Parameters::noiseLevel), the same bits
// on every platform with IEEE doubles (private to DTIPhantom.cxx).
#pragma once

#include "DTITensor.h"

#include <cstdint>

namespace dti
{
namespace phantom
{
/// The symmetric noise tensor of voxel `voxel`: diagonal N(0, sigma^2), off-diagonal
/// N(0, sigma^2 / 2), from a counter-based generator keyed by (seed, voxel).
Tensor NoiseTensor(std::uint64_t seed, std::uint64_t voxel, double sigma);

/// d + n, entry by entry, without contraction.
Tensor AddNoise(const Tensor& d, const Tensor& n);
} // namespace phantom
} // namespace dti
