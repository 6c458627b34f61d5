"""Helpers of the tractogram tests (TestTractogram*.py): reading and writing through the
plugin's DTI Tractogram Reader / Writer, the peers' command lines, and exact comparisons."""
import os
import shutil
import subprocess

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOLegacy import vtkPolyDataReader, vtkPolyDataWriter

import dtitest
from dtitest import check

simple = dtitest.load_plugin()
# MRtrix3's in-vivo multi-shell crop (oblique transform), kept in the repository.
MRTRIX_DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "mrtrix")


def temp_dir(name):
    root = os.path.join(os.path.abspath(dtitest.args().output_dir), name)
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    return root


def run(*command):
    """Runs a peer's command; fails the test with its output when it fails."""
    done = subprocess.run([str(c) for c in command], capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError("%s failed (%d): %s %s" % (command[0], done.returncode,
                                                        done.stdout, done.stderr))
    return done.stdout


def read(path, **properties):
    """(polydata, log) of a fresh DTI Tractogram Reader on `path`."""
    with dtitest.CapturedErrors() as log:
        reader = simple.DTITractogramReader(FileName=path, **properties)
        data = dtitest.fetch(reader)
    simple.Delete(reader)
    return data, log.text


def write(data, path, **properties):
    """Writes the polydata `data` with DTI Tractogram Writer (SaveData); returns the log."""
    source = simple.TrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    with dtitest.CapturedErrors() as log:
        simple.SaveData(path, proxy=source, **properties)
    simple.Delete(source)
    return log.text


def points(data):
    return vtk_to_numpy(data.GetPoints().GetData()) if data.GetPoints() else np.zeros((0, 3))


def offsets(data):
    """The N + 1 offsets of the lines of `data` (each line's points are consecutive)."""
    return vtk_to_numpy(data.GetLines().GetOffsetsArray()).astype(np.int64)


def connectivity(data):
    return vtk_to_numpy(data.GetLines().GetConnectivityArray()).astype(np.int64)


def same_bits(a, b):
    """True when the float32 arrays hold the same bits (same shape too)."""
    a, b = np.ascontiguousarray(a, np.float32), np.ascontiguousarray(b, np.float32)
    return a.shape == b.shape and np.array_equal(a.view(np.uint32), b.view(np.uint32))


def ulps(a, b):
    """The largest distance in float32 ulps between a and b (same shape)."""
    ia = np.ascontiguousarray(a, np.float32).view(np.int32).astype(np.int64)
    ib = np.ascontiguousarray(b, np.float32).view(np.int32).astype(np.int64)
    ia = np.where(ia < 0, -(ia & 0x7fffffff), ia)  # sign-magnitude to a monotone integer
    ib = np.where(ib < 0, -(ib & 0x7fffffff), ib)
    return int(np.max(np.abs(ia - ib))) if ia.size else 0


def polydata(streamlines, point_arrays=None, cell_arrays=None):
    """A vtkPolyData of float32 polylines (a list of (n, 3) arrays)."""
    pts = np.concatenate([np.asarray(s, np.float32).reshape(-1, 3) for s in streamlines])
    data = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(pts, deep=1))
    data.SetPoints(p)
    lines = vtkCellArray()
    first = 0
    for s in streamlines:
        n = len(s)
        lines.InsertNextCell(n)
        for i in range(first, first + n):
            lines.InsertCellPoint(i)
        first += n
    data.SetLines(lines)
    for name, values in (point_arrays or {}).items():
        a = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        a.SetName(name)
        data.GetPointData().AddArray(a)
    for name, values in (cell_arrays or {}).items():
        a = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        a.SetName(name)
        data.GetCellData().AddArray(a)
    return data


def write_vtk_binary(data, path):
    """Legacy binary VTK 4.2 (the layout tckconvert reads; VTK 9's 5.1 it cannot)."""
    w = vtkPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(data)
    w.SetFileVersion(42)
    w.SetFileTypeToBinary()
    w.Write()


def read_vtk(path):
    r = vtkPolyDataReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def split(pts, offs):
    return [pts[offs[i]:offs[i + 1]] for i in range(len(offs) - 1)]
