// DTISpiralCurl.cxx: spiral curls of one fiber (see DTISpiralCurl.h for every rule).
#include "DTISpiralCurl.h"

#include "DTIEigenSystem.h"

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

// splitmix64, the same mixer as the phantom noise (docs/phantom.md).
inline std::uint64_t SplitMix64(std::uint64_t z)
{
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Unit vector of v, or zero when v has no direction (zero or non-finite length). The vector is
// first divided by its largest |component| so that neither 1e-300 nor 1e300 lengths break it.
inline Vector3 Direction(const Vector3& v)
{
  const double m = v.cwiseAbs().maxCoeff();
  if (!(m > 0.0) || !std::isfinite(m))
  {
    return Vector3::Zero();
  }
  const Vector3 w = v / m;
  return w / w.norm();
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

// The frame carried from vertex to vertex (the previous vertex with a diffusion tensor).
struct CarriedFrame
{
  Vector3 axis = Vector3::UnitX(); // e1, or the stand-in for it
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

// The (e2, e3) frame of the curl at one vertex from its eigen-analysis and the fiber tangent
// (zero when the fiber has none there), following the rules of DTISpiralCurl.h.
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
      axis = frame.axis;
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
  frame.axis = e2.cross(e3); // right-handed (e1', e2, e3); e1's sign never enters Eq. 11
  frame.e2 = e2;
  frame.e3 = e3;
  frame.valid = true;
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
  constexpr double kCap = 1099511627776.0; // 2^40
  if (!(length > maximumSegmentLength))
  {
    return 1; // also NaN lengths: nothing is inserted
  }
  const double parts = std::ceil(length / maximumSegmentLength);
  return parts < kCap ? static_cast<std::int64_t>(parts) : static_cast<std::int64_t>(kCap);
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
    count += SegmentParts((points[j + 1] - points[j]).norm(), maximumSegmentLength);
  }
  return count;
}

bool Amplitudes(const Parameters& p, const Vector3& sortedEigenvalues, double& a2, double& a3)
{
  a2 = a3 = 0.0;
  // Eigenvalues clamped at 0 (DTIMeasures.h) and divided by the largest: no overflow for any
  // finite tensor, no division by zero.
  const double c1 = std::max(sortedEigenvalues[0], 0.0);
  if (!(c1 > 0.0) || !std::isfinite(c1))
  {
    return false;
  }
  const double r2 = std::max(sortedEigenvalues[1], 0.0) / c1;
  const double r3 = std::max(sortedEigenvalues[2], 0.0) / c1;
  const double sum = 1.0 + r2 + r3;
  const double ln2 = r2 / sum;
  const double ln3 = r3 / sum;
  if (p.mapping == AmplitudeMapping::CpRange)
  {
    const double cp = 2.0 * (ln2 - ln3);
    const double s = std::min(1.0, std::max(0.0, (cp - p.cpLow) / (p.cpHigh - p.cpLow)));
    a2 = p.amplitude * (ln3 + 0.5 * s);
  }
  else
  {
    a2 = p.amplitude * ln2;
  }
  a3 = p.amplitude * ln3;
  return true;
}

void AnalyzeFiber(const Parameters& p, const Vector3* points, const Tensor* tensors,
  std::int64_t n, Workspace& workspace, Analysis* analysis, Source* source)
{
  if (n <= 0)
  {
    return;
  }
  const double h = MaximumSegmentLength(p);
  const EigenSolver solver = DefaultEigenSolver();
  Parameters unit = p; // amplitudes for A = 1: A is applied by SynthesizeFiber
  unit.amplitude = 1.0;

  // Unit direction of every segment (zero for duplicate points) and, for every vertex, the
  // direction of the nearest non-degenerate segment at or after it.
  std::vector<Vector3>& direction = workspace.segmentDirection;
  std::vector<Vector3>& next = workspace.nextDirection;
  direction.resize(static_cast<std::size_t>(n));
  next.resize(static_cast<std::size_t>(n));
  direction[n - 1] = Vector3::Zero();
  next[n - 1] = Vector3::Zero();
  for (std::int64_t j = n - 2; j >= 0; --j)
  {
    direction[j] = Direction(points[j + 1] - points[j]);
    next[j] = direction[j].isZero() ? next[j + 1] : direction[j];
  }

  CarriedFrame frame;
  Vector3 before = Vector3::Zero(); // direction of the nearest non-degenerate segment before
  double arc = 0.0;                 // arc length of F up to vertex j
  std::int64_t k = 0;               // output vertex
  for (std::int64_t j = 0; j < n; ++j)
  {
    const double length = j + 1 < n ? (points[j + 1] - points[j]).norm() : 0.0;
    const std::int64_t parts = j + 1 < n ? SegmentParts(length, h) : 1;
    for (std::int64_t q = 0; q < parts; ++q, ++k)
    {
      const double s = static_cast<double>(q) / static_cast<double>(parts);
      Analysis& a = analysis[k];
      Tensor d;
      Vector3 tangent;
      if (q == 0)
      {
        a.position = points[j];
        d = tensors[j];
        tangent = Direction(before + next[j]);
        if (tangent.isZero())
          tangent = next[j].isZero() ? before : next[j]; // hairpin or end of fiber
      }
      else
      {
        a.position = (1.0 - s) * points[j] + s * points[j + 1];
        d = (1.0 - s) * tensors[j] + s * tensors[j + 1];
        tangent = direction[j];
      }
      a.t = arc + s * length;
      double a2 = 0.0;
      double a3 = 0.0;
      const EigenSystem es = ComputeEigenSystem(d, solver);
      if (es.Valid() && Amplitudes(unit, es.values, a2, a3))
      {
        CurlFrame(es, tangent, frame);
        a.u2 = a2 * frame.e2;
        a.u3 = a3 * frame.e3;
      }
      else
      {
        a.u2 = a.u3 = Vector3::Zero();
      }
      if (source)
      {
        source[k].first = j;
        source[k].weight = s;
      }
    }
    if (j + 1 < n && !direction[j].isZero())
    {
      before = direction[j];
    }
    arc += length;
  }
}

void SynthesizeFiber(const Parameters& p, std::uint64_t fiberIndex, const Analysis* analysis,
  std::int64_t m, double* curl, double* displacement)
{
  const double phase = FiberPhaseAngle(p, fiberIndex);
  for (std::int64_t k = 0; k < m; ++k)
  {
    const Analysis& a = analysis[k];
    const double angle = p.frequency * a.t + phase;
    const Vector3 offset = (p.amplitude * std::cos(angle)) * a.u2 +
      (p.amplitude * std::sin(angle)) * a.u3;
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

void FiberCurl(const Parameters& p, std::uint64_t fiberIndex, const Vector3* points,
  const Tensor* tensors, std::int64_t n, Workspace& workspace, const FiberOutput& out)
{
  const std::int64_t m = ResampledCount(points, n, MaximumSegmentLength(p));
  workspace.analysis.resize(static_cast<std::size_t>(m));
  AnalyzeFiber(p, points, tensors, n, workspace, workspace.analysis.data(), out.source);
  SynthesizeFiber(p, fiberIndex, workspace.analysis.data(), m, out.curl, out.displacement);
}
} // namespace curl
} // namespace dti
