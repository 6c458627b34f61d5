"""What the hostile-input cases build their pipelines with (hostile_driver.py runs them): images
and polylines from numpy arrays, small phantoms, files in the work folder, one render view."""
import os

import numpy as np

from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import (vtkCellArray, vtkImageData, vtkMultiBlockDataSet,
                                           vtkPolyData)

NAN = float("nan")
INF = float("inf")
GOOD = np.diag([1.7e-3, 0.3e-3, 0.3e-3]).ravel()
ISO = np.eye(3).ravel() * 1e-3


def vtk_array(name, values):
    array = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
    array.SetName(name)
    return array


class Context:
    def __init__(self, simple, work):
        self.simple = simple
        self.work = work
        self._view = None

    # --- sources of data objects --------------------------------------------------------
    def producer(self, data):
        source = self.simple.TrivialProducer()
        source.GetClientSideObject().SetOutput(data)
        return source

    def image_data(self, dims=(4, 4, 4), tensors=None, name="T", cell=False, spacing=(1, 1, 1),
                   origin=(0, 0, 0), direction=None, active=True):
        """An image with a tensor array `name` (rows: one tensor each; default GOOD everywhere)."""
        image = vtkImageData()
        image.SetDimensions(*dims)
        image.SetSpacing(*spacing)
        image.SetOrigin(*origin)
        if direction is not None:
            image.SetDirectionMatrix(*np.asarray(direction, dtype=float).ravel())
        count = image.GetNumberOfCells() if cell else image.GetNumberOfPoints()
        if tensors is None:
            tensors = np.tile(GOOD, (count, 1))
        tensors = np.asarray(tensors, dtype=float)
        if tensors.ndim == 1:
            tensors = np.tile(tensors, (count, 1))
        if tensors.shape[0] != count and count:
            tensors = np.resize(tensors, (count,) + tensors.shape[1:])
        array = vtk_array(name, tensors)
        attributes = image.GetCellData() if cell else image.GetPointData()
        attributes.AddArray(array)
        if active and array.GetNumberOfComponents() in (6, 9):   # VTK refuses other counts
            attributes.SetActiveTensors(name)
        return image

    def image(self, *args, **kwargs):
        return self.producer(self.image_data(*args, **kwargs))

    def poly_data(self, fibers, tensors=GOOD, kind="lines", extra=None):
        """Polylines (kind "lines"), vertices ("verts") or polygons ("polys") through the points
        of `fibers` (a list of (n, 3) arrays), with a tensor point array "Tensors"."""
        fibers = [np.asarray(f, dtype=float).reshape(-1, 3) for f in fibers]
        points = np.concatenate(fibers) if fibers else np.zeros((0, 3))
        counts = np.array([len(f) for f in fibers], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        data = vtkPolyData()
        vtk_points = vtkPoints()
        vtk_points.SetData(numpy_to_vtk(points, deep=1))
        data.SetPoints(vtk_points)
        cells = vtkCellArray()
        cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=1),
                      numpy_to_vtkIdTypeArray(np.arange(len(points), dtype=np.int64), deep=1))
        {"lines": data.SetLines, "verts": data.SetVerts, "polys": data.SetPolys}[kind](cells)
        if tensors is not None:
            values = np.asarray(tensors, dtype=float)
            if values.ndim == 1:
                values = np.tile(values, (len(points), 1))
            data.GetPointData().AddArray(vtk_array("Tensors", values))
            data.GetPointData().SetActiveTensors("Tensors")
        for name, values in (extra or {}).items():
            data.GetPointData().AddArray(vtk_array(name, values))
        return data

    def poly(self, *args, **kwargs):
        return self.producer(self.poly_data(*args, **kwargs))

    def multiblock(self, blocks):
        data = vtkMultiBlockDataSet()
        data.SetNumberOfBlocks(len(blocks))
        for i, block in enumerate(blocks):
            data.SetBlock(i, block)
        return self.producer(data)

    def straight(self, count=3, points=20, length=20.0):
        """`count` straight fibers along x, `points` points each."""
        x = np.linspace(0.0, length, points)
        return [np.stack([x, np.full_like(x, 2.0 * i), np.zeros_like(x)], axis=1)
                for i in range(count)]

    def phantom(self, **properties):
        settings = dict(Dimensions=[8, 8, 4])
        settings.update(properties)
        return self.simple.DTIPhantom(**settings)

    def tracked(self, **properties):
        """Fibers tracked through a small Fig. 4(a) phantom."""
        return self.simple.DTIFiberTracking(Input=self.phantom(Pattern=3, Dimensions=[16, 16, 4]),
                                            **properties)

    # --- files ----------------------------------------------------------------------------
    def path(self, name):
        return os.path.join(self.work, name)

    def write(self, name, content):
        mode = "wb" if isinstance(content, bytes) else "w"
        with open(self.path(name), mode) as f:
            f.write(content)
        return self.path(name)

    def reader(self, path, **properties):
        return self.simple.DTINrrdReader(FileName=path, **properties)

    # --- rendering ------------------------------------------------------------------------
    def view(self):
        if self._view is None:
            self._view = self.simple.CreateRenderView()
            self._view.ViewSize = [200, 200]
            self._view.OrientationAxesVisibility = 0
        return self._view

    def render(self, source, **properties):
        """Shows `source` as Illuminated Shadowed Lines with `properties`, renders, returns None
        (the case checks the log: errors, warnings, a crash)."""
        view = self.view()
        display = self.simple.Show(source, view)
        display.SetRepresentationType("Illuminated Shadowed Lines")
        for name, value in properties.items():
            setattr(display, name, value)
        view.ResetCamera()
        self.simple.Render(view)
        return None


# --- property sweeps ---------------------------------------------------------------------
def sweep_values(lo, hi, integer=False):
    """At and beyond a range: the ends, one past them, 0, -1, NaN, +-Inf, +-1e300, 1e-300."""
    values = []
    # Integer properties: ParaView's proxies refuse what is no C int (NaN, Inf, 1e300, 2^31)
    # with a TypeError when it is set; NaN and 2^31 stand for them all.
    extremes = (NAN, 2 ** 31) if integer else (NAN, INF, -INF, 1e300, 1e-300)
    for value in (lo, hi, None if lo is None else lo - 1, None if hi is None else hi + 1, 0,
                  -1) + extremes:
        if value is None or any(repr(float(value)) == repr(float(v)) for v in values):
            continue
        values.append(value)
    return values


def expectation(value, lo, hi, enum=False):
    """NaN and Inf must be flagged (an error or a warning), so must an enumeration's values
    outside [lo, hi]; the rest: an error or a result."""
    if isinstance(value, float) and not np.isfinite(value):
        return "flagged"
    if enum and not lo <= value <= hi:
        return "flagged"
    return "either"


def sweep(prefix, prop, lo, hi, build, integer=False, words=None, component=None, enum=False,
          **options):
    """Cases `prefix.prop=value` for every sweep value; build(context, value) makes the proxy.
    For a vector property, `component` is the index that gets the value (build sees it)."""
    from hostile_driver import Case
    cases = []
    for value in sweep_values(lo, hi, integer):
        label = "%s.%s%s=%r" % (prefix, prop, "" if component is None else "[%d]" % component,
                                value)
        cases.append(Case(label, prefix, (lambda context, v=value: build(context, v)),
                          expect=expectation(value, lo, hi, enum), words=words or (prop,),
                          **options))
    return cases
