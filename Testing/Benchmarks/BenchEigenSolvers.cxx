// BenchEigenSolvers.cxx: accuracy against run time of the two eigen solvers of DTIEigenSystem.h.
//
// A standalone program (no gtest). Build it in Release (-O2); run it without arguments:
//   BenchEigenSolvers            (full run, ~1e6 random samples)
//   BenchEigenSolvers --quick    (10x fewer samples, for a smoke test)
//   BenchEigenSolvers --timing   (the timing table only)
// It prints Markdown tables that docs/eigen-solver-accuracy.md copies.
//
// Ground truth is the construction: a random rotation R (from a random unit quaternion) and
// eigenvalues l1 >= l2 >= l3, with D = R diag(l) R^T evaluated in long double and rounded once
// to double. Rounding D to double perturbs it by ~eps |D|, which moves the exact eigenvectors of
// the double input by up to ~eps / gap: that part of the error vs the construction is the
// conditioning of the input, common to every double-precision solver. To separate it from the
// solver's own error, the near-degenerate tables also compare with the exact eigenvectors of the
// rounded double input, computed by Eigen's solver in long double (64-bit mantissa).
//
// Variants measured:
//   Iterative   dti::ComputeEigenSystem(d, EigenSolver::Iterative)
//   ClosedForm  dti::ComputeEigenSystem(d, EigenSolver::ClosedForm)
//   raw compute / raw computeDirect: Eigen::SelfAdjointEigenSolver<Matrix3d> alone (no power-of-
//   two scaling, no re-orthonormalization, no sign convention), to show what the wrapper adds.
#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "RandomRotation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using LD = long double;
using Matrix3L = Eigen::Matrix<LD, 3, 3>;
using Vector3L = Eigen::Matrix<LD, 3, 1>;
constexpr double kEps = 2.220446049250313e-16;

// ---------------------------------------------------------------------------------------------
// Construction (ground truth)
struct Truth
{
  Matrix3L r;   // columns e1, e2, e3
  Vector3L l;   // descending
  double scale = 1.0;
};

using dtitest::RandomRotation;

dti::Tensor Build(const Truth& t)
{
  const Matrix3L d = t.r * (t.l * LD(t.scale)).asDiagonal() * t.r.transpose();
  dti::Tensor out;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      // Symmetric by construction, up to long double rounding: use the upper triangle.
      out(i, j) = static_cast<double>(i <= j ? d(i, j) : d(j, i));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Variants
enum class Variant
{
  Iterative,
  ClosedForm,
  RawCompute,
  RawDirect
};
const Variant kVariants[4] = { Variant::Iterative, Variant::ClosedForm, Variant::RawCompute,
  Variant::RawDirect };
const char* Name(Variant v)
{
  switch (v)
  {
    case Variant::Iterative:
      return "Iterative";
    case Variant::ClosedForm:
      return "ClosedForm (guarded)";
    case Variant::RawCompute:
      return "raw compute()";
    case Variant::RawDirect:
      return "raw computeDirect()";
  }
  return "?";
}

struct Result
{
  Eigen::Vector3d values;  // descending
  Eigen::Matrix3d vectors; // columns e1 e2 e3
  bool e1Defined = true;
  bool e3Defined = true;
};

inline Result Run(Variant v, const dti::Tensor& d)
{
  Result r;
  if (v == Variant::Iterative || v == Variant::ClosedForm)
  {
    const dti::EigenSystem es = dti::ComputeEigenSystem(
      d, v == Variant::Iterative ? dti::EigenSolver::Iterative : dti::EigenSolver::ClosedForm);
    r.values = es.values;
    r.vectors = es.vectors;
    r.e1Defined = es.e1Defined;
    r.e3Defined = es.e3Defined;
    return r;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  if (v == Variant::RawCompute)
  {
    es.compute(d);
  }
  else
  {
    es.computeDirect(d);
  }
  for (int i = 0; i < 3; ++i)
  {
    r.values[i] = es.eigenvalues()[2 - i];
    r.vectors.col(i) = es.eigenvectors().col(2 - i);
  }
  // The flags the wrapper's rule would give these values.
  const double maxAbs = std::max(std::abs(r.values[0]), std::abs(r.values[2]));
  r.e1Defined = r.values[0] - r.values[1] > dti::kDegenerateGap * maxAbs;
  r.e3Defined = r.values[1] - r.values[2] > dti::kDegenerateGap * maxAbs;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Error measures (long double)
LD Angle(const Eigen::Vector3d& a, const Vector3L& b)
{
  const Vector3L al = a.cast<LD>();
  const LD c = std::abs(al.dot(b));
  const LD s = al.cross(b).norm();
  return std::atan2(s, c);
}

struct Errors
{
  LD angle[3];      // vs construction
  LD valueRel;      // max_i |l_i - true_i| / max |true|
  LD ortho;         // max |V^T V - I|
  LD residual;      // max_i |D e_i - l_i e_i| / max |l|
  LD det;           // det V
};

Errors Measure(const Result& r, const Truth& t, const dti::Tensor& d)
{
  Errors e;
  const LD lmax = std::max(std::abs(t.l[0]), std::abs(t.l[2])) * LD(t.scale);
  e.valueRel = 0;
  for (int i = 0; i < 3; ++i)
  {
    e.angle[i] = Angle(r.vectors.col(i), t.r.col(i));
    e.valueRel = std::max(e.valueRel, std::abs(LD(r.values[i]) - t.l[i] * LD(t.scale)) / lmax);
  }
  const Matrix3L v = r.vectors.cast<LD>();
  e.ortho = (v.transpose() * v - Matrix3L::Identity()).cwiseAbs().maxCoeff();
  e.det = v.determinant();
  const Matrix3L dl = d.cast<LD>();
  e.residual = 0;
  for (int i = 0; i < 3; ++i)
  {
    e.residual = std::max(e.residual, (dl * v.col(i) - LD(r.values[i]) * v.col(i)).norm() / lmax);
  }
  return e;
}

// Exact eigensystem of the (rounded) double input, in long double, descending.
void Reference(const dti::Tensor& d, Matrix3L& vectors)
{
  Eigen::SelfAdjointEigenSolver<Matrix3L> es(d.cast<LD>());
  for (int i = 0; i < 3; ++i)
  {
    vectors.col(i) = es.eigenvectors().col(2 - i);
  }
}

// ---------------------------------------------------------------------------------------------
// Statistics
struct Stat
{
  std::vector<double> x;
  void Add(LD v) { x.push_back(static_cast<double>(v)); }
  double Quantile(double q)
  {
    if (x.empty())
    {
      return 0.0;
    }
    const std::size_t k = std::min(x.size() - 1, static_cast<std::size_t>(q * (x.size() - 1)));
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
    return x[k];
  }
  double Max() { return x.empty() ? 0.0 : *std::max_element(x.begin(), x.end()); }
};

std::string Sci(double v)
{
  char buf[32];
  if (v == 0.0)
  {
    return "0";
  }
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// Timing
volatile double gSink = 0.0;

struct Timing
{
  double median;
  double min;
};

template <class F>
Timing TimeNs(const std::vector<dti::Tensor>& set, F&& f, int repetitions = 21)
{
  double acc = 0.0;
  for (int w = 0; w < 3; ++w) // warm-up
  {
    for (const dti::Tensor& d : set)
    {
      acc += f(d);
    }
  }
  std::vector<double> ns;
  for (int r = 0; r < repetitions; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (const dti::Tensor& d : set)
    {
      acc += f(d);
    }
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() /
      static_cast<double>(set.size()));
  }
  gSink = gSink + acc;
  std::sort(ns.begin(), ns.end());
  return { ns[ns.size() / 2], ns.front() };
}

Timing TimeVariant(Variant v, const std::vector<dti::Tensor>& set)
{
  return TimeNs(set, [v](const dti::Tensor& d) {
    const Result r = Run(v, d);
    return r.values[0] + r.values[2] + r.vectors(0, 0) + r.vectors(2, 1);
  });
}

// ---------------------------------------------------------------------------------------------
// Environment
std::string CpuModel()
{
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown", family, number, mhz;
  int cpus = 0;
  auto value = [](const std::string& l) {
    const std::size_t colon = l.find(':');
    return colon == std::string::npos ? std::string() : l.substr(colon + 2);
  };
  while (std::getline(in, line))
  {
    if (line.rfind("processor", 0) == 0)
    {
      ++cpus;
    }
    else if (line.rfind("model name", 0) == 0 && cpus == 1)
    {
      model = value(line);
    }
    else if (line.rfind("cpu family", 0) == 0 && cpus == 1)
    {
      family = value(line);
    }
    else if (line.rfind("model\t", 0) == 0 && cpus == 1)
    {
      number = value(line);
    }
    else if (line.rfind("cpu MHz", 0) == 0 && cpus == 1)
    {
      mhz = value(line);
    }
  }
  return model + " (family " + family + ", model " + number + ", " + mhz + " MHz), " +
    std::to_string(cpus) + " logical CPUs";
}

std::string Flags()
{
  std::string f;
#ifdef __OPTIMIZE__
  f += "__OPTIMIZE__ ";
#else
  f += "no optimization (-O0) ";
#endif
#ifdef NDEBUG
  f += "NDEBUG ";
#endif
#ifdef __FAST_MATH__
  f += "-ffast-math ";
#endif
#ifdef __AVX2__
  f += "AVX2 ";
#elif defined(__AVX__)
  f += "AVX ";
#elif defined(__SSE2__)
  f += "SSE2 (no -march) ";
#endif
#ifdef __FMA__
  f += "FMA ";
#endif
#ifdef DTI_BENCH_FLAGS
  f += "flags: " DTI_BENCH_FLAGS;
#endif
  return f;
}

// ---------------------------------------------------------------------------------------------
// Samplers
// DTI-like: l1 in [0.5, 3] x 1e-3 mm^2/s, l2 = l1 U(0.05, 1), l3 = l2 U(0.05, 1). Gaps are
// uniformly distributed, so a million samples include relative gaps down to ~1e-6.
Truth RandomDti(std::mt19937_64& rng)
{
  std::uniform_real_distribution<double> u1(0.5e-3, 3e-3), ur(0.05, 1.0);
  Truth t;
  t.r = RandomRotation(rng);
  const LD l1 = u1(rng);
  const LD l2 = l1 * LD(ur(rng));
  const LD l3 = l2 * LD(ur(rng));
  t.l = Vector3L(l1, l2, l3);
  return t;
}

// Near-degenerate: prolate l = (1, 0.2 + g, 0.2) (e1 well separated, e2/e3 the pair) or oblate
// l = (1, 1 - g, 0.2) (e3 well separated, e1/e2 the pair), times 1e-3.
Truth NearDegenerate(std::mt19937_64& rng, bool prolate, LD g)
{
  Truth t;
  t.r = RandomRotation(rng);
  if (prolate)
  {
    t.l = Vector3L(1.0L, 0.2L + g, 0.2L) * 1e-3L;
  }
  else
  {
    t.l = Vector3L(1.0L, 1.0L - g, 0.2L) * 1e-3L;
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
void TableRandom(int samples)
{
  std::printf("\n### (a) Random DTI-like tensors, %d samples\n\n", samples);
  std::printf("l1 ~ U(0.5, 3)e-3, l2 = l1 U(0.05, 1), l3 = l2 U(0.05, 1), random rotation. "
              "Angles in radians vs the construction. `gap-normalized` = max over samples of "
              "angle(e_i) x min relative gap of l_i / eps (the error in units of the input's "
              "conditioning; a backward-stable solver keeps it O(1)).\n\n");
  std::printf("| solver | e1 angle median | e1 p99 | e1 max | all-3 angle median | all-3 p99 | "
              "all-3 max | gap-normalized max | eigenvalue rel. err. max | orthonormality max | "
              "residual max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  int guarded = 0;
  for (Variant v : kVariants)
  {
    std::mt19937_64 rng(12345);
    Stat e1, all, norm, val, orth, res;
    guarded = 0;
    for (int n = 0; n < samples; ++n)
    {
      const Truth t = RandomDti(rng);
      const dti::Tensor d = Build(t);
      const Errors e = Measure(Run(v, d), t, d);
      e1.Add(e.angle[0]);
      const LD lmax = t.l[0];
      const LD g12 = (t.l[0] - t.l[1]) / lmax, g23 = (t.l[1] - t.l[2]) / lmax;
      const LD gap[3] = { g12, std::min(g12, g23), g23 };
      guarded += std::min(g12, g23) < LD(dti::kClosedFormGuardGap);
      LD worst = 0, worstNorm = 0;
      for (int i = 0; i < 3; ++i)
      {
        worst = std::max(worst, e.angle[i]);
        worstNorm = std::max(worstNorm, e.angle[i] * gap[i] / LD(kEps));
      }
      all.Add(worst);
      norm.Add(worstNorm);
      val.Add(e.valueRel);
      orth.Add(e.ortho);
      res.Add(e.residual);
    }
    std::printf("| %s | %s | %s | %s | %s | %s | %s | %.2f | %s | %s | %s |\n", Name(v),
      Sci(e1.Quantile(0.5)).c_str(), Sci(e1.Quantile(0.99)).c_str(), Sci(e1.Max()).c_str(),
      Sci(all.Quantile(0.5)).c_str(), Sci(all.Quantile(0.99)).c_str(), Sci(all.Max()).c_str(),
      norm.Max(), Sci(val.Max()).c_str(), Sci(orth.Max()).c_str(), Sci(res.Max()).c_str());
    std::fflush(stdout);
  }
  std::printf("\n%d of %d samples (%.2f%%) have a relative gap below kClosedFormGuardGap = %.0e, "
              "where ClosedForm (guarded) hands over to Iterative.\n",
    guarded, samples, 100.0 * guarded / samples, dti::kClosedFormGuardGap);
}

void TableNearDegenerate(int samples)
{
  const LD gaps[] = { 1e-2L, 1e-4L, 1e-6L, 1e-8L, 1e-10L, 1e-12L };
  for (int family = 0; family < 2; ++family)
  {
    const bool prolate = family == 0;
    std::printf("\n### (b%d) Near-degenerate, %s, %d samples per gap\n\n", family + 1,
      prolate ? "prolate l = (1, 0.2 + g, 0.2)e-3: e1 separated, pair e2/e3"
              : "oblate l = (1, 1 - g, 0.2)e-3: e3 separated, pair e1/e2",
      samples);
    std::printf("`sep` = angle of the well-separated vector, `pair` = worst angle of the two "
                "near-degenerate vectors, both vs the construction (max over samples; the pair's "
                "floor is the input rounding, ~eps/g); `pair vs exact` = the same vs the exact "
                "eigenvectors of the rounded double input (long double reference): the solver's "
                "own error. `defined` = share of samples with the pair's flag (e3Defined / "
                "e1Defined) true (for the raw variants: the wrapper's rule applied to their "
                "eigenvalues).\n\n");
    std::printf("| g | solver | sep max | sep p99 | pair max | pair median | pair vs exact max | "
                "eigenvalue rel. err. max | orthonormality max | residual max | defined |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (LD g : gaps)
    {
      for (Variant v : kVariants)
      {
        std::mt19937_64 rng(777 + static_cast<unsigned>(-std::log10(g)));
        Stat sep, pair, pairRef, val, orth, res;
        int defined = 0;
        for (int n = 0; n < samples; ++n)
        {
          const Truth t = NearDegenerate(rng, prolate, g);
          const dti::Tensor d = Build(t);
          const Result r = Run(v, d);
          const Errors e = Measure(r, t, d);
          const int s = prolate ? 0 : 2;
          const int p0 = prolate ? 1 : 0, p1 = prolate ? 2 : 1;
          sep.Add(e.angle[s]);
          pair.Add(std::max(e.angle[p0], e.angle[p1]));
          Matrix3L ref;
          Reference(d, ref);
          pairRef.Add(std::max(Angle(r.vectors.col(p0), ref.col(p0)),
            Angle(r.vectors.col(p1), ref.col(p1))));
          val.Add(e.valueRel);
          orth.Add(e.ortho);
          res.Add(e.residual);
          defined += prolate ? r.e3Defined : r.e1Defined;
        }
        char def[16];
        std::snprintf(def, sizeof def, "%.0f%%", 100.0 * defined / samples);
        std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
          Sci(static_cast<double>(g)).c_str(), Name(v), Sci(sep.Max()).c_str(),
          Sci(sep.Quantile(0.99)).c_str(), Sci(pair.Max()).c_str(),
          Sci(pair.Quantile(0.5)).c_str(), Sci(pairRef.Max()).c_str(), Sci(val.Max()).c_str(),
          Sci(orth.Max()).c_str(), Sci(res.Max()).c_str(), def);
        std::fflush(stdout);
      }
    }
  }
}

void TableScale(int samples)
{
  const double scales[] = { 1e-300, 1e-200, 1e-30, 1e-3, 1.0, 1e30, 1e200, 1e300 };
  std::printf("\n### (c) Scale extremes, %d samples per scale\n\n", samples);
  std::printf("Unit tensors with l = (1.7, 0.5, 0.3), random rotation, multiplied by s (in long "
              "double, then rounded). `vs s=1` = max angle between the frames computed for s D "
              "and for D itself (all three vectors); eigenvalue error relative to s l1.\n\n");
  std::printf("| s | solver | all-3 angle max | vs s=1 max | eigenvalue rel. err. max | "
              "orthonormality max | non-finite outputs |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (double s : scales)
  {
    for (Variant v : kVariants)
    {
      std::mt19937_64 rng(4242);
      Stat all, vs1, val, orth;
      int bad = 0;
      for (int n = 0; n < samples; ++n)
      {
        Truth t;
        t.r = RandomRotation(rng);
        t.l = Vector3L(1.7L, 0.5L, 0.3L);
        const dti::Tensor d1 = Build(t);
        t.scale = s;
        const dti::Tensor d = Build(t);
        const Result r = Run(v, d);
        const Result r1 = Run(v, d1);
        if (!r.values.allFinite() || !r.vectors.allFinite())
        {
          ++bad;
          continue;
        }
        const Errors e = Measure(r, t, d);
        LD worst = 0, worst1 = 0;
        for (int i = 0; i < 3; ++i)
        {
          worst = std::max(worst, e.angle[i]);
          worst1 = std::max(worst1, Angle(r.vectors.col(i), r1.vectors.col(i).cast<LD>()));
        }
        all.Add(worst);
        vs1.Add(worst1);
        val.Add(e.valueRel);
        orth.Add(e.ortho);
      }
      std::printf("| %s | %s | %s | %s | %s | %s | %d |\n", Sci(s).c_str(), Name(v),
        Sci(all.Max()).c_str(), Sci(vs1.Max()).c_str(), Sci(val.Max()).c_str(),
        Sci(orth.Max()).c_str(), bad);
      std::fflush(stdout);
    }
  }
}

void TableTiming()
{
  constexpr int kSet = 4096;
  std::printf("\n### Time per decomposition\n\n");
  std::printf("ns per tensor: median (min) of 21 timed passes, after 3 warm-up passes, over a "
              "set of %d tensors (fits in L2), std::chrono::steady_clock; every output feeds a "
              "checksum so nothing is optimized away.\n\n",
    kSet);
  struct Set
  {
    const char* name;
    std::vector<dti::Tensor> tensors;
  };
  std::vector<Set> sets;
  {
    std::mt19937_64 rng(99);
    Set s{ "random DTI-like", {} };
    for (int i = 0; i < kSet; ++i)
    {
      s.tensors.push_back(Build(RandomDti(rng)));
    }
    sets.push_back(std::move(s));
  }
  {
    std::mt19937_64 rng(98);
    Set s{ "near-degenerate g = 1e-8", {} };
    for (int i = 0; i < kSet; ++i)
    {
      s.tensors.push_back(Build(NearDegenerate(rng, i % 2 == 0, 1e-8L)));
    }
    sets.push_back(std::move(s));
  }
  {
    std::mt19937_64 rng(97);
    std::uniform_real_distribution<double> u(0.3e-3, 3e-3);
    Set s{ "isotropic c I", {} };
    for (int i = 0; i < kSet; ++i)
    {
      s.tensors.push_back(dti::Tensor::Identity() * u(rng));
    }
    sets.push_back(std::move(s));
  }
  {
    std::mt19937_64 rng(96);
    Set s{ "random, scale 1e-300 / 1e300", {} };
    for (int i = 0; i < kSet; ++i)
    {
      Truth t = RandomDti(rng);
      t.scale = i % 2 ? 1e303 : 1e-297;
      s.tensors.push_back(Build(t));
    }
    sets.push_back(std::move(s));
  }
  std::printf("| tensors |");
  for (Variant v : kVariants)
  {
    std::printf(" %s |", Name(v));
  }
  std::printf(" ComputeMeasures |\n|---|---|---|---|---|---|\n");
  for (Set& s : sets)
  {
    std::printf("| %s |", s.name);
    for (Variant v : kVariants)
    {
      const Timing t = TimeVariant(v, s.tensors);
      std::printf(" %.0f (%.0f) |", t.median, t.min);
      std::fflush(stdout);
    }
    std::vector<dti::Tensor> values;
    for (const dti::Tensor& d : s.tensors)
    {
      dti::Tensor t = dti::Tensor::Zero();
      t.col(0) = dti::ComputeEigenSystem(d, dti::EigenSolver::Iterative).values;
      values.push_back(t);
    }
    const Timing m = TimeNs(values, [](const dti::Tensor& t) {
      const dti::Measures ms = dti::ComputeMeasures(t.col(0));
      return ms.fa + ms.cl + ms.normalized[2];
    });
    std::printf(" %.0f (%.0f) |\n", m.median, m.min);
    std::fflush(stdout);
  }
}
} // namespace

int main(int argc, char** argv)
{
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool timingOnly = argc > 1 && std::strcmp(argv[1], "--timing") == 0;
  const int randomSamples = quick ? 100000 : 1000000;
  const int degenerateSamples = quick ? 2000 : 20000;
  const int scaleSamples = quick ? 2000 : 20000;

  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&now));
  std::printf("## BenchEigenSolvers results\n\n");
  std::printf("- date: %s\n", date);
  std::printf("- CPU: %s\n", CpuModel().c_str());
  std::printf("- compiler: %s %s\n",
#if defined(__clang__)
    "clang",
#elif defined(__GNUC__)
    "GCC",
#else
    "unknown",
#endif
    __VERSION__);
  std::printf("- build: %s\n", Flags().c_str());
  std::printf("- Eigen %d.%d.%d, long double mantissa %d bits\n", EIGEN_WORLD_VERSION,
    EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, std::numeric_limits<LD>::digits);
  std::printf("- kDegenerateGap = %.0e, DefaultEigenSolver() = %s\n", dti::kDegenerateGap,
    dti::DefaultEigenSolver() == dti::EigenSolver::Iterative ? "Iterative" : "ClosedForm");
  std::fflush(stdout);

  TableTiming();
  if (timingOnly)
  {
    std::printf("\n(checksum %g)\n", static_cast<double>(gSink));
    return 0;
  }
  TableRandom(randomSamples);
  TableNearDegenerate(degenerateSamples);
  TableScale(scaleSamples);
  std::printf("\n(checksum %g)\n", static_cast<double>(gSink));
  return 0;
}
