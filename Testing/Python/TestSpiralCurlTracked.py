"""DTI Spiral Curl on fibers tracked by DTI Fiber Tracking through the Fig. 4(a) phantom (linear
to planar, MinimumLinearity 0.2 so that e1 = x is defined everywhere): the whole pipeline as a
user runs it. The tracked fibers run along x; the curls must be Eq. 11 exactly: no displacement
at cl = 1, a sine A ln2 cos(W t) along y with ln2 = cp / 2 = 0.4 v, nothing along x or z."""
import numpy as np

import dtitest
from dtitest import check, check_close, point_array
from vtkmodules.util.numpy_support import vtk_to_numpy

simple = dtitest.load_plugin()
A, W = 2.0, 1.0

phantom = simple.DTIPhantom(Pattern=0, Dimensions=[32, 32, 8], Spacing=[2, 2, 2],
                            MinimumLinearity=0.2)
tracking = simple.DTIFiberTracking(Input=phantom, SeedingMode=1, SeedSliceAxis=0,
                                   ComputeTensors=1, ComputeArcLength=1)
fibers = dtitest.fetch(tracking)
check(fibers.GetNumberOfCells() > 100, "%d fibers tracked" % fibers.GetNumberOfCells())
curl = simple.DTISpiralCurl(Input=tracking, Tensors=["POINTS", "Tensors"], Amplitude=A,
                            Frequency=W, RandomPhase=0, ComputeDisplacement=1)
data = dtitest.fetch(curl)
check(data.GetNumberOfCells() == fibers.GetNumberOfCells(), "one curl per tracked fiber")
for name in ("Tensors", "ArcLength", "FA"):
    check(data.GetPointData().GetArray(name) is not None, "tracking's %s array carried" % name)

# Expected vertex count: every tracked segment split into ceil(length / h) parts.
h = 2 * np.pi / (W * 16)
in_points = vtk_to_numpy(fibers.GetPoints().GetData())
in_offsets = vtk_to_numpy(fibers.GetLines().GetOffsetsArray())
expected = 0
for a, b in zip(in_offsets[:-1], in_offsets[1:]):
    lengths = np.linalg.norm(np.diff(in_points[a:b], axis=0), axis=1)
    expected += 1 + int(np.sum(np.where(lengths > h, np.ceil(lengths / h), 1)))
check(data.GetNumberOfPoints() == expected,
      "resampled to %d vertices (%d tracked)" % (expected, len(in_points)))

points = vtk_to_numpy(data.GetPoints().GetData())
d = point_array(data, "Displacement")
offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray())
y_min, y_max = fibers.GetBounds()[2:4]
worst = straight = 0.0
for a, b in zip(offsets[:-1], offsets[1:]):
    f = points[a:b] - d[a:b]
    straight = max(straight, np.max(np.abs(f[:, 1:] - f[0, 1:])))
    v = (f[0, 1] - y_min) / (y_max - y_min)
    t = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(f, axis=0), axis=1))])
    sign = 1.0 if d[a, 1] >= 0 else -1.0
    worst = max(worst, np.max(np.abs(d[a:b, 1] - sign * A * 0.4 * v * np.cos(W * t))),
                np.max(np.abs(d[a:b, [0, 2]])))
check_close("tracked fibers run along x (y, z constant)", straight, 0, 1e-9)
check_close("every tracked curl is Eq. 11: d = (0, A 0.4 v cos(W t), 0)", worst, 0, 1e-6)
flat = np.abs(vtk_to_numpy(fibers.GetPoints().GetData())[:, 1] - y_min) < 1e-9
check(np.any(flat), "a fiber was tracked along the cl = 1 row")
bottom = np.abs(points[:, 1] - d[:, 1] - y_min) < 1e-9
check_close("cl = 1 row: no displacement", d[bottom], 0, 1e-12)

dtitest.finish()
