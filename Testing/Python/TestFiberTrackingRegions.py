"""DTI Fiber Tracking with regions of interest (IncludeRegion, ExcludeRegion, EndRegion): the
fibers kept are exactly those of the tracking without regions that pass a brute-force test of
every segment written here in numpy (slabs for a box, closest point for a sphere, signs for a
plane), with the same points, arrays and seed ids; a fiber that jumps over a plane with 2 mm
steps still counts; the rejected seeds are counted by reason; moving a region re-executes;
bad regions give a clear error and an empty output; the regions survive a state file."""
import os

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import dtitest
from dtitest import CapturedErrors, check

simple = dtitest.load_plugin()
phantom = simple.DTIPhantom(Pattern="Circles", Dimensions=[48, 48, 6])
phantom.UpdatePipeline()
bounds = phantom.GetDataInformation().GetBounds()
centre = np.array([(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2,
                   (bounds[4] + bounds[5]) / 2])


def fibers_of(data):
    """[(seed id, points (n, 3) float64, FA)] of every polyline."""
    pts = vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)
    fa = vtk_to_numpy(data.GetPointData().GetArray("FA"))
    offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray())
    conn = vtk_to_numpy(data.GetLines().GetConnectivityArray())
    seeds = vtk_to_numpy(data.GetCellData().GetArray("SeedId"))
    return [(int(seeds[i]), pts[conn[offsets[i]:offsets[i + 1]]], fa[conn[offsets[i]:offsets[i + 1]]])
            for i in range(len(offsets) - 1)]


def box_meets(p, lo, hi):
    """Whether any segment of the polyline p meets the box [lo, hi] (slabs, exact)."""
    a, b = p[:-1], p[1:]
    d = b - a
    t0, t1 = np.zeros(len(a)), np.ones(len(a))
    for axis in range(3):
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (lo[axis] - a[:, axis]) / d[:, axis]
            v = (hi[axis] - a[:, axis]) / d[:, axis]
        flat = d[:, axis] == 0
        inside = (a[:, axis] >= lo[axis]) & (a[:, axis] <= hi[axis])
        near, far = np.minimum(u, v), np.maximum(u, v)
        t0 = np.where(flat, np.where(inside, t0, 2.0), np.maximum(t0, near))
        t1 = np.where(flat, np.where(inside, t1, -1.0), np.minimum(t1, far))
    return bool(np.any(t0 <= t1))


def sphere_meets(p, c, r):
    a, b = p[:-1], p[1:]
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.where(dd > 0, np.einsum("ij,ij->i", c - a, d) / dd, 0.0), 0.0, 1.0)
    q = a + t[:, None] * d
    return bool(np.any(np.einsum("ij,ij->i", q - c, q - c) <= r * r))


def plane_meets(p, o, n):
    s = (p - o) @ n
    return bool(np.any((s[:-1] <= 0) & (s[1:] >= 0) | (s[:-1] >= 0) & (s[1:] <= 0)))


def track(**regions):
    return simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice", **regions)


def set_box(proxy, lo, hi):
    proxy.UseReferenceBounds = 0
    proxy.Position = list(lo)
    proxy.Length = list(np.asarray(hi) - np.asarray(lo))
    proxy.Rotation = [0, 0, 0]


def expect_selected(name, tracked_with, reference, keep):
    """tracked_with's fibers are exactly reference's fibers f with keep(points), unchanged."""
    got = {s: (p, fa) for s, p, fa in fibers_of(dtitest.fetch(tracked_with))}
    want = {s: (p, fa) for s, p, fa in reference if keep(p)}
    check(sorted(got) == sorted(want),
          "%s: %d fibers kept, the brute force keeps %d (the same seeds: %s)"
          % (name, len(got), len(want), sorted(got) == sorted(want)))
    same = all(np.array_equal(got[s][0], want[s][0]) and np.array_equal(got[s][1], want[s][1])
               for s in got if s in want)
    check(same, "%s: every kept fiber has the points and FA of the tracking without regions" % name)
    check(0 < len(want) < len(reference), "%s: not vacuous (%d of %d kept)"
          % (name, len(want), len(reference)))
    return got


plain = fibers_of(dtitest.fetch(track()))
check(len(plain) > 500, "%d fibers without regions" % len(plain))

# --- Include box on one side of the circles. ---
lo, hi = centre + [8, -3, -10], centre + [14, 3, 10]
t = track(IncludeRegion="Box")
set_box(t.IncludeRegion, lo, hi)
expect_selected("IncludeRegion Box", t, plain, lambda p: box_meets(p, lo, hi))

# --- Exclude sphere; also include plane + exclude sphere together. ---
c, r = centre + [0, 10, 0], 4.0
t = track(ExcludeRegion="Sphere")
t.ExcludeRegion.Center, t.ExcludeRegion.Radius = list(c), r
expect_selected("ExcludeRegion Sphere", t, plain, lambda p: not sphere_meets(p, c, r))
rejected = vtk_to_numpy(dtitest.fetch(t).GetFieldData().GetArray("RejectedSeeds")).ravel()
names = dtitest.fetch(t).GetFieldData().GetAbstractArray("TerminationReasonNames")
names = [names.GetValue(i) for i in range(names.GetNumberOfValues())]
check("ExcludeRegion" in names and rejected[names.index("ExcludeRegion")] > 0,
      "RejectedSeeds counts ExcludeRegion (%d)" % rejected[names.index("ExcludeRegion")])

n = np.array([1.0, 0.2, 0.0])
t = track(IncludeRegion="Plane", ExcludeRegion="Sphere")
t.IncludeRegion.Origin, t.IncludeRegion.Normal = list(centre), list(n)
t.ExcludeRegion.Center, t.ExcludeRegion.Radius = list(c), r
expect_selected("Include Plane + Exclude Sphere", t, plain,
                lambda p: plane_meets(p, centre, n) and not sphere_meets(p, c, r))

# --- End region: the first or the last point in the box. ---
elo, ehi = centre + [-30, -30, -10], centre + [0, 30, 10]
t = track(EndRegion="Box")
set_box(t.EndRegion, elo, ehi)
inside = lambda x: bool(np.all(x >= elo) and np.all(x <= ehi))
expect_selected("EndRegion Box", t, plain, lambda p: inside(p[0]) or inside(p[-1]))

# --- 2 mm steps over a plane: decided on segments, not on the points. ---
coarse = dict(StepUnit="Millimetres", StepSize=2.0, IntegrationMethod="Euler")
plain2 = fibers_of(dtitest.fetch(track(**coarse)))
o2 = centre + [0.37, 0, 0]
t = track(IncludeRegion="Plane", **coarse)
t.IncludeRegion.Origin, t.IncludeRegion.Normal = list(o2), [1, 0, 0]
got = expect_selected("Plane, 2 mm steps", t, plain2, lambda p: plane_meets(p, o2, np.array([1.0, 0, 0])))
on_plane = sum(np.any(np.abs(p[:, 0] - o2[0]) < 1e-3) for s, (p, fa) in got.items())
check(on_plane < len(got) / 10, "2 mm steps: %d of %d kept fibers have no point on the plane"
      % (len(got) - on_plane, len(got)))

# --- Moving the region re-executes the filter. ---
t = track(IncludeRegion="Sphere")
t.IncludeRegion.Center, t.IncludeRegion.Radius = list(c), r
first = dtitest.fetch(t).GetNumberOfCells()
t.IncludeRegion.Center = list(centre + [0, -10, 0])
t.IncludeRegion.Radius = 1.0
second = dtitest.fetch(t).GetNumberOfCells()
check(first != second, "moving the Sphere re-executes (%d then %d fibers)" % (first, second))

# --- Bad regions: a clear error, an empty output, no crash. ---
for label, configure in (("negative radius", lambda s: setattr(s, "Radius", -1.0)),
                         ("NaN centre", lambda s: setattr(s, "Center", [float("nan"), 0, 0]))):
    t = track(IncludeRegion="Sphere")
    configure(t.IncludeRegion)
    with CapturedErrors() as log:
        out = dtitest.fetch(t)
    check("include region" in log.text and out.GetNumberOfCells() == 0,
          "%s: error naming the include region, empty output (%r)" % (label, log.text[:200]))
t = track(IncludeRegion="Box")
set_box(t.IncludeRegion, lo, hi)
t.IncludeRegion.Length = [0, 1, 1]
with CapturedErrors() as log:
    out = dtitest.fetch(t)
check(log.text != "" and out.GetNumberOfCells() == 0,
      "zero-length box: an error, empty output (%r)" % log.text[:160])

# --- State: the region's type and parameters come back. ---
t = track(IncludeRegion="Sphere", ExcludeRegion="Box")
t.IncludeRegion.Center, t.IncludeRegion.Radius = list(c), 3.5
set_box(t.ExcludeRegion, lo, hi)
simple.RenameSource("tracked", t)
count = dtitest.fetch(t).GetNumberOfCells()
state = os.path.join(dtitest.args().output_dir, "tracking-regions.pvsm")
simple.SaveState(state)
simple.ResetSession()
simple = dtitest.load_plugin()
simple.LoadState(state)
again = simple.FindSource("tracked")
check(again.IncludeRegion.GetXMLName() == "Sphere" and again.IncludeRegion.Radius == 3.5 and
      again.ExcludeRegion.GetXMLName() == "Box", "state: the regions' types and values restored")
check(dtitest.fetch(again).GetNumberOfCells() == count, "state: the same %d fibers" % count)
dtitest.finish()
