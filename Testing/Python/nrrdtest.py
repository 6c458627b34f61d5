"""Helpers of the NRRD reader tests (TestNrrdReader*.py): Teem's tools, Teem's own numbers, and
the reader's output as numpy arrays with world coordinates that honour the direction matrix."""
import os
import re
import shutil
import subprocess
import tempfile

import numpy as np

import dtitest
from dtitest import CapturedErrors
from vtkmodules.util.numpy_support import vtk_to_numpy

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data")
HELIX = os.path.join(DATA, "nrrd", "helix-DTI.nhdr")
UKF = os.path.join(DATA, "nrrd", "single_tensor.nhdr")


def tool(name):
    """Path of a command-line tool the tests need (Debian: teem-apps, mrtrix3)."""
    path = shutil.which(name)
    if path is None:
        raise AssertionError("%s not found: install Debian's teem-apps / mrtrix3" % name)
    return path


def run(*command, cwd=None):
    result = subprocess.run([str(c) for c in command], cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError("%s failed: %s" % (" ".join(map(str, command)), result.stderr))
    return result.stdout


def unu(*arguments, cwd=None):
    return run(tool("teem-unu"), *arguments, cwd=cwd)


def temp_dir(name):
    """A fresh folder under the test output folder."""
    root = os.path.join(os.path.abspath(dtitest.args().output_dir), name)
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    return root


def teem_values(path):
    """Teem's own numbers: the samples of `path` as Teem reads them (unu save -e ascii), in file
    order (axis 0 fastest), shape = sizes reversed."""
    out = tempfile.NamedTemporaryFile(suffix=".nrrd", delete=False).name
    try:
        unu("save", "-i", path, "-f", "nrrd", "-e", "ascii", "-o", out)
        text = open(out).read()
    finally:
        os.unlink(out)
    header, body = text.split("\n\n", 1)
    sizes = [int(s) for s in re.search(r"^sizes: (.*)$", header, re.M).group(1).split()]
    values = np.array(body.split(), dtype=float)
    return values.reshape(sizes[::-1])


def header_fields(path):
    """The header of a NRRD file as a dict of field -> text (the test's own small parse)."""
    fields = {}
    with open(path, "rb") as f:
        for raw in f:
            line = raw.decode("latin-1").rstrip("\r\n")
            if not line:
                break
            if line.startswith("#") or ":" not in line or ":=" in line:
                continue
            key, value = line.split(":", 1)
            fields[key.strip()] = value.strip()
    return fields


def vectors(text):
    """'(1,2,3) none (4,5,6)' -> [array, None, array]."""
    result = []
    for token in re.findall(r"\([^)]*\)|none", text):
        result.append(None if token == "none" else np.array(token[1:-1].split(","), dtype=float))
    return result


def read(path, **properties):
    """Runs the DTI NRRD reader; returns (image, errors text)."""
    simple = dtitest.load_plugin() if not hasattr(read, "simple") else read.simple
    read.simple = simple
    with CapturedErrors() as log:
        reader = simple.DTINrrdReader(FileName=path, **properties)
        image = dtitest.fetch(reader)
    simple.Delete(reader)
    return image, log.text


def array(image, name):
    return dtitest.point_array(image, name).astype(float)


def world_points(image):
    """World coordinates of every point, VTK order, through origin, spacing and the direction
    matrix: x = origin + D diag(spacing) ijk."""
    nx, ny, nz = image.GetDimensions()
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    ijk = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(float)
    m = image.GetDirectionMatrix()
    d = np.array([[m.GetElement(r, c) for c in range(3)] for r in range(3)])
    return np.array(image.GetOrigin()) + (ijk * np.array(image.GetSpacing())) @ d.T


def field(image, name):
    a = image.GetFieldData().GetAbstractArray(name)
    if a is None:
        raise AssertionError("no field data array %r" % name)
    if hasattr(a, "GetNumberOfComponents") and a.IsNumeric():
        return vtk_to_numpy(a).astype(float)
    return [a.GetValue(i) for i in range(a.GetNumberOfValues())]


def tensors_from_nrrd6(values):
    """(n, 6) NRRD-ordered xx xy xz yy yz zz -> (n, 3, 3)."""
    xx, xy, xz, yy, yz, zz = values.T
    return np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], axis=1).reshape(-1, 3, 3)


def e1(tensors):
    w, v = np.linalg.eigh(tensors)
    return v[:, :, -1]
