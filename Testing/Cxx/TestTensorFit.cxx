// TestTensorFit.cxx: the DWI tensor fit of DTITensorFit.h on synthetic signals from known
// tensors (S_i = S0 exp(-b_i g_i^T D g_i) evaluated here, independently of the fitter).
#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTITensorFit.h"
#include "TensorFitSignals.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using dti::Tensor;
using dti::Vector3;
using dti::fit::Fitter;
using dti::fit::Method;
using dti::fit::Options;
using dti::fit::Result;
using dti::fit::Scheme;
using dti::fit::Status;

constexpr Method kMethods[] = { Method::OLS, Method::WLS, Method::IWLS, Method::NLLS };
const char* Name(Method m)
{
  static const char* names[] = { "OLS", "WLS", "IWLS", "NLLS" };
  return names[static_cast<int>(m)];
}

Result FitOne(const Scheme& s, const Options& o, const std::vector<double>& signals)
{
  Fitter fitter;
  std::string error;
  EXPECT_TRUE(fitter.Prepare(s, o, error)) << error;
  Fitter::Workspace* w = Fitter::NewWorkspace();
  Result r;
  fitter.Fit(signals.data(), *w, r);
  Fitter::DeleteWorkspace(w);
  return r;
}

double RelativeError(const Tensor& a, const Tensor& b)
{
  return (a - b).norm() / b.norm();
}

struct Shape
{
  const char* name;
  Vector3 lambda;
};
const Shape kShapes[] = {
  { "prolate", Vector3(1.7e-3, 0.3e-3, 0.3e-3) },
  { "oblate", Vector3(1.4e-3, 1.2e-3, 0.2e-3) },
  { "free water", Vector3(3e-3, 3e-3, 3e-3) },
  { "very anisotropic", Vector3(3e-3, 1e-5, 1e-5) },
};
} // namespace

TEST(TensorFit, NoiseFreeEveryMethodRecoversTheTensor)
{
  const Scheme scheme = MakeScheme(2, 30, { 1000 });
  for (Method m : kMethods)
    for (const Shape& shape : kShapes)
      for (int k = 0; k < 5; ++k)
      {
        const Tensor d = Rotated(shape.lambda, Vector3(1, 0.3 * k, -0.7 + k), 0.4 + 0.5 * k);
        Options o;
        o.method = m;
        const Result r = FitOne(scheme, o, Signals(scheme, d, 800));
        SCOPED_TRACE(std::string(Name(m)) + " " + shape.name);
        EXPECT_EQ(r.status, Status::Ok);
        EXPECT_LT(RelativeError(r.d, d), 1e-10);
        EXPECT_NEAR(r.s0, 800, 800 * 1e-10);
        EXPECT_LT(r.residual, 1e-10);
      }
}

TEST(TensorFit, NoiseFreeTwoShellsAndVeryAnisotropicAtB3000)
{
  const Scheme scheme = MakeScheme(1, 64, { 1000, 3000 });
  const Tensor d = Rotated(Vector3(3e-3, 1e-5, 1e-5), Vector3(0.2, 1, 0.5), 1.1);
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    const Result r = FitOne(scheme, o, Signals(scheme, d, 1000));
    EXPECT_EQ(r.status, Status::Ok) << Name(m);
    EXPECT_LT(RelativeError(r.d, d), 1e-10) << Name(m);
  }
}

// Rician noise (|S + n1 + i n2|, sigma = S0 / SNR): the weighted and non-linear fits must beat
// the log-linear OLS on average in e1 angle and FA (OLS weighs the noisy low signals too much).
TEST(TensorFit, RicianNoiseWeightedFitsBeatOls)
{
  const Scheme scheme = MakeScheme(1, 30, { 1000 });
  const double s0 = 1000, sigma = s0 / 20;
  std::mt19937_64 random(17);
  std::normal_distribution<double> normal(0.0, sigma);
  const int voxels = 3000;
  double angle[4] = { 0, 0, 0, 0 }, faError[4] = { 0, 0, 0, 0 };
  Fitter fitters[4];
  std::string error;
  for (int m = 0; m < 4; ++m)
  {
    Options o;
    o.method = kMethods[m];
    ASSERT_TRUE(fitters[m].Prepare(scheme, o, error)) << error;
  }
  Fitter::Workspace* w = Fitter::NewWorkspace();
  for (int v = 0; v < voxels; ++v)
  {
    const Vector3 axis(std::cos(0.7 * v), std::sin(1.3 * v), std::cos(0.11 * v));
    const Tensor d = Rotated(Vector3(1.7e-3, 0.2e-3, 0.2e-3), axis, 0.37 * v);
    std::vector<double> s = Signals(scheme, d, s0);
    for (double& x : s)
      x = std::hypot(x + normal(random), normal(random));
    const dti::EigenSystem truth = dti::ComputeEigenSystem(d);
    const double fa = dti::ComputeMeasures(truth.values).fa;
    for (int m = 0; m < 4; ++m)
    {
      Result r;
      fitters[m].Fit(s.data(), *w, r);
      ASSERT_NE(r.status, Status::Failed);
      const dti::EigenSystem e = dti::ComputeEigenSystem(r.d);
      angle[m] += std::acos(std::min(1.0, std::abs(e.e1().dot(truth.e1())))) * 180 / M_PI;
      faError[m] += std::abs(dti::ComputeMeasures(e.values).fa - fa);
    }
  }
  Fitter::DeleteWorkspace(w);
  for (int m = 1; m < 4; ++m)
  {
    EXPECT_LT(angle[m], angle[0]) << Name(kMethods[m]) << " e1 angle, mean "
                                  << angle[m] / voxels << " deg, OLS " << angle[0] / voxels;
    EXPECT_LT(faError[m], faError[0]) << Name(kMethods[m]) << " FA error, mean "
                                      << faError[m] / voxels << ", OLS " << faError[0] / voxels;
  }
  // Sanity: at SNR 20, b = 1000, 30 directions the e1 error is a few degrees, not noise.
  EXPECT_LT(angle[0] / voxels, 10.0);
  EXPECT_GT(angle[0] / voxels, 0.5);
}

TEST(TensorFit, PrepareRejectsSchemesThatCannotGiveATensor)
{
  Fitter fitter;
  std::string error;
  Options o;
  EXPECT_FALSE(fitter.Prepare(MakeScheme(1, 5, { 1000 }), o, error));
  EXPECT_NE(error.find("span 5 of the 6 tensor components"), std::string::npos) << error;

  Scheme collinear = MakeScheme(1, 0, {});
  for (int i = 0; i < 12; ++i)
  {
    collinear.bValues.push_back(1000);
    collinear.directions.push_back(Vector3(i % 2 ? 1 : -1, 0, 0)); // antipodal copies of x
  }
  EXPECT_FALSE(fitter.Prepare(collinear, o, error));
  EXPECT_NE(error.find("span 1 of the 6"), std::string::npos) << error;

  Scheme nanB = MakeScheme(1, 12, { 1000 });
  nanB.bValues[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fitter.Prepare(nanB, o, error));
  EXPECT_NE(error.find("volume 4 has b-value nan"), std::string::npos) << error;

  Scheme nanG = MakeScheme(1, 12, { 1000 });
  nanG.directions[3].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fitter.Prepare(nanG, o, error));
  EXPECT_NE(error.find("volume 3"), std::string::npos) << error;

  Scheme sizes = MakeScheme(1, 12, { 1000 });
  sizes.directions.pop_back();
  EXPECT_FALSE(fitter.Prepare(sizes, o, error));
  EXPECT_NE(error.find("13 b-values but 12 directions"), std::string::npos) << error;

  EXPECT_FALSE(fitter.Prepare(MakeScheme(0, 30, { 1000 }), o, error));
  EXPECT_NE(error.find("no b = 0 volume"), std::string::npos) << error;
  // Two shells without a b = 0 volume do determine S0.
  EXPECT_TRUE(fitter.Prepare(MakeScheme(0, 30, { 1000, 2000 }), o, error)) << error;

  o.maximumB = 500;
  EXPECT_FALSE(fitter.Prepare(MakeScheme(1, 30, { 1000 }), o, error));
  EXPECT_NE(error.find("maximum b 500"), std::string::npos) << error;
  o.maximumB = 0;
  o.method = Method::IWLS;
  o.iterations = 0;
  EXPECT_FALSE(fitter.Prepare(MakeScheme(1, 30, { 1000 }), o, error));
  EXPECT_NE(error.find("Iterations is 0"), std::string::npos) << error;
  o.iterations = 2;
  o.b0Threshold = -1;
  EXPECT_FALSE(fitter.Prepare(MakeScheme(1, 30, { 1000 }), o, error));
  EXPECT_NE(error.find("b0 threshold is -1"), std::string::npos) << error;
  // A fitter whose Prepare failed fits nothing.
  Result r;
  r.status = Status::Ok;
  std::vector<double> s(31, 100.0);
  Fitter::Workspace* w = Fitter::NewWorkspace();
  fitter.Fit(s.data(), *w, r);
  Fitter::DeleteWorkspace(w);
  EXPECT_EQ(r.status, Status::Failed);
}

TEST(TensorFit, DuplicatedAndAntipodalDirectionsAreFine)
{
  Scheme s = MakeScheme(1, 8, { 1000 });
  const std::size_t count = s.bValues.size();
  for (std::size_t i = 1; i < count; ++i)
  {
    s.bValues.push_back(s.bValues[i]);
    s.directions.push_back(-s.directions[i]);
    s.bValues.push_back(s.bValues[i]);
    s.directions.push_back(s.directions[i]);
  }
  const Tensor d = Rotated(Vector3(1.5e-3, 0.5e-3, 0.3e-3), Vector3(1, 2, 3), 0.8);
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    const Result r = FitOne(s, o, Signals(s, d, 500));
    EXPECT_LT(RelativeError(r.d, d), 1e-10) << Name(m);
  }
}

// Zero, negative and non-finite signals leave the log fit of that voxel; the rest still give
// the exact tensor. Too few left: Failed with a zero tensor, never NaN.
TEST(TensorFit, UnusableSignalsAreLeftOutOfTheVoxel)
{
  const Scheme scheme = MakeScheme(1, 30, { 1000 });
  const Tensor d = Rotated(Vector3(1.7e-3, 0.4e-3, 0.2e-3), Vector3(0, 1, 1), 0.5);
  std::vector<double> s = Signals(scheme, d, 900);
  s[3] = 0;
  s[7] = -4;
  s[11] = std::numeric_limits<double>::quiet_NaN();
  s[12] = std::numeric_limits<double>::infinity();
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    const Result r = FitOne(scheme, o, s);
    SCOPED_TRACE(Name(m));
    EXPECT_EQ(r.status, Status::Ok);
    EXPECT_LT(RelativeError(r.d, d), 1e-10);
    EXPECT_NEAR(r.s0, 900, 1e-7);
    EXPECT_LT(r.residual, 1e-10); // over the volumes fitted
  }
  std::vector<double> few(s.size(), 0.0);
  for (int i = 0; i < 6; ++i)
    few[i] = 100;
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    const Result r = FitOne(scheme, o, few);
    EXPECT_EQ(r.status, Status::Failed) << Name(m);
    EXPECT_EQ(r.d, Tensor::Zero()) << Name(m);
    EXPECT_EQ(r.s0, 0.0) << Name(m);
    EXPECT_EQ(r.residual, 0.0) << Name(m);
  }
}

// S0 = 0 in the b = 0 volume: with two shells S0 is still determined by the weighted volumes;
// with one shell the voxel cannot tell S0 from the mean diffusivity and fails cleanly.
TEST(TensorFit, ZeroB0Signal)
{
  const Tensor d = Rotated(Vector3(1.2e-3, 0.6e-3, 0.5e-3), Vector3(3, 1, 0), 0.3);
  const Scheme two = MakeScheme(1, 20, { 800, 1600 });
  std::vector<double> s = Signals(two, d, 700);
  s[0] = 0;
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    const Result r = FitOne(two, o, s);
    SCOPED_TRACE(Name(m));
    EXPECT_LT(RelativeError(r.d, d), 1e-9);
    EXPECT_NEAR(r.s0, 700, 1e-6);
  }
  const Scheme one = MakeScheme(1, 30, { 1000 });
  s = Signals(one, d, 700);
  s[0] = 0;
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    EXPECT_EQ(FitOne(one, o, s).status, Status::Failed) << Name(m);
  }
}

TEST(TensorFit, B0WrittenAsFiveIsAB0Volume)
{
  Scheme s = MakeScheme(2, 30, { 1000 });
  s.bValues[0] = 5;
  s.bValues[1] = 5;
  s.directions[0] = Vector3(0.3, 0.1, 0.9);
  s.directions[1] = Vector3(std::nan(""), 0, 0); // a b = 0 volume's direction is not read
  const Tensor d = Rotated(Vector3(1.7e-3, 0.3e-3, 0.3e-3), Vector3(1, 1, 0), 0.9);
  Options o;
  Fitter fitter;
  std::string error;
  ASSERT_TRUE(fitter.Prepare(s, o, error)) << error;
  EXPECT_NE(fitter.DescribeScheme().find("2 b = 0 (b <= 10)"), std::string::npos)
    << fitter.DescribeScheme();
  const std::vector<double> signals = Signals(s, d, 600, 10);
  ASSERT_EQ(signals[1], 600.0);
  const Result r = FitOne(s, o, signals);
  EXPECT_LT(RelativeError(r.d, d), 1e-10);
  EXPECT_NEAR(r.s0, 600, 1e-7);
  // With a threshold of 0 the b = 5 volumes are weighted ones: a NaN direction is then an error.
  o.b0Threshold = 0;
  EXPECT_FALSE(fitter.Prepare(s, o, error));
  EXPECT_NE(error.find("volume 1 (b = 5) has a non-finite gradient direction"), std::string::npos)
    << error;
}

// A gradient of norm 0.9 means b 0.81 along its unit vector (MRtrix3's rule).
TEST(TensorFit, GradientNormScalesB)
{
  Scheme s = MakeScheme(1, 30, { 1000 });
  for (std::size_t i = 1; i < s.directions.size(); i += 2)
    s.directions[i] *= 0.9;
  const Tensor d = Rotated(Vector3(1.7e-3, 0.3e-3, 0.3e-3), Vector3(1, 0, 1), 0.2);
  const std::vector<double> signals = Signals(s, d, 600); // b |g|^2 along g / |g|
  Options o;
  const Result r = FitOne(s, o, signals);
  EXPECT_LT(RelativeError(r.d, d), 1e-10);
  Fitter fitter;
  std::string error;
  ASSERT_TRUE(fitter.Prepare(s, o, error));
  EXPECT_NE(fitter.DescribeScheme().find("b scaled by |g|^2"), std::string::npos);
  EXPECT_NE(fitter.DescribeScheme().find("b = 810, 1000"), std::string::npos)
    << fitter.DescribeScheme();
}

// maximumB: the b = 3000 shell (here with a non-Gaussian excess) is left out of the fit.
TEST(TensorFit, MaximumBSelectsShells)
{
  const Scheme s = MakeScheme(1, 30, { 1000, 3000 });
  const Tensor d = Rotated(Vector3(1.7e-3, 0.3e-3, 0.3e-3), Vector3(2, 0, 1), 0.6);
  std::vector<double> signals = Signals(s, d, 600);
  for (std::size_t i = 31; i < signals.size(); ++i)
    signals[i] *= 1.4;
  Options o;
  o.maximumB = 1500;
  for (Method m : kMethods)
  {
    o.method = m;
    EXPECT_LT(RelativeError(FitOne(s, o, signals).d, d), 1e-10) << Name(m);
  }
  Fitter fitter;
  std::string error;
  ASSERT_TRUE(fitter.Prepare(s, o, error));
  EXPECT_NE(fitter.DescribeScheme().find("31 of 61 volumes"), std::string::npos);
  EXPECT_NE(fitter.DescribeScheme().find("30 above maximum b 1500 left out"), std::string::npos);
  o.maximumB = 0;
  o.method = Method::OLS;
  EXPECT_GT(RelativeError(FitOne(s, o, signals).d, d), 1e-3); // all shells: the excess shows
}

TEST(TensorFit, NegativeEigenvalueIsKeptAndFlagged)
{
  const Scheme s = MakeScheme(1, 30, { 1000 });
  const Tensor d = Rotated(Vector3(1.7e-3, 0.3e-3, -0.2e-3), Vector3(1, 2, 0), 0.4);
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    const Result r = FitOne(s, o, Signals(s, d, 600));
    EXPECT_EQ(r.status, Status::NonPositiveDefinite) << Name(m);
    EXPECT_LT(RelativeError(r.d, d), 1e-10) << Name(m);
  }
}

// S > S0 (noise above the b = 0 signal), noise-only voxels: finite results, the same bits in
// every run and workspace.
TEST(TensorFit, NoiseOnlyAndSAboveS0AreFiniteAndDeterministic)
{
  const Scheme s = MakeScheme(1, 30, { 1000 });
  std::vector<double> noise;
  for (std::size_t i = 0; i < s.bValues.size(); ++i)
    noise.push_back(5 + 4 * std::sin(7.1 * i)); // > 0, mostly above the b = 0 value 5
  for (Method m : kMethods)
  {
    Options o;
    o.method = m;
    const Result a = FitOne(s, o, noise);
    const Result b = FitOne(s, o, noise);
    SCOPED_TRACE(Name(m));
    EXPECT_NE(a.status, Status::Failed);
    EXPECT_TRUE(dti::IsFinite(a.d) && std::isfinite(a.s0) && std::isfinite(a.residual));
    EXPECT_EQ(std::memcmp(a.d.data(), b.d.data(), sizeof(double) * 9), 0);
    EXPECT_EQ(a.s0, b.s0);
  }
}
