"""DTI Spiral Curl on the paper's Fig. 4 phantoms (docs/phantom.md), measured numerically:
(a) linear to planar: no displacement where cl = 1, a sine of amplitude A ln2 = A cp / 2 in the
e1-e2 (x-y) plane as cp grows; (b) linear to spherical: a circular helix of radius A cs / 3;
(c) cp = 1 with the plane turning: the displacement follows e2 = (0, cos t, sin t) from
horizontal to vertical. Fibers: straight polylines along x with probed tensors."""
import numpy as np

import curlfibers
import dtitest
from dtitest import check, check_close, point_array
from vtkmodules.util.numpy_support import vtk_to_numpy

simple = dtitest.load_plugin()

A, W = 2.0, 1.0
DIMS, SPACING = [32, 32, 8], 2.0
E = (DIMS[1] - 1) * SPACING  # y extent of the voxel centres, 62 mm


def curls(pattern, rows, **properties):
    phantom = simple.DTIPhantom(Pattern=pattern, Dimensions=DIMS, Spacing=[SPACING] * 3)
    phantom_data = dtitest.fetch(phantom)
    probe = curlfibers.probed_fibers(phantom, curlfibers.rows_along_x(phantom_data, rows))
    curl = simple.DTISpiralCurl(Input=probe, Tensors=["POINTS", "Tensors"], Amplitude=A,
                                Frequency=W, RandomPhase=0, ComputeDisplacement=1, **properties)
    return probe, curl, dtitest.fetch(curl)


def fibers_of(data):
    """[(points, displacement)] per output polyline."""
    points = vtk_to_numpy(data.GetPoints().GetData())
    displacement = point_array(data, "Displacement")
    offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray())
    return [(points[a:b], displacement[a:b]) for a, b in zip(offsets[:-1], offsets[1:])]


# Rows on voxel centres (so the probed tensors are exactly the phantom's, no y interpolation).
levels = np.array([0, 4, 8, 16, 24, 31])
rows = -E / 2 + levels * SPACING
v = levels / 31.0

# (a) Linear to planar.
probe, curl, data = curls(0, rows)
check(data.GetNumberOfCells() == len(rows), "(a) one curl per fiber")
x_start = data.GetBounds()[0]
for (points, d), level in zip(fibers_of(data), v):
    fiber = points - d
    t = fiber[:, 0] - x_start  # arc length from the first vertex
    check_close("(a) v = %.2f: fiber vertices stay on the line" % level, fiber[:, 1:],
                np.broadcast_to(fiber[:1, 1:], fiber[:, 1:].shape), 1e-12)
    check_close("(a) v = %.2f: displacement across the fiber (x = 0)" % level, d[:, 0], 0, 1e-12)
    check_close("(a) v = %.2f: in the e1-e2 plane (z = 0): a sine, not a helix" % level,
                d[:, 2], 0, 1e-12)
    sign = 1.0 if d[0, 1] >= 0 else -1.0
    check_close("(a) v = %.2f: d_y = A ln2 cos(W t), ln2 = cp / 2 = v / 2" % level,
                d[:, 1], sign * A * level / 2 * np.cos(W * t), 1e-9)
check(np.max(np.abs(fibers_of(data)[0][1])) == 0.0, "(a) cl = 1: no displacement at all")
check_close("(a) cp = 1: amplitude A ln2 = A / 2", np.max(np.abs(fibers_of(data)[-1][1][:, 1])),
            A / 2, 1e-3)

# (b) Linear to spherical: l2 = l3, a helix of radius A cs / 3 around x.
probe, curl, data = curls(1, rows)
for (points, d), level in zip(fibers_of(data), v):
    radius = np.linalg.norm(d, axis=1)
    check_close("(b) v = %.2f: helix radius A ln2 = A ln3 = A cs / 3" % level, radius,
                A * level / 3, 1e-9)
    check_close("(b) v = %.2f: displacement across the fiber" % level, d[:, 0], 0, 1e-12)
    if level > 0:
        check_close("(b) v = %.2f: equal amplitudes along y and z" % level,
                    [np.max(np.abs(d[:, 1])), np.max(np.abs(d[:, 2]))], A * level / 3,
                    2e-3 * A)
        angle = np.unwrap(np.arctan2(d[:, 2], d[:, 1]))
        t = (points - d)[:, 0] - x_start
        slope = np.polyfit(t, angle, 1)[0]
        check_close("(b) v = %.2f: the helix turns W rad per mm" % level, abs(slope), W, 1e-9)

# (c) cp = 1, the plane turns from x-y (left) to x-z (right): theta = pi/2 u.
probe, curl, data = curls(2, rows[1:-1])
bounds = dtitest.fetch(probe).GetBounds()
for points, d in fibers_of(data):
    x = (points - d)[:, 0]
    theta = 0.5 * np.pi * (x - bounds[0]) / (bounds[1] - bounds[0])
    e2 = np.stack([np.zeros_like(theta), np.cos(theta), np.sin(theta)], axis=1)
    e3 = np.stack([np.zeros_like(theta), -np.sin(theta), np.cos(theta)], axis=1)
    big = np.linalg.norm(d, axis=1) > 0.3 * A / 2
    along = np.abs(np.sum(d * e2, axis=1)) / np.linalg.norm(d, axis=1)
    check(np.all(along[big] > np.cos(np.radians(2.0))),
          "(c) displacement within 2 degrees of e2(x) (worst %.3f deg)"
          % np.degrees(np.arccos(np.min(along[big]))))
    check_close("(c) out of the diffusion plane: below 1 percent of A", np.sum(d * e3, axis=1), 0,
                0.01 * A)
    check_close("(c) amplitude A / 2 (cp = 1)", np.max(np.linalg.norm(d, axis=1)), A / 2, 2e-2)
    left, right = x < bounds[0] + 4, x > bounds[1] - 4
    check(np.max(np.abs(d[left, 2])) < 0.15 * np.max(np.abs(d[left, 1])),
          "(c) left: horizontal (in the fibers' x-y plane)")
    check(np.max(np.abs(d[right, 1])) < 0.15 * np.max(np.abs(d[right, 2])),
          "(c) right: vertical (x-z plane)")
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    check(np.max(steps) < 0.5 + A / 2 * (W * 0.5 + 0.1), "(c) no jumps along the curl")

# Only this filter re-executes when its own parameters change.
probe_time = probe.GetClientSideObject().GetOutputDataObject(0).GetMTime()
before = dtitest.fetch(curl).GetPoints().GetData().GetRange(1)
curl.Amplitude = 2 * A
curl.RandomPhase = 1
after = dtitest.fetch(curl)
check(probe.GetClientSideObject().GetOutputDataObject(0).GetMTime() == probe_time,
      "changing Amplitude and phase leaves the probed fibers untouched")
check_close("doubling A doubles the amplitude",
            np.max(np.linalg.norm(point_array(after, "Displacement"), axis=1)), A, 2e-2)
curl.Frequency = 1.5 * W
check(dtitest.fetch(curl).GetNumberOfPoints() > 0 and
      probe.GetClientSideObject().GetOutputDataObject(0).GetMTime() == probe_time,
      "changing Frequency leaves the probed fibers untouched")
curl.Frequency = W


# The cached analysis: reused when only Amplitude / phase / seed change, identical to a fresh
# computation, and dropped when the data or the resampling change.
# (The plugin's classes are not wrapped for Python: a reused analysis shows as the same output
# lines object, a new one as new lines.)
def lines_time(data):
    return data.GetLines().GetOffsetsArray().GetMTime()


class Server:
    def __init__(self, proxy):
        self.proxy, self.last = proxy, lines_time(dtitest.fetch(proxy))

    def GetLastExecutionUsedCache(self):
        now = lines_time(self.proxy.GetClientSideObject().GetOutputDataObject(0))
        reused, self.last = now == self.last, now
        return reused


server = Server(curl)
curl.Amplitude = 3 * A
dtitest.fetch(curl)
check(server.GetLastExecutionUsedCache(), "Amplitude changed: cached analysis reused")
curl.Amplitude = 2 * A
dtitest.fetch(curl)
fresh = simple.DTISpiralCurl(Input=probe, Tensors=["POINTS", "Tensors"], Amplitude=2 * A,
                             Frequency=W, RandomPhase=1, ComputeDisplacement=1, CacheAnalysis=0)
check(np.array_equal(vtk_to_numpy(dtitest.fetch(fresh).GetPoints().GetData()),
                     vtk_to_numpy(after.GetPoints().GetData())),
      "cached result bit-identical to a fresh computation")
fresh_server = Server(fresh)
fresh.Amplitude = A
dtitest.fetch(fresh)
check(not fresh_server.GetLastExecutionUsedCache(), "CacheAnalysis off: analysed every time")
curl.RandomSeed = 11
dtitest.fetch(curl)
check(server.GetLastExecutionUsedCache(), "RandomSeed changed: cached analysis reused")
curl.SamplesPerTurn = 17  # h = 0.37 mm: the 0.5 mm steps are still split in two
dtitest.fetch(curl)
check(server.GetLastExecutionUsedCache(), "SamplesPerTurn changed, same resampling: reused")
curl.Frequency = 2 * W  # h = 0.18 mm: split in three
dtitest.fetch(curl)
check(not server.GetLastExecutionUsedCache(), "Frequency changed the resampling: analysed again")
phantom = probe.SourceDataArrays
phantom.Pattern = 0
changed = dtitest.fetch(curl)
check(not server.GetLastExecutionUsedCache(), "input changed: analysed again")
check(np.max(np.abs(point_array(changed, "Displacement")[:, 2])) < 1e-12,
      "input changed: the new tensors are used (Fig. 4(a) sines in the x-y plane)")

dtitest.finish()
