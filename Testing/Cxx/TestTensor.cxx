// TestTensor.cxx: component orders, round trips and the finiteness check of DTITensor.h.
#include "DTITensor.h"

#include <gtest/gtest.h>

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace
{
using dti::ComponentOrder;
using dti::Tensor;

const std::array<ComponentOrder, 5> kAllOrders{ { ComponentOrder::Vtk9, ComponentOrder::Vtk6,
  ComponentOrder::Nrrd6, ComponentOrder::Mrtrix6, ComponentOrder::Dipy6 } };

const char* Name(ComponentOrder o)
{
  switch (o)
  {
    case ComponentOrder::Vtk9:
      return "Vtk9";
    case ComponentOrder::Vtk6:
      return "Vtk6";
    case ComponentOrder::Nrrd6:
      return "Nrrd6";
    case ComponentOrder::Mrtrix6:
      return "Mrtrix6";
    case ComponentOrder::Dipy6:
      return "Dipy6";
  }
  return "?";
}

// The known tensor: xx = 1, xy = 2, xz = 3, yy = 4, yz = 5, zz = 6.
Tensor KnownTensor()
{
  Tensor d;
  d << 1, 2, 3, //
    2, 4, 5,    //
    3, 5, 6;
  return d;
}

// The same tensor written by hand in each order's layout.
std::vector<double> KnownLayout(ComponentOrder o)
{
  switch (o)
  {
    case ComponentOrder::Vtk9:
      return { 1, 2, 3, 2, 4, 5, 3, 5, 6 }; // row-major
    case ComponentOrder::Vtk6:
      return { 1, 4, 6, 2, 5, 3 }; // XX YY ZZ XY YZ XZ
    case ComponentOrder::Nrrd6:
      return { 1, 2, 3, 4, 5, 6 }; // xx xy xz yy yz zz
    case ComponentOrder::Mrtrix6:
      return { 1, 4, 6, 2, 3, 5 }; // xx yy zz xy xz yz
    case ComponentOrder::Dipy6:
      return { 1, 2, 4, 3, 5, 6 }; // xx xy yy xz yz zz
  }
  return {};
}

Tensor RandomSymmetric(std::mt19937_64& rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ex(-300, 300);
  Tensor d;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = r; c < 3; ++c)
    {
      d(r, c) = d(c, r) = std::ldexp(u(rng), ex(rng) / 10);
    }
  }
  return d;
}

bool BitEqual(const Tensor& a, const Tensor& b)
{
  for (int i = 0; i < 9; ++i)
  {
    if (std::memcmp(a.data() + i, b.data() + i, sizeof(double)) != 0)
    {
      return false;
    }
  }
  return true;
}
} // namespace

TEST(Tensor, ComponentCount)
{
  EXPECT_EQ(dti::ComponentCount(ComponentOrder::Vtk9), 9);
  EXPECT_EQ(dti::ComponentCount(ComponentOrder::Vtk6), 6);
  EXPECT_EQ(dti::ComponentCount(ComponentOrder::Nrrd6), 6);
  EXPECT_EQ(dti::ComponentCount(ComponentOrder::Mrtrix6), 6);
  EXPECT_EQ(dti::ComponentCount(ComponentOrder::Dipy6), 6);
  static_assert(dti::ComponentCount(ComponentOrder::Vtk9) == 9, "constexpr");
}

TEST(Tensor, ReadKnownTensorInEveryOrder)
{
  const Tensor expected = KnownTensor();
  for (ComponentOrder o : kAllOrders)
  {
    const std::vector<double> values = KnownLayout(o);
    ASSERT_EQ(static_cast<int>(values.size()), dti::ComponentCount(o)) << Name(o);
    const Tensor d = dti::ReadTensor(values.data(), o);
    EXPECT_TRUE(BitEqual(d, expected)) << Name(o) << "\n" << d;
  }
}

TEST(Tensor, WriteKnownTensorInEveryOrder)
{
  const Tensor d = KnownTensor();
  for (ComponentOrder o : kAllOrders)
  {
    std::vector<double> values(9, -99.0);
    dti::WriteTensor(d, o, values.data());
    const std::vector<double> expected = KnownLayout(o);
    for (int i = 0; i < dti::ComponentCount(o); ++i)
    {
      EXPECT_EQ(values[i], expected[i]) << Name(o) << " index " << i;
    }
    for (int i = dti::ComponentCount(o); i < 9; ++i)
    {
      EXPECT_EQ(values[i], -99.0) << Name(o) << " wrote past its " << dti::ComponentCount(o)
                                  << " values";
    }
  }
}

TEST(Tensor, OrdersAreDistinct)
{
  // The five layouts of the same tensor must differ pairwise (except that each 6-order differs
  // from Vtk9 in length anyway): guards against two orders silently sharing one table.
  for (std::size_t a = 1; a < kAllOrders.size(); ++a)
  {
    for (std::size_t b = a + 1; b < kAllOrders.size(); ++b)
    {
      EXPECT_NE(KnownLayout(kAllOrders[a]), KnownLayout(kAllOrders[b]));
      std::vector<double> va(6), vb(6);
      dti::WriteTensor(KnownTensor(), kAllOrders[a], va.data());
      dti::WriteTensor(KnownTensor(), kAllOrders[b], vb.data());
      EXPECT_NE(va, vb) << Name(kAllOrders[a]) << " vs " << Name(kAllOrders[b]);
    }
  }
}

TEST(Tensor, RoundTripTensorWriteRead)
{
  std::mt19937_64 rng(20240601);
  for (int n = 0; n < 2000; ++n)
  {
    const Tensor d = RandomSymmetric(rng);
    for (ComponentOrder o : kAllOrders)
    {
      double values[9];
      dti::WriteTensor(d, o, values);
      const Tensor back = dti::ReadTensor(values, o);
      ASSERT_TRUE(BitEqual(back, d)) << Name(o) << "\n" << d << "\n" << back;
    }
  }
}

TEST(Tensor, RoundTripValuesReadWrite)
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int n = 0; n < 2000; ++n)
  {
    for (ComponentOrder o : kAllOrders)
    {
      const int count = dti::ComponentCount(o);
      double values[9];
      for (double& v : values)
      {
        v = u(rng);
      }
      if (o == ComponentOrder::Vtk9)
      {
        values[3] = values[1];
        values[6] = values[2];
        values[7] = values[5];
      }
      double back[9];
      dti::WriteTensor(dti::ReadTensor(values, o), o, back);
      for (int i = 0; i < count; ++i)
      {
        ASSERT_EQ(back[i], values[i]) << Name(o) << " index " << i;
      }
    }
  }
}

TEST(Tensor, ReadIsExactlySymmetric)
{
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int n = 0; n < 200; ++n)
  {
    for (ComponentOrder o : kAllOrders)
    {
      double values[9];
      for (double& v : values)
      {
        v = u(rng);
      }
      const Tensor d = dti::ReadTensor(values, o);
      EXPECT_TRUE(BitEqual(d, d.transpose().eval())) << Name(o);
    }
  }
}

TEST(Tensor, Vtk9SymmetrizesNonSymmetricInput)
{
  const double values[9] = { 1, 2, 3, 4, 5, 6, 7, 8, 9 };
  const Tensor d = dti::ReadTensor(values, ComponentOrder::Vtk9);
  Tensor expected;
  expected << 1, 3, 5, //
    3, 5, 7,           //
    5, 7, 9;
  EXPECT_TRUE(BitEqual(d, expected)) << d;

  // The mean of two huge off-diagonal copies must not overflow.
  const double big[9] = { 1, DBL_MAX, 0, 0.5 * DBL_MAX, 1, 0, 0, 0, 1 };
  const Tensor b = dti::ReadTensor(big, ComponentOrder::Vtk9);
  EXPECT_TRUE(dti::IsFinite(b));
  EXPECT_DOUBLE_EQ(b(0, 1), 0.75 * DBL_MAX);
  EXPECT_DOUBLE_EQ(b(1, 0), 0.75 * DBL_MAX);
}

TEST(Tensor, MeanOfCopiesKeepsEqualCopiesBitForBit)
{
  auto bits = [](double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  };
  // Equal copies come back unchanged, also where 0.5 a + 0.5 a would not (the smallest
  // subnormal: 0.5 of it rounds to 0) and at the ends of the range; -0 stays -0.
  const double denormMin = std::numeric_limits<double>::denorm_min();
  for (double a : { 1.0, -3.25, denormMin, 3 * denormMin, DBL_MAX, -DBL_MAX, -0.0, 1e-310 })
  {
    EXPECT_EQ(bits(dti::MeanOfCopies(a, a)), bits(a)) << a;
  }
  EXPECT_EQ(dti::MeanOfCopies(1.0, 3.0), 2.0);
  EXPECT_EQ(dti::MeanOfCopies(DBL_MAX, -DBL_MAX), 0.0);
  EXPECT_EQ(dti::MeanOfCopies(DBL_MAX, 0.5 * DBL_MAX), 0.75 * DBL_MAX);
  EXPECT_TRUE(std::isnan(dti::MeanOfCopies(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(dti::MeanOfCopies(std::nan(""), std::nan(""))));
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(dti::MeanOfCopies(inf, inf), inf);
  EXPECT_TRUE(std::isnan(dti::MeanOfCopies(inf, -inf)));
}

TEST(Tensor, WriteSixReadsOnlyTheUpperTriangle)
{
  Tensor d = KnownTensor();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  d(1, 0) = nan;
  d(2, 0) = nan;
  d(2, 1) = nan;
  for (ComponentOrder o : kAllOrders)
  {
    if (o == ComponentOrder::Vtk9)
    {
      continue;
    }
    double values[6];
    dti::WriteTensor(d, o, values);
    const std::vector<double> expected = KnownLayout(o);
    for (int i = 0; i < 6; ++i)
    {
      EXPECT_EQ(values[i], expected[i]) << Name(o) << " index " << i;
    }
  }
}

TEST(Tensor, Vtk9WriteIsRowMajor)
{
  Tensor d;
  d << 1, 2, 3, //
    4, 5, 6,    //
    7, 8, 9;
  double values[9];
  dti::WriteTensor(d, ComponentOrder::Vtk9, values);
  for (int i = 0; i < 9; ++i)
  {
    EXPECT_EQ(values[i], i + 1.0);
  }
}

TEST(Tensor, IsFinite)
{
  EXPECT_TRUE(dti::IsFinite(KnownTensor()));
  EXPECT_TRUE(dti::IsFinite(Tensor::Zero()));
  Tensor extreme = Tensor::Constant(DBL_MAX);
  extreme(0, 1) = -DBL_MAX;
  extreme(1, 1) = std::numeric_limits<double>::denorm_min();
  extreme(2, 2) = -0.0;
  EXPECT_TRUE(dti::IsFinite(extreme));

  const double bad[3] = { std::numeric_limits<double>::quiet_NaN(),
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  for (double b : bad)
  {
    for (int i = 0; i < 9; ++i)
    {
      Tensor d = KnownTensor();
      d.data()[i] = b;
      EXPECT_FALSE(dti::IsFinite(d)) << "entry " << i << " = " << b;
    }
  }
}

TEST(Tensor, NonFiniteValuesPropagateThroughRead)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (ComponentOrder o : kAllOrders)
  {
    for (int i = 0; i < dti::ComponentCount(o); ++i)
    {
      std::vector<double> values = KnownLayout(o);
      values[i] = nan;
      EXPECT_FALSE(dti::IsFinite(dti::ReadTensor(values.data(), o))) << Name(o) << " " << i;
    }
  }
}
