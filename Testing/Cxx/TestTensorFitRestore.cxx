// TestTensorFitRestore.cxx: RESTORE (DTITensorFitRestore.cxx) on voxels with injected outliers,
// where the least-squares fits are pulled away and RESTORE recovers the tensor.
#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTITensorFit.h"
#include "TensorFitSignals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

constexpr double kSigma = 20; // S0 1000: SNR 50

struct Errors
{
  double fa = 0, angle = 0; // means over the voxels, angle in degrees
};

// Fits every voxel (volumes fastest) and compares FA and e1 with the truth's.
Errors Compare(const Scheme& s, Method m, const std::vector<double>& signals,
  const std::vector<Tensor>& truth)
{
  Options o;
  o.method = m;
  o.noiseSigma = kSigma;
  Fitter fitter;
  std::string error;
  EXPECT_TRUE(fitter.Prepare(s, o, error)) << error;
  Fitter::Workspace* w = Fitter::NewWorkspace();
  Errors e;
  for (std::size_t v = 0; v < truth.size(); ++v)
  {
    Result r;
    fitter.Fit(signals.data() + v * s.bValues.size(), *w, r);
    EXPECT_NE(r.status, Status::Failed);
    const dti::EigenSystem fit = dti::ComputeEigenSystem(r.d);
    const dti::EigenSystem ref = dti::ComputeEigenSystem(truth[v]);
    e.fa += std::abs(dti::ComputeMeasures(fit.values).fa - dti::ComputeMeasures(ref.values).fa);
    e.angle += std::acos(std::min(1.0, std::abs(fit.e1().dot(ref.e1())))) * 180 / M_PI;
  }
  Fitter::DeleteWorkspace(w);
  e.fa /= truth.size();
  e.angle /= truth.size();
  return e;
}
} // namespace

TEST(TensorFitRestore, OutliersAreRejected)
{
  // 300 voxels, 2 b = 0 and 30 directions at b = 1000, Rician noise sigma 20; then in every
  // voxel two weighted volumes lose 70% of their signal (a dropout from motion).
  const Scheme s = MakeScheme(2, 30, { 1000 });
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, kSigma);
  std::uniform_real_distribution<double> angle(0, M_PI);
  std::uniform_int_distribution<int> volume(2, 31);
  std::vector<double> clean, corrupted;
  std::vector<Tensor> truth;
  for (int v = 0; v < 300; ++v)
  {
    truth.push_back(Rotated(Vector3(1.7e-3, 0.3e-3, 0.3e-3),
      Vector3(angle(random), angle(random), 1.0), angle(random)));
    std::vector<double> signals = Signals(s, truth.back(), 1000);
    for (double& x : signals)
      x = std::hypot(x + noise(random), noise(random));
    clean.insert(clean.end(), signals.begin(), signals.end());
    const int a = volume(random);
    int b = volume(random);
    b = b == a ? (a == 31 ? 2 : a + 1) : b;
    signals[a] *= 0.3;
    signals[b] *= 0.3;
    corrupted.insert(corrupted.end(), signals.begin(), signals.end());
  }
  const Errors reference = Compare(s, Method::NLLS, clean, truth);
  const Errors restore = Compare(s, Method::RESTORE, corrupted, truth);
  const Errors restoreClean = Compare(s, Method::RESTORE, clean, truth);
  EXPECT_LT(restore.fa, 1.3 * reference.fa) << restore.fa << " vs " << reference.fa;
  EXPECT_LT(restore.angle, 1.3 * reference.angle) << restore.angle << " vs " << reference.angle;
  EXPECT_LT(restoreClean.fa, 1.05 * reference.fa); // few false outliers at 3 sigma
  std::printf("mean FA error, e1 degrees: NLLS clean %.4f %.3f, RESTORE clean %.4f %.3f, "
              "RESTORE corrupted %.4f %.3f\n", reference.fa, reference.angle, restoreClean.fa,
    restoreClean.angle, restore.fa, restore.angle);
  for (Method m : { Method::OLS, Method::WLS, Method::IWLS, Method::NLLS })
  {
    const Errors pulled = Compare(s, m, corrupted, truth);
    std::printf("method %d corrupted: %.4f %.3f\n", static_cast<int>(m), pulled.fa, pulled.angle);
    EXPECT_GT(pulled.fa, 2 * restore.fa) << static_cast<int>(m);
    EXPECT_GT(pulled.angle, 1.5 * restore.angle) << static_cast<int>(m);
  }
}

TEST(TensorFitRestore, NoiseFreeAndItsErrors)
{
  const Scheme s = MakeScheme(1, 30, { 1000 });
  const Tensor d = Rotated(Vector3(1.4e-3, 1.2e-3, 0.2e-3), Vector3(1, 2, 0), 0.5);
  std::vector<double> signals = Signals(s, d, 1000);
  Options o;
  o.method = Method::RESTORE;
  Fitter fitter;
  std::string error;
  EXPECT_FALSE(fitter.Prepare(s, o, error));
  EXPECT_NE(error.find("RESTORE's noise sigma is 0"), std::string::npos) << error;
  o.noiseSigma = 5;
  ASSERT_TRUE(fitter.Prepare(s, o, error)) << error;
  Fitter::Workspace* w = Fitter::NewWorkspace();
  Result r;
  fitter.Fit(signals.data(), *w, r);
  EXPECT_LT((r.d - d).norm() / d.norm(), 1e-10);
  EXPECT_NEAR(r.s0, 1000, 1e-7);
  // One volume at a tenth of its signal: left out, the rest exact again.
  signals[7] *= 0.1;
  fitter.Fit(signals.data(), *w, r);
  EXPECT_LT((r.d - d).norm() / d.norm(), 1e-8);
  EXPECT_LT(r.residual, 1e-8);
  Fitter::DeleteWorkspace(w);
}
