// DTITensor.cxx: component orders of the symmetric 3x3 diffusion tensor (see DTITensor.h).
#include "DTITensor.h"

#include <cstdint>
#include <cstring>

namespace dti
{
namespace
{
// Indices (into the six values) of xx, xy, xz, yy, yz, zz for each 6-component order.
struct SixLayout
{
  int xx, xy, xz, yy, yz, zz;
};

constexpr SixLayout kVtk6{ 0, 3, 5, 1, 4, 2 };   // XX YY ZZ XY YZ XZ
constexpr SixLayout kNrrd6{ 0, 1, 2, 3, 4, 5 };  // xx xy xz yy yz zz
constexpr SixLayout kMrtrix6{ 0, 3, 4, 1, 5, 2 }; // xx yy zz xy xz yz
constexpr SixLayout kDipy6{ 0, 1, 3, 2, 4, 5 };  // xx xy yy xz yz zz

const SixLayout* LayoutOf(ComponentOrder order)
{
  switch (order)
  {
    case ComponentOrder::Vtk6:
      return &kVtk6;
    case ComponentOrder::Nrrd6:
      return &kNrrd6;
    case ComponentOrder::Mrtrix6:
      return &kMrtrix6;
    case ComponentOrder::Dipy6:
      return &kDipy6;
    case ComponentOrder::Vtk9:
      break;
  }
  return nullptr;
}
} // namespace

Tensor ReadTensor(const double* values, ComponentOrder order)
{
  Tensor d;
  if (order == ComponentOrder::Vtk9)
  {
    const double* v = values;
    const double xy = MeanOfCopies(v[1], v[3]);
    const double xz = MeanOfCopies(v[2], v[6]);
    const double yz = MeanOfCopies(v[5], v[7]);
    d << v[0], xy, xz, //
      xy, v[4], yz,    //
      xz, yz, v[8];
    return d;
  }
  const SixLayout* l = LayoutOf(order);
  if (!l)
  {
    return Tensor::Zero();
  }
  const double xx = values[l->xx], xy = values[l->xy], xz = values[l->xz];
  const double yy = values[l->yy], yz = values[l->yz], zz = values[l->zz];
  d << xx, xy, xz, //
    xy, yy, yz,    //
    xz, yz, zz;
  return d;
}

void WriteTensor(const Tensor& d, ComponentOrder order, double* values)
{
  if (order == ComponentOrder::Vtk9)
  {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        values[3 * r + c] = d(r, c);
      }
    }
    return;
  }
  const SixLayout* l = LayoutOf(order);
  if (!l)
  {
    return;
  }
  values[l->xx] = d(0, 0);
  values[l->xy] = d(0, 1);
  values[l->xz] = d(0, 2);
  values[l->yy] = d(1, 1);
  values[l->yz] = d(1, 2);
  values[l->zz] = d(2, 2);
}

bool IsFinite(const Tensor& d)
{
  // Tests the exponent bits (all ones = Inf or NaN) rather than std::isfinite, so the check
  // survives -ffast-math / -ffinite-math-only, under which compilers may fold isfinite to true.
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;
  std::uint64_t any = 0;
  for (int i = 0; i < 9; ++i)
  {
    std::uint64_t bits;
    std::memcpy(&bits, d.data() + i, sizeof bits);
    any |= static_cast<std::uint64_t>((bits & kExponent) == kExponent);
  }
  return any == 0;
}
} // namespace dti
