"""Helpers of the "Illuminated Shadowed Lines" tests: phantom line sets built on the server
side (ProgrammableSource, so they work in client-server sessions too), a render view set up for
pixel measurements, and reading back what was rendered.

The phantom sets do not depend on the tracking filter: they are analytic polylines (helix
bundles, circles, straight lines) with exactly known tangents.
"""
import os

import numpy as np

from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import dtitest

REPRESENTATION = "Illuminated Shadowed Lines"

# A polyline set from a list of (n, 3) numpy arrays, as a ProgrammableSource script. Each
# polyline gets point arrays "ArcLength" and "Height" (z) and a cell array "FiberIndex".
_SCRIPT = """
# Underscored names: in a builtin session ParaView runs this script in the test's own
# namespace, where plain names would overwrite the test's variables.
import numpy as _np
from vtkmodules.vtkCommonCore import vtkPoints as _vtkPoints, vtkFloatArray as _vtkFloatArray
from vtkmodules.vtkCommonDataModel import vtkCellArray as _vtkCellArray
np = _np
_fibers = %s
_pts = _vtkPoints(); _lines = _vtkCellArray()
_arc = _vtkFloatArray(); _arc.SetName('ArcLength')
_height = _vtkFloatArray(); _height.SetName('Height')
_index = _vtkFloatArray(); _index.SetName('FiberIndex')
for _k, _f in enumerate(_fibers):
    _f = _np.asarray(_f, dtype=float)
    _s = _np.concatenate([[0.0], _np.cumsum(_np.linalg.norm(_np.diff(_f, axis=0), axis=1))])
    _lines.InsertNextCell(len(_f))
    for _p, _a in zip(_f, _s):
        _lines.InsertCellPoint(_pts.InsertNextPoint(*_p))
        _arc.InsertNextValue(_a)
        _height.InsertNextValue(_p[2])
    _index.InsertNextValue(_k)
_out = self.GetPolyDataOutput()
_out.SetPoints(_pts); _out.SetLines(_lines)
_out.GetPointData().AddArray(_arc); _out.GetPointData().AddArray(_height)
_out.GetCellData().AddArray(_index)
"""


def polylines(fibers):
    """A ProgrammableSource producing the given polylines (list of (n, 3) arrays)."""
    text = "[" + ",".join("np.array(%r)" % np.round(np.asarray(f), 9).tolist()
                          for f in fibers) + "]"
    text = text.replace("nan", "float('nan')").replace("inf", "float('inf')")
    return simple.ProgrammableSource(OutputDataSetType="vtkPolyData", Script=_SCRIPT % text)


def helix_bundle(fibers=16, points=160, turns=1.5, radius=6.0, pitch=8.0, spread=1.2):
    """A bundle of helices winding around the z axis, fibers spread on a disc around the
    central helix: dense, curved, crossing in projection (the paper's use case)."""
    rng = np.random.default_rng(7)
    result = []
    t = np.linspace(0, 2 * np.pi * turns, points)
    for _ in range(fibers):
        r = radius + spread * (rng.random() - 0.5) * 2
        dz = spread * (rng.random() - 0.5) * 2
        phase = 0.3 * (rng.random() - 0.5)
        result.append(np.stack([r * np.cos(t + phase), r * np.sin(t + phase),
                                pitch * t / (2 * np.pi) + dz], axis=1))
    return result


def line(start, end, points):
    """A straight polyline of `points` points (points - 1 segments)."""
    return np.linspace(np.asarray(start, float), np.asarray(end, float), points)


def view(size=(400, 400), parallel=True):
    """A render view for measurements: black background, no orientation axes, no FXAA."""
    # The tests place the camera themselves: no automatic reset at the first render.
    simple._DisableFirstRenderCameraReset()
    v = simple.CreateView("RenderView")
    v.ViewSize = list(size)
    v.OrientationAxesVisibility = 0
    v.UseColorPaletteForBackground = 0
    v.Background = [0, 0, 0]
    v.CameraParallelProjection = 1 if parallel else 0
    v.UseFXAA = 0
    return v


def show_lines(source, v, **properties):
    """Shows `source` as illuminated lines with white material (so pixel values are the
    intensity of Eq. 2 times 255)."""
    d = simple.Show(source, v)
    d.SetRepresentationType(REPRESENTATION)
    d.ColorArrayName = ['POINTS', '']
    d.AmbientColor = [1, 1, 1]
    d.DiffuseColor = [1, 1, 1]
    d.SpecularColor = [1, 1, 1]
    for key, value in properties.items():
        setattr(d, key, value)
    return d


def camera(v, position, focal=(0, 0, 0), up=(0, 1, 0), parallel_scale=None):
    v.CameraPosition = list(position)
    v.CameraFocalPoint = list(focal)
    v.CameraViewUp = list(up)
    if parallel_scale is not None:
        v.CameraParallelScale = parallel_scale


def capture(v, name):
    """Renders `v`, saves it as <output-dir>/<name>.png and returns it as a float array
    (rows top to bottom, RGB in [0, 1])."""
    path = os.path.join(dtitest.args().output_dir, name + ".png")
    simple.Render(v)
    simple.SaveScreenshot(path, v, ImageResolution=list(v.ViewSize), TransparentBackground=0)
    return read_png(path)


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    nx, ny, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(ny, nx, -1)[:, :, :3]
    return pixels[::-1].astype(float) / 255.0


def world_to_pixel(v, x, y):
    """Pixel (column, row from the top) of world point (x, y, 0) in a parallel view looking
    down -z with up +y, centred at the focal point."""
    w, h = v.ViewSize
    scale = v.CameraParallelScale  # half the view height in world units
    fx, fy = v.CameraFocalPoint[0], v.CameraFocalPoint[1]
    col = (x - fx) / (2 * scale) * h + w / 2.0 - 0.5
    row = h / 2.0 - (y - fy) / (2 * scale) * h - 0.5
    return col, row


def compare_baseline(image, name, threshold=0.02):
    """Compares `image` with Testing/Data/Baseline/<name>.png: fails when the mean absolute
    difference exceeds `threshold` or more than 1% of the pixels differ by more than 0.25.
    A missing baseline fails too (the rendered image is in the output folder to look at)."""
    path = os.path.join(dtitest.args().baseline_dir, name + ".png")
    if not os.path.exists(path):
        raise AssertionError("no baseline %s (look at %s and copy it there)" % (
            path, os.path.join(dtitest.args().output_dir, name + ".png")))
    baseline = read_png(path)
    dtitest.check(baseline.shape == image.shape, "%s: size matches the baseline" % name)
    diff = np.abs(baseline - image).max(axis=2)
    mean = diff.mean()
    outliers = np.mean(diff > 0.25)
    dtitest.check(mean <= threshold and outliers <= 0.01,
                  "%s matches its baseline (mean difference %.4f <= %.3f, %.2f%% pixels off)"
                  % (name, mean, threshold, 100 * outliers))


def finish():
    """Deletes the views before exiting: a render window left to the interpreter's teardown
    can outlive its X display under Xvfb (GLXBadContext at exit)."""
    for v in list(simple.GetViews()):
        simple.Delete(v)
    dtitest.finish()
