"""Shared helpers of the plugin's pvpython tests.

Every test script is run by ctest as
    pvpython --dr TestX.py --plugin <DTIFibers.so> --baseline-dir <dir> --output-dir <dir>
and exits non-zero on the first failed check (an AssertionError or any exception).
"""
import argparse
import os
import sys

import numpy as np

from paraview import servermanager
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow

_args = None


def args():
    """The command line of the test (parsed once)."""
    global _args
    if _args is None:
        parser = argparse.ArgumentParser()
        parser.add_argument("--plugin", required=True)
        parser.add_argument("--baseline-dir", default="")
        parser.add_argument("--output-dir", default=".")
        _args, _ = parser.parse_known_args()
    return _args


def load_plugin():
    """Loads the DTIFibers plugin given on the command line into paraview.simple."""
    path = args().plugin
    if not os.path.exists(path):
        raise AssertionError("plugin not found: %s" % path)
    simple.LoadPlugin(path, remote=False, ns=vars(simple))
    return simple


def fetch(proxy):
    """The proxy's output data object (builtin session: the real object, no copy over a wire)."""
    proxy.UpdatePipeline()
    return servermanager.Fetch(proxy)


def seed_source(points):
    """A source proxy of the world points (n, 3) as a vtkPolyData, for a filter's SeedSource."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData

    data = vtkPolyData()
    p = vtkPoints()
    p.SetDataTypeToDouble()
    p.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=float), deep=1))
    data.SetPoints(p)
    source = simple.PVTrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    return source


def point_array(data, name):
    """A point array of `data` as a numpy array; fails the test when absent."""
    array = data.GetPointData().GetArray(name)
    if array is None:
        names = [data.GetPointData().GetArrayName(i)
                 for i in range(data.GetPointData().GetNumberOfArrays())]
        raise AssertionError("no point array %r (have %s)" % (name, names))
    return vtk_to_numpy(array)


def tensors33(values):
    """(n, 3, 3) matrices from a tensor array of 9 (row-major) or 6 (XX YY ZZ XY YZ XZ, VTK's
    symmetric order, as DTI Fiber Tracking writes them) components."""
    values = np.asarray(values, dtype=float)
    if values.shape[1] == 9:
        return values.reshape(-1, 3, 3)
    xx, yy, zz, xy, yz, xz = values.T
    return np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], axis=1).reshape(-1, 3, 3)


def point_coordinates(image):
    """World coordinates of the points of a vtkImageData, shape (n, 3), VTK point order."""
    nx, ny, nz = image.GetDimensions()
    ox, oy, oz = image.GetOrigin()
    sx, sy, sz = image.GetSpacing()
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    return np.stack([ox + sx * i.ravel(), oy + sy * j.ravel(), oz + sz * k.ravel()], axis=1)


def check_close(name, actual, expected, tolerance):
    """Asserts max |actual - expected| <= tolerance and says by how much it failed. Fails on an
    empty `actual` (nothing compared is not a pass) and where `expected` does not broadcast to
    `actual` value for value (a scalar, or a row for every row, is fine; more or fewer values
    than `actual` is not)."""
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    if actual.size == 0:
        raise AssertionError("%s: nothing to compare (empty array)" % name)
    try:
        same = np.broadcast(actual, expected).size == actual.size
    except ValueError:
        same = False
    if not same:
        raise AssertionError("%s: shape %s, expected %s" % (name, actual.shape, expected.shape))
    if not np.all(np.isfinite(actual)):
        raise AssertionError("%s: non-finite values" % name)
    error = np.max(np.abs(actual - expected))
    if not error <= tolerance:
        raise AssertionError("%s: max error %.3g exceeds %.3g" % (name, error, tolerance))
    print("ok  %-50s max error %.2e (tolerance %.1e)" % (name, error, tolerance))


def check(condition, message):
    if not condition:
        raise AssertionError(message)
    print("ok  " + message)


class CapturedErrors:
    """Collects what VTK prints to its output window (errors, warnings) while active."""

    def __enter__(self):
        self._window = vtkStringOutputWindow()
        self._previous = vtkOutputWindow.GetInstance()
        vtkOutputWindow.SetInstance(self._window)
        return self

    def __exit__(self, *exc):
        vtkOutputWindow.SetInstance(self._previous)
        return False

    @property
    def text(self):
        return self._window.GetOutput()


def finish():
    print("PASSED")
    sys.exit(0)


def property_values(proxy):
    """{property name: value} of every property of a proxy that holds plain values (numbers,
    strings, enumerations, their lists); proxy-valued properties are left out."""
    values = {}
    for name in proxy.ListProperties():
        data = proxy.GetProperty(name).GetData()
        if isinstance(data, (list, tuple)):
            if all(isinstance(v, (int, float, str)) for v in data):
                values[name] = list(data)
        elif isinstance(data, (int, float, str)) or data is None:
            values[name] = data
    return values


def check_state_round_trip(named_proxies, path):
    """Saves a .pvsm state, resets the session, loads the state back and asserts that every
    plain property of every registered proxy (by its pipeline name) has its value again."""
    before = {name: property_values(proxy) for name, proxy in named_proxies.items()}
    simple.SaveState(path)
    simple.ResetSession()
    load_plugin()
    simple.LoadState(path)
    for name, values in before.items():
        proxy = simple.FindSource(name)
        if proxy is None:
            raise AssertionError("state round trip: %s is missing after LoadState" % name)
        after = property_values(proxy)
        for prop, value in values.items():
            if after.get(prop) != value:
                raise AssertionError("state round trip: %s.%s was %r, is %r"
                                     % (name, prop, value, after.get(prop)))
        print("ok  state round trip restores %d properties of %s" % (len(values), name))
