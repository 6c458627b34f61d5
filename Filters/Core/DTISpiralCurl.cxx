// DTISpiralCurl.cxx: spiral curls of one fiber (see DTISpiralCurl.h for every rule).
#include "DTISpiralCurl.h"

#include "DTIEigenSystem.h"
#include "DTIEigenWarmStart.h"
#include "DTIMeasures.h"
#include "DTIRandom.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dti
{
namespace curl
{
namespace
{
constexpr double kTwoPi = 6.283185307179586476925286766559;

using dti::SplitMix64; // DTIRandom.h: the same mixer as the phantom noise and the seeds

// Unit vector of v, or zero when v has no direction (zero or non-finite length). The vector is
// first divided by its largest |component| so that neither 1e-300 nor 1e300 lengths break it.
inline Vector3 Direction(const Vector3& v)
{
  const double m = v.cwiseAbs().maxCoeff();
  if (!(m > 0.0) || !std::isfinite(m))
  {
    return Vector3::Zero();
  }
  const Vector3 w = v * (1.0 / m);
  return w * (1.0 / w.norm());
}

// Direction(v) for a vector whose length |v| is known: one division where |v| is far from
// under- and overflow (every practical fiber step), else Direction's scaled computation.
inline Vector3 DirectionOfLength(const Vector3& v, double length)
{
  if (length > 1e-150 && length < 1e150)
  {
    return v * (1.0 / length);
  }
  return Direction(v);
}

// The tangent at an input vertex: the normalized sum of the unit directions of the nearest
// non-degenerate segments before and after it; at a hairpin (the sum vanishes) or an end, the
// one that exists.
inline Vector3 VertexTangent(const Vector3& before, const Vector3& after)
{
  const Vector3 sum = before + after;
  const double squared = sum.squaredNorm();
  Vector3 t = squared > 1e-200 ? Vector3(sum * (1.0 / std::sqrt(squared))) : Direction(sum);
  if (t.isZero())
    t = after.isZero() ? before : after;
  return t;
}

// Some unit vector perpendicular to unit `axis` (deterministic): the coordinate axis along which
// `axis` is smallest, made perpendicular.
inline Vector3 AnyPerpendicular(const Vector3& axis)
{
  int k = 0;
  const Vector3 a = axis.cwiseAbs();
  if (a[1] < a[k])
    k = 1;
  if (a[2] < a[k])
    k = 2;
  Vector3 b = Vector3::Zero();
  b[k] = 1.0;
  return Direction(b - b.dot(axis) * axis);
}

// `v` projected onto the plane perpendicular to unit `axis`, normalized; zero when v is (nearly)
// along the axis (below ~1e-3 rad the projection's direction is too sensitive to be carried).
inline Vector3 ProjectPerpendicular(const Vector3& v, const Vector3& axis)
{
  const Vector3 w = v - v.dot(axis) * axis;
  return w.norm() > 1e-3 ? Vector3(w.normalized()) : Vector3::Zero();
}

// The frame carried from vertex to vertex (the previous vertex with a diffusion tensor); its
// axis (e1, or the stand-in for it) is e2 x e3.
struct CarriedFrame
{
  Vector3 e2 = Vector3::UnitY();
  Vector3 e3 = Vector3::UnitZ();
  bool valid = false;
};

// e2 in the plane perpendicular to unit `axis`: the carried e2 transported into it, else
// `fallback` projected, else any perpendicular.
inline Vector3 TransportedE2(
  const CarriedFrame& previous, const Vector3& axis, const Vector3& fallback)
{
  Vector3 e2 = Vector3::Zero();
  if (previous.valid)
  {
    e2 = ProjectPerpendicular(previous.e2, axis);
    if (e2.isZero())
    {
      // The carried e2 is along the new axis (a sharp turn): the carried e3 is then in the plane.
      e2 = ProjectPerpendicular(previous.e3, axis);
    }
  }
  if (e2.isZero())
  {
    e2 = ProjectPerpendicular(fallback, axis);
  }
  if (e2.isZero())
  {
    e2 = AnyPerpendicular(axis);
  }
  return e2;
}

// Whether CurlFrame needs the fiber tangent for this eigen-analysis (only where e1 is undefined).
inline bool NeedsTangent(const EigenSystem& es)
{
  return !es.e1Defined;
}

// The (e2, e3) frame of the curl at one vertex from its eigen-analysis and the fiber tangent
// (zero when the fiber has none there; not read unless NeedsTangent), following the rules of
// DTISpiralCurl.h.
void CurlFrame(const EigenSystem& es, const Vector3& tangent, CarriedFrame& frame)
{
  Vector3 axis = es.e1();
  Vector3 e2 = es.e2();
  Vector3 e3 = es.e3();
  if (!es.e1Defined && !es.e3Defined)
  {
    // Isotropic: no direction at all; the curl winds around the fiber itself.
    if (!tangent.isZero())
      axis = tangent;
    else if (frame.valid)
      axis = frame.e2.cross(frame.e3);
    e2 = TransportedE2(frame, axis, es.e2());
    e3 = axis.cross(e2);
  }
  else if (!es.e1Defined)
  {
    // Planar (l1 = l2): e3 is the plane normal; e2 lies in the plane, across the fiber.
    const Vector3 across = e3.cross(tangent); // |across| = sin(angle between T and e3)
    if (across.norm() > 1e-3)
      e2 = across.normalized();
    else
      e2 = TransportedE2(frame, e3, es.e2());
    axis = e2.cross(e3);
  }
  else if (!es.e3Defined)
  {
    // l2 = l3: any basis of the plane perpendicular to e1; carry the previous one (no twist).
    e2 = TransportedE2(frame, axis, es.e2());
    e3 = axis.cross(e2);
  }
  if (frame.valid)
  {
    if (e2.dot(frame.e2) < 0.0)
      e2 = -e2;
    if (e3.dot(frame.e3) < 0.0)
      e3 = -e3;
  }
  frame.e2 = e2; // right-handed (e2 x e3, e2, e3); e1's sign never enters Eq. 11
  frame.e3 = e3;
  frame.valid = true;
}

// The bodies of SegmentParts and Amplitudes, inlined into the per-segment and per-vertex
// loops: the exported functions stay calls there (GCC does not inline a function of
// position-independent code that could be interposed; with -fno-semantic-interposition it still
// kept Amplitudes a call), and the calls showed in profiles.
inline std::int64_t PartsOf(double length, double maximumSegmentLength)
{
  constexpr double kCap = 1099511627776.0; // 2^40
  if (!(length > maximumSegmentLength))
  {
    return 1; // also NaN lengths: nothing is inserted
  }
  const double parts = std::ceil(length / maximumSegmentLength);
  return parts < kCap ? static_cast<std::int64_t>(parts) : static_cast<std::int64_t>(kCap);
}

inline bool AmplitudesOf(
  const Parameters& p, const Vector3& sortedEigenvalues, double& a2, double& a3)
{
  a2 = a3 = 0.0;
  // Eq. (1) of the eigenvalues clamped at 0, in ratios to the largest (DTIMeasures.h): no
  // overflow for any finite tensor, no division by zero.
  const ShapeRatios shape = RatiosOf(sortedEigenvalues[0], sortedEigenvalues[1], sortedEigenvalues[2]);
  if (!shape.positive)
  {
    return false;
  }
  const Vector3 ln = NormalizedEigenvaluesOf(shape);
  if (p.mapping == AmplitudeMapping::CpRange)
  {
    const double cp = PlanarAnisotropyOf(shape);
    const double s = std::min(1.0, std::max(0.0, (cp - p.cpLow) / (p.cpHigh - p.cpLow)));
    a2 = p.amplitude * (ln[2] + 0.5 * s);
  }
  else
  {
    a2 = p.amplitude * ln[1];
  }
  a3 = p.amplitude * ln[2];
  return true;
}
} // namespace

std::string CheckParameters(const Parameters& p)
{
  std::ostringstream why;
  if (!std::isfinite(p.amplitude) || p.amplitude < 0.0 || p.amplitude > kMaxAmplitude)
  {
    why << "Amplitude is " << p.amplitude << ": expected a finite length in [0, "
        << kMaxAmplitude << "] (world units, mm)";
  }
  else if (!std::isfinite(p.frequency) || !(p.frequency > 0.0) || p.frequency > 1e6)
  {
    why << "Frequency is " << p.frequency
        << ": expected a finite angular frequency in (0, 1e6] (radians per world unit, rad/mm)";
  }
  else if (p.samplesPerTurn < kMinSamplesPerTurn || p.samplesPerTurn > kMaxSamplesPerTurn)
  {
    why << "SamplesPerTurn is " << p.samplesPerTurn << ": expected an integer in ["
        << kMinSamplesPerTurn << ", " << kMaxSamplesPerTurn << "]";
  }
  else if (p.mapping != AmplitudeMapping::NormalizedEigenvalues &&
    p.mapping != AmplitudeMapping::CpRange)
  {
    why << "AmplitudeMapping is " << static_cast<int>(p.mapping)
        << ": expected 0 (normalized eigenvalues, Eq. 10) or 1 (cp range)";
  }
  else if (p.mapping == AmplitudeMapping::CpRange &&
    !(p.cpLow >= 0.0 && p.cpHigh <= 1.0 && p.cpLow < p.cpHigh))
  {
    why << "CpRange is [" << p.cpLow << ", " << p.cpHigh
        << "]: expected 0 <= low < high <= 1";
  }
  return why.str();
}

double FiberPhaseAngle(const Parameters& p, std::uint64_t fiberIndex)
{
  if (!p.randomPhase)
  {
    return 0.0;
  }
  const std::uint64_t key = SplitMix64(SplitMix64(p.randomSeed) ^ fiberIndex);
  // 53 random bits: U in [0, 1) exactly representable, so phi0 < 2 pi.
  const double u = static_cast<double>(key >> 11) * 0x1.0p-53;
  return kTwoPi * u;
}

double MaximumSegmentLength(const Parameters& p)
{
  return kTwoPi / (p.frequency * p.samplesPerTurn);
}

std::int64_t SegmentParts(double length, double maximumSegmentLength)
{
  return PartsOf(length, maximumSegmentLength);
}

std::int64_t ResampledCount(const Vector3* points, std::int64_t n, double maximumSegmentLength)
{
  if (n <= 0)
  {
    return 0;
  }
  std::int64_t count = 1;
  for (std::int64_t j = 0; j + 1 < n; ++j)
  {
    count += PartsOf((points[j + 1] - points[j]).norm(), maximumSegmentLength);
  }
  return count;
}

bool Amplitudes(const Parameters& p, const Vector3& sortedEigenvalues, double& a2, double& a3)
{
  return AmplitudesOf(p, sortedEigenvalues, a2, a3);
}

void AnalyzeFiber(const Parameters& p, const Vector3* points, const Tensor* tensors,
  std::int64_t n, Workspace& workspace, Analysis* analysis, Source* source)
{
  if (n <= 0)
  {
    return;
  }
  const double h = MaximumSegmentLength(p);
  Parameters unit = p; // amplitudes for A = 1: A is applied by SynthesizeFiber
  unit.amplitude = 1.0;

  // Every segment's length, part count and unit direction (zero for duplicate points) and, for
  // every vertex, the direction of the nearest non-degenerate segment at or after it.
  Vector3* direction = Grown(workspace.segmentDirection, n);
  Vector3* next = Grown(workspace.nextDirection, n);
  double* segmentLength = Grown(workspace.segmentLength, n);
  std::int64_t* segmentParts = Grown(workspace.segmentParts, n);
  direction[n - 1] = Vector3::Zero();
  next[n - 1] = Vector3::Zero();
  segmentLength[n - 1] = 0.0;
  segmentParts[n - 1] = 1;
  std::int64_t m = 1;
  for (std::int64_t j = n - 2; j >= 0; --j)
  {
    const Vector3 step = points[j + 1] - points[j];
    const double length = step.norm();
    segmentLength[j] = length;
    segmentParts[j] = PartsOf(length, h);
    m += segmentParts[j];
    direction[j] = DirectionOfLength(step, length); // zero for duplicate points
    next[j] = direction[j].isZero() ? next[j + 1] : direction[j];
  }
  const bool resampled = m != n;

  // 1. Positions, arc lengths and (where resampled) tensors of the curl vertices.
  Tensor* tensor = resampled ? Grown(workspace.tensor, m) : nullptr;
  EigenSystem* eigen = Grown(workspace.eigen, m);
  double arc = 0.0; // arc length of F up to vertex j
  std::int64_t k = 0; // curl vertex
  for (std::int64_t j = 0; j < n; ++j)
  {
    const double length = segmentLength[j];
    const std::int64_t parts = segmentParts[j];
    analysis[k].position = points[j];
    analysis[k].t = arc;
    if (resampled)
      tensor[k] = tensors[j];
    if (source)
      source[k] = Source{ j, 0.0 };
    ++k;
    for (std::int64_t q = 1; q < parts; ++q, ++k)
    {
      const double s = static_cast<double>(q) / static_cast<double>(parts);
      Analysis& a = analysis[k];
      a.position = (1.0 - s) * points[j] + s * points[j + 1];
      a.t = arc + s * length;
      tensor[k] = (1.0 - s) * tensors[j] + s * tensors[j + 1];
      if (source)
        source[k] = Source{ j, s };
    }
    arc += length;
  }

  // 2. The eigen-analysis, warm-started along the fiber (DTIEigenWarmStart.h).
  FiberEigenSystems(resampled ? tensor : tensors, m, eigen);

  // 3. Frames made continuous, and amplitudes. The tangent is only needed where e1 is
  // undefined: at an input vertex the sum of the directions of the nearest non-degenerate
  // segments before and after it, inside a segment its direction.
  CarriedFrame frame;
  Vector3 before = Vector3::Zero(); // direction of the nearest non-degenerate segment before j
  k = 0;
  for (std::int64_t j = 0; j < n; ++j)
  {
    for (std::int64_t q = 0; q < segmentParts[j]; ++q, ++k)
    {
      Analysis& a = analysis[k];
      const EigenSystem& es = eigen[k];
      double a2 = 0.0;
      double a3 = 0.0;
      if (es.Valid() && AmplitudesOf(unit, es.values, a2, a3))
      {
        Vector3 tangent = Vector3::Zero();
        if (NeedsTangent(es))
          tangent = q == 0 ? VertexTangent(before, next[j]) : direction[j];
        CurlFrame(es, tangent, frame);
        a.u2 = a2 * frame.e2;
        a.u3 = a3 * frame.e3;
      }
      else
      {
        a.u2 = a.u3 = Vector3::Zero();
      }
    }
    if (j + 1 < n && !direction[j].isZero())
    {
      before = direction[j];
    }
  }
}

void SinCos(const double* x, std::int64_t n, double* sine, double* cosine)
{
  // Reduction x = k pi/2 + r, |r| <= pi/4, with pi/2 in three parts (fdlibm's pio2_1, pio2_2,
  // pio2_3: the first two have 33 bits, so k * part is exact for |k| < 2^20), then fdlibm's
  // minimax kernels __kernel_sin / __kernel_cos (errors below 1 ulp on [-pi/4, pi/4]). The
  // rounding of x 2/pi to an integer is the 1.5 * 2^52 trick (no SSE4.1 needed). Branch-free, so
  // that the loop vectorizes; callers keep |x| <= kSinCosLimit.
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  constexpr double kRound = 6755399441055744.0; // 1.5 * 2^52
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  for (std::int64_t i = 0; i < n; ++i)
  {
    const double k = (x[i] * kTwoOverPi + kRound) - kRound;
    const double r = ((x[i] - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
    const double z = r * r;
    const double sr = r + (z * r) * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    const double cr6 = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    const double hz = 0.5 * z;
    const double w = 1.0 - hz;
    const double cr = w + (((1.0 - w) - hz) + z * cr6);
    const int q = static_cast<int>(k) & 3;
    const double s0 = (q & 1) ? cr : sr;
    const double c0 = (q & 1) ? sr : cr;
    sine[i] = (q & 2) ? -s0 : s0;
    cosine[i] = ((q + 1) & 2) ? -c0 : c0;
  }
}

void SynthesizeFiber(const Parameters& p, std::uint64_t fiberIndex, const Analysis* analysis,
  std::int64_t m, double* curl, double* displacement)
{
  const double phase = FiberPhaseAngle(p, fiberIndex);
  // Angles grow along the fiber (t is an arc length, W > 0): the last one bounds them all.
  const bool fast = m > 0 && p.frequency * analysis[m - 1].t + phase <= kSinCosLimit;
  constexpr std::int64_t kBlock = 64;
  double angle[kBlock], sine[kBlock], cosine[kBlock];
  for (std::int64_t start = 0; start < m; start += kBlock)
  {
    const std::int64_t count = std::min(kBlock, m - start);
    for (std::int64_t i = 0; i < count; ++i)
      angle[i] = p.frequency * analysis[start + i].t + phase;
    if (fast)
    {
      SinCos(angle, count, sine, cosine);
    }
    else
    {
      for (std::int64_t i = 0; i < count; ++i)
      {
        sine[i] = std::sin(angle[i]);
        cosine[i] = std::cos(angle[i]);
      }
    }
    for (std::int64_t i = 0; i < count; ++i)
    {
      const std::int64_t k = start + i;
      const Analysis& a = analysis[k];
      const Vector3 offset = (p.amplitude * cosine[i]) * a.u2 + (p.amplitude * sine[i]) * a.u3;
      if (curl)
      {
        const Vector3 c = a.position + offset;
        curl[3 * k] = c[0];
        curl[3 * k + 1] = c[1];
        curl[3 * k + 2] = c[2];
      }
      if (displacement)
      {
        displacement[3 * k] = offset[0];
        displacement[3 * k + 1] = offset[1];
        displacement[3 * k + 2] = offset[2];
      }
    }
  }
}

void FiberCurl(const Parameters& p, std::uint64_t fiberIndex, const Vector3* points,
  const Tensor* tensors, std::int64_t n, Workspace& workspace, const FiberOutput& out)
{
  const std::int64_t m = ResampledCount(points, n, MaximumSegmentLength(p));
  Analysis* analysis = Grown(workspace.analysis, m);
  AnalyzeFiber(p, points, tensors, n, workspace, analysis, out.source);
  SynthesizeFiber(p, fiberIndex, analysis, m, out.curl, out.displacement);
}
} // namespace curl
} // namespace dti
