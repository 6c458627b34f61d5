"""Helpers of the DTI Fiber Selection tests: fibers as numpy arrays, polydata made from them,
and the brute-force reference: every segment of every fiber tested against a region in numpy
(an implementation of its own, not the plugin's core), per-fiber verdicts by reduction."""
import numpy as np

from paraview import simple
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

import dtitest


def fibers_of(data):
    """(points (n, 3) float64, offsets (m + 1,)) of the lines of a polydata."""
    lines = data.GetLines()
    offsets = vtk_to_numpy(lines.GetOffsetsArray()).astype(np.int64)
    ids = vtk_to_numpy(lines.GetConnectivityArray()).astype(np.int64)
    points = vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)
    return points[ids], offsets


def polydata(points, offsets, dtype=np.float32):
    """A polydata of polylines: fiber f is points[offsets[f]:offsets[f + 1]]."""
    data = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=dtype), deep=1))
    data.SetPoints(p)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtk(np.asarray(offsets, dtype=np.int64), deep=1),
                  numpy_to_vtk(np.arange(len(points), dtype=np.int64), deep=1))
    data.SetLines(cells)
    return data


def producer(data):
    source = simple.PVTrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    return source


def segments(points, offsets):
    """(a, b, fiber) of every segment; a fiber of one point is one zero-length segment."""
    counts = np.diff(offsets)
    fiber = np.repeat(np.arange(len(counts)), np.maximum(counts - 1, 0))
    starts = np.concatenate([np.arange(o, o + c - 1) for o, c in zip(offsets[:-1], counts)]
                            or [np.zeros(0, dtype=np.int64)]).astype(np.int64)
    single = np.flatnonzero(counts == 1)
    a = np.concatenate([points[starts], points[offsets[single]]])
    b = np.concatenate([points[starts + 1], points[offsets[single]]])
    return a, b, np.concatenate([fiber, single])


def per_fiber(hits, fiber, count):
    """Whether any segment of each fiber hit."""
    out = np.zeros(count, dtype=bool)
    np.logical_or.at(out, fiber, hits)
    return out


def box_hits(a, b, lo, hi):
    """Segments [a, b] (local coordinates) that meet the closed box [lo, hi]: slab clipping."""
    d = b - a
    t0 = np.zeros(len(a))
    t1 = np.ones(len(a))
    ok = np.all(np.isfinite(a), axis=1) & np.all(np.isfinite(b), axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(3):
            flat = d[:, k] == 0
            ok &= ~flat | ((a[:, k] >= lo[k]) & (a[:, k] <= hi[k]))
            u = (lo[k] - a[:, k]) / d[:, k]
            v = (hi[k] - a[:, k]) / d[:, k]
            t0 = np.where(flat, t0, np.maximum(t0, np.minimum(u, v)))
            t1 = np.where(flat, t1, np.minimum(t1, np.maximum(u, v)))
    return ok & (t0 <= t1)


def sphere_hits(a, b, center, radius):
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dd > 0, np.einsum("ij,ij->i", center - a, d) / dd, 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a + t[:, None] * d
    return np.einsum("ij,ij->i", closest - center, closest - center) <= radius * radius


def plane_hits(a, b, origin, normal):
    sa = (a - origin) @ normal
    sb = (b - origin) @ normal
    return ((sa <= 0) & (sb >= 0)) | ((sa >= 0) & (sb <= 0))


def apply(matrix, x):
    """A 4x4 affine map applied to points (n, 3)."""
    return x @ matrix[:3, :3].T + matrix[:3, 3]


def function_matrix(function):
    """The 4x4 matrix of a VTK implicit function's transform (identity without one)."""
    transform = function.GetTransform()
    if transform is None:
        return np.eye(4)
    transform.Update()
    m = transform.GetMatrix()
    return np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)])


def reference_box(proxy, points, offsets):
    """Which fibers meet the Box proxy, from its VTK object's bounds and transform."""
    box = proxy.GetClientSideObject()
    b = box.GetBounds()
    m = function_matrix(box)
    a, e, fiber = segments(points, offsets)
    hits = box_hits(apply(m, a), apply(m, e), np.array(b[0::2]), np.array(b[1::2]))
    return per_fiber(hits, fiber, len(offsets) - 1)


def first_last(points, offsets):
    return points[offsets[:-1]], points[offsets[1:] - 1]


def expected_output(points, offsets, keep):
    """The points and offsets of the kept fibers, in input order."""
    parts = [points[offsets[f]:offsets[f + 1]] for f in np.flatnonzero(keep)]
    pts = np.concatenate(parts) if parts else np.zeros((0, 3))
    offs = np.concatenate([[0], np.cumsum([len(p) for p in parts])]).astype(np.int64)
    return pts, offs


def counts(data):
    fd = data.GetFieldData()
    return (int(fd.GetArray("SelectedCount").GetValue(0)),
            int(fd.GetArray("RejectedCount").GetValue(0)))


def check_selection(name, selection, points, offsets, keep):
    """The filter's output equals the reference: counts, and the kept fibers' points, in order."""
    out = dtitest.fetch(selection)
    kept = int(np.count_nonzero(keep))
    dtitest.check(counts(out) == (kept, len(keep) - kept),
                  "%s: SelectedCount %d, RejectedCount %d (reference %d, %d)"
                  % ((name,) + counts(out) + (kept, len(keep) - kept)))
    pts, offs = fibers_of(out) if out.GetNumberOfLines() else (np.zeros((0, 3)), np.zeros(1))
    want_pts, want_offs = expected_output(points, offsets, keep)
    dtitest.check(np.array_equal(offs, want_offs) and np.array_equal(pts, want_pts),
                  "%s: the %d kept fibers are the reference's, point for point, in order"
                  % (name, kept))
    return out
