// DTIRegionLabels.cxx: the label region's exact voxel walk (DTIRegionLabels.h).
#include "DTIRegionLabels.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace dti
{
namespace
{
// Cell (i, j, k) is [i, i+1] x [j, j+1] x [k, k+1] in shifted index coordinates
// (index + 0.5). A closed point belongs to one cell, or to 2, 4 or 8 on faces, edges, corners.
std::size_t VoxelIndex(const Region& r, int i, int j, int k)
{
  return (static_cast<std::size_t>(k) * static_cast<std::size_t>(r.dims[1]) +
           static_cast<std::size_t>(j)) *
    static_cast<std::size_t>(r.dims[0]) +
    static_cast<std::size_t>(i);
}

// floor and ceil of a value clamped to [-1, dims + 1] (no libm call on the voxel walk's path).
int Floor(double x)
{
  const int i = static_cast<int>(x);
  return i > x ? i - 1 : i;
}

int Ceil(double x)
{
  const int i = static_cast<int>(x);
  return i < x ? i + 1 : i;
}

bool CellsAtPointWanted(const Region& r, const Vector3& q)
{
  int first[3], last[3];
  for (int k = 0; k < 3; ++k)
  {
    const double x = std::clamp(q[k], -1.0, static_cast<double>(r.dims[k]) + 1.0);
    first[k] = std::max(0, Ceil(x) - 1);
    last[k] = std::min(r.dims[k] - 1, Floor(x));
    if (first[k] > last[k])
    {
      return false;
    }
  }
  const std::vector<std::uint8_t>& wanted = *r.wanted;
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int i = first[0]; i <= last[0]; ++i)
        if (wanted[VoxelIndex(r, i, j, k)])
        {
          return true;
        }
  return false;
}

// The part [t0, t1] of a + t d inside the grid's closed box [0, dims]; false if none.
bool ClipToGrid(const Region& r, const Vector3& a, const Vector3& d, double& t0, double& t1)
{
  t0 = 0.0;
  t1 = 1.0;
  for (int k = 0; k < 3; ++k)
  {
    const double size = static_cast<double>(r.dims[k]);
    if (d[k] == 0.0)
    {
      if (a[k] < 0.0 || a[k] > size)
      {
        return false;
      }
      continue;
    }
    double u = -a[k] / d[k], v = (size - a[k]) / d[k];
    if (u > v)
    {
      std::swap(u, v);
    }
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return t0 <= t1;
}

// The general walk: the events are the entry and exit points and every crossing
// of a cell face; the cells touched are those at each event point and those holding the
// midpoint between two events (a segment lying in a face touches both sides there).
bool WalkEveryEvent(
  const Region& r, const Vector3& a, const Vector3& b, const Vector3& entry, double t0, double t1)
{
  const Vector3 d = b - a;
  if (CellsAtPointWanted(r, entry))
  {
    return true;
  }
  double plane[3], tNext[3];
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
  {
    plane[k] = d[k] > 0.0 ? std::floor(entry[k]) + 1.0 : std::ceil(entry[k]) - 1.0;
    tNext[k] = d[k] != 0.0 ? (plane[k] - a[k]) / d[k] : inf;
  }
  double tPrev = t0;
  for (;;)
  {
    const double t = std::min({ tNext[0], tNext[1], tNext[2] });
    if (!(t < t1))
    {
      break;
    }
    if (t > tPrev && CellsAtPointWanted(r, a + (0.5 * (tPrev + t)) * d))
    {
      return true;
    }
    Vector3 q = a + t * d;
    for (int k = 0; k < 3; ++k)
    {
      if (tNext[k] == t)
      {
        q[k] = plane[k]; // exactly on the face it crosses
        plane[k] += d[k] > 0.0 ? 1.0 : -1.0;
        tNext[k] = (plane[k] - a[k]) / d[k];
      }
    }
    if (CellsAtPointWanted(r, q))
    {
      return true;
    }
    tPrev = std::max(tPrev, t);
  }
  const Vector3 exit = t1 == 1.0 ? b : Vector3(a + t1 * d);
  return (t1 > tPrev && CellsAtPointWanted(r, a + (0.5 * (tPrev + t1)) * d)) ||
    CellsAtPointWanted(r, exit);
}

// Whether a point of the clipped segment lies on a face between two cells (an integer
// coordinate strictly inside the grid): there the segment touches the cells on both sides.
bool OnInnerFace(const Region& r, const Vector3& q)
{
  for (int k = 0; k < 3; ++k)
  {
    if (q[k] > 0.0 && q[k] < r.dims[k] && static_cast<double>(Floor(q[k])) == q[k])
    {
      return true;
    }
  }
  return false;
}

// Whether both ends lie strictly inside one cell (off its faces): then the segment is in that
// cell only. `cell` receives it.
bool InOneCell(const Region& r, const Vector3& a, const Vector3& b, int cell[3])
{
  for (int k = 0; k < 3; ++k)
  {
    if (!(a[k] > 0.0 && a[k] < r.dims[k] && b[k] > 0.0 && b[k] < r.dims[k]))
    {
      return false;
    }
    const int ca = static_cast<int>(a[k]), cb = static_cast<int>(b[k]); // floor: positive
    if (ca != cb || ca == a[k] || cb == b[k])
    {
      return false;
    }
    cell[k] = ca;
  }
  return true;
}

// Amanatides-Woo in integers, for the usual segment: it starts and ends inside cells (or on
// the grid's outer faces) and crosses one face at a time. Anything else (an end, or the whole
// segment, on an inner face, or a crossing through an edge or a corner) takes the general walk.
} // namespace

bool LabelsMeet(const Region& r, const Vector3& aIndex, const Vector3& bIndex)
{
  const Vector3 half = Vector3::Constant(0.5);
  const Vector3 a = aIndex + half, b = bIndex + half, d = b - a;
  int cell[3];
  if (InOneCell(r, a, b, cell)) // the usual step of a tracker: one lookup
  {
    return (*r.wanted)[VoxelIndex(r, cell[0], cell[1], cell[2])] != 0;
  }
  double t0, t1;
  if (!ClipToGrid(r, a, d, t0, t1))
  {
    return false;
  }
  const Vector3 entry = t0 == 0.0 ? a : Vector3(a + t0 * d);
  const Vector3 exit = t1 == 1.0 ? b : Vector3(a + t1 * d);
  if (OnInnerFace(r, entry) || OnInnerFace(r, exit))
  {
    return WalkEveryEvent(r, a, b, entry, t0, t1);
  }
  double plane[3], tNext[3];
  std::ptrdiff_t stride[3] = { 1, r.dims[0], std::ptrdiff_t(r.dims[0]) * r.dims[1] };
  std::ptrdiff_t index = 0;
  for (int k = 0; k < 3; ++k)
  {
    cell[k] = std::clamp(Floor(std::clamp(entry[k], 0.0, double(r.dims[k]))), 0, r.dims[k] - 1);
    index += cell[k] * stride[k];
    plane[k] = d[k] > 0.0 ? cell[k] + 1.0 : double(cell[k]);
    tNext[k] = d[k] != 0.0 ? (plane[k] - a[k]) / d[k] : std::numeric_limits<double>::infinity();
    stride[k] = d[k] > 0.0 ? stride[k] : -stride[k];
  }
  const std::uint8_t* wanted = r.wanted->data();
  for (;;)
  {
    if (wanted[index])
    {
      return true;
    }
    const int k = tNext[0] <= tNext[1] ? (tNext[0] <= tNext[2] ? 0 : 2)
                                       : (tNext[1] <= tNext[2] ? 1 : 2);
    const double t = tNext[k];
    if (!(t < t1))
    {
      return false;
    }
    if ((k != 0 && tNext[0] == t) || (k != 1 && tNext[1] == t) || (k != 2 && tNext[2] == t))
    {
      return WalkEveryEvent(r, a, b, entry, t0, t1);
    }
    cell[k] += d[k] > 0.0 ? 1 : -1;
    if (cell[k] < 0 || cell[k] >= r.dims[k])
    {
      return false;
    }
    index += stride[k];
    plane[k] += d[k] > 0.0 ? 1.0 : -1.0;
    tNext[k] = (plane[k] - a[k]) / d[k];
  }
}

bool LabelsContain(const Region& r, const Vector3& index)
{
  return CellsAtPointWanted(r, index + Vector3::Constant(0.5));
}
} // namespace dti
