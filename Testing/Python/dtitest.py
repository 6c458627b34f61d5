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


def point_array(data, name):
    """A point array of `data` as a numpy array; fails the test when absent."""
    array = data.GetPointData().GetArray(name)
    if array is None:
        names = [data.GetPointData().GetArrayName(i)
                 for i in range(data.GetPointData().GetNumberOfArrays())]
        raise AssertionError("no point array %r (have %s)" % (name, names))
    return vtk_to_numpy(array)


def point_coordinates(image):
    """World coordinates of the points of a vtkImageData, shape (n, 3), VTK point order."""
    nx, ny, nz = image.GetDimensions()
    ox, oy, oz = image.GetOrigin()
    sx, sy, sz = image.GetSpacing()
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    return np.stack([ox + sx * i.ravel(), oy + sy * j.ravel(), oz + sz * k.ravel()], axis=1)


def check_close(name, actual, expected, tolerance):
    """Asserts max |actual - expected| <= tolerance and says by how much it failed."""
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    error = np.max(np.abs(actual - expected)) if actual.size else 0.0
    if not np.all(np.isfinite(actual)):
        raise AssertionError("%s: non-finite values" % name)
    if error > tolerance:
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
