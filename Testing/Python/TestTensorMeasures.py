"""DTI Tensor Measures: defaults, every array against an independent numpy computation, 6- and
9-component input, point and cell tensors, and identical output for 1 and 2 threads. Also the
SMP backend that the plugin selects when it loads (vtkDTIParallel.h)."""
import os
import subprocess

import numpy as np

import dtitest
from dtitest import check, check_close, point_array
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData

simple = dtitest.load_plugin()

ALL = dict(ComputeEigenvalues=1, ComputeE1=1, ComputeE2=1, ComputeE3=1, ComputeFA=1,
           ComputeRA=1, ComputeCl=1, ComputeCp=1, ComputeCs=1,
           ComputeNormalizedEigenvalues=1, ComputeMeanDiffusivity=1,
           ComputeDirectionColor=1, ComputeTensorStatus=1)
NAMES = ["Eigenvalues", "E1", "E2", "E3", "FA", "RA", "Cl", "Cp", "Cs",
         "NormalizedEigenvalues", "MeanDiffusivity", "DirectionColor", "TensorStatus"]

phantom = simple.DTIPhantom(Pattern=7, Dimensions=[24, 20, 12], NoiseLevel=0.5, NoiseSeed=3)

# The plugin chose threads once, when it loaded, unless the user chose a backend; a run leaves
# the backend as it is.
chosen = os.environ.get("VTK_SMP_BACKEND_IN_USE")
backend = vtkSMPTools.GetBackend()
check(backend == (chosen or "STDThread"),
      "backend after loading the plugin: %s (VTK_SMP_BACKEND_IN_USE=%s)" % (backend, chosen))
dtitest.fetch(simple.DTITensorMeasures(Input=phantom))
check(vtkSMPTools.GetBackend() == backend, "the SMP backend is still %s after a run" % backend)
# The user's choice wins: with VTK_SMP_BACKEND_IN_USE=Sequential the plugin leaves it alone.
probe = ("from paraview import simple\n"
         "from vtkmodules.vtkCommonCore import vtkSMPTools\n"
         "simple.LoadPlugin(%r, remote=False, ns=vars(simple))\n"
         "print('BACKEND', vtkSMPTools.GetBackend())\n" % dtitest.args().plugin)
env = dict(os.environ, VTK_SMP_BACKEND_IN_USE="Sequential")
done = subprocess.run(["/usr/bin/pvpython", "--dr", "-c", probe], env=env, capture_output=True,
                      text=True, timeout=300)
check("BACKEND Sequential" in done.stdout,
      "VTK_SMP_BACKEND_IN_USE=Sequential is kept: %s" % done.stdout.strip()[-80:])

# Defaults: only FA is added; nothing else is computed or allocated.
default = dtitest.fetch(simple.DTITensorMeasures(Input=phantom))
pd = default.GetPointData()
added = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
check(added == ["FA", "Tensors"], "defaults add only FA (arrays: %s)" % added)

# Every array, against numpy's eigh on the same tensors.
data = dtitest.fetch(simple.DTITensorMeasures(Input=phantom, **ALL))
D = point_array(data, "Tensors").reshape(-1, 3, 3)
w, V = np.linalg.eigh(D)
lam = w[:, ::-1]
check_close("Eigenvalues = numpy eigh (mm^2/s)", point_array(data, "Eigenvalues"), lam, 1e-15)
for k, name in enumerate(["E1", "E2", "E3"]):
    e = point_array(data, name)
    check_close(name + " unit length", np.linalg.norm(e, axis=1), 1, 1e-12)
    gap = np.minimum(*(np.abs(lam[:, k] - lam[:, j]) for j in range(3) if j != k)) / lam[:, 0]
    ok = gap > 1e-3
    check_close(name + " parallel to numpy's (gap > 1e-3)",
                np.abs(np.sum(e * V[:, :, 2 - k], axis=1))[ok], 1, 1e-8)
E1, E2, E3 = (point_array(data, n) for n in ("E1", "E2", "E3"))
check_close("frame right-handed: e1 x e2 = e3", np.cross(E1, E2), E3, 1e-12)

lc = np.maximum(lam, 0)
tr = lc.sum(axis=1)
mu1 = tr / 3
mu2 = ((lc[:, 0] - lc[:, 1]) ** 2 + (lc[:, 1] - lc[:, 2]) ** 2 + (lc[:, 0] - lc[:, 2]) ** 2) / 9
j4 = (lc ** 2).sum(axis=1)
check_close("FA (Table 1)", point_array(data, "FA"), 3 / np.sqrt(2) * np.sqrt(mu2 / j4), 1e-9)
check_close("RA (Table 1)", point_array(data, "RA"), np.sqrt(mu2) / (np.sqrt(2) * mu1), 1e-9)
check_close("cl (Table 1)", point_array(data, "Cl"), (lc[:, 0] - lc[:, 1]) / tr, 1e-9)
check_close("cp (Table 1)", point_array(data, "Cp"), 2 * (lc[:, 1] - lc[:, 2]) / tr, 1e-9)
check_close("cs (Table 1)", point_array(data, "Cs"), 3 * lc[:, 2] / tr, 1e-9)
check_close("normalized eigenvalues (Eq. 1)", point_array(data, "NormalizedEigenvalues"),
            lc / tr[:, None], 1e-9)
check_close("mean diffusivity", point_array(data, "MeanDiffusivity"),
            np.trace(D, axis1=1, axis2=2) / 3, 1e-17)
fa = point_array(data, "FA")
dec = point_array(data, "DirectionColor")
check(dec.dtype == np.uint8 and dec.shape[1] == 3, "DirectionColor is unsigned char RGB")
check_close("DirectionColor = 255 FA |e1|", dec, np.rint(255 * fa[:, None] * np.abs(E1)), 1.0)
status = point_array(data, "TensorStatus")
check_close("TensorStatus 1 exactly where an eigenvalue < 0", status, (lam[:, 2] < 0) * 1, 0)
check(np.any(status == 1), "the noisy phantom has non-positive tensors (%d)" % np.sum(status == 1))

# Thread count: byte-identical output with 1 and 2 threads.
# Debian's ParaView defaults to the Sequential backend: ask for STDThread explicitly so that
# "2 threads" really means two.
check(vtkSMPTools.SetBackend("STDThread"), "the STDThread backend is available")
outputs = []
for threads in (1, 2):
    vtkSMPTools.Initialize(threads)
    check(vtkSMPTools.GetEstimatedNumberOfThreads() == threads, "%d thread(s) in use" % threads)
    m = simple.DTITensorMeasures(Input=phantom, **ALL)
    d = dtitest.fetch(m)
    outputs.append([vtk_to_numpy(d.GetPointData().GetArray(n)).copy() for n in NAMES])
    simple.Delete(m)
vtkSMPTools.Initialize(0)
check(all(np.array_equal(a, b) for a, b in zip(*outputs)), "1 and 2 threads: identical bytes")


def image_with(array_name, values, cells=False):
    image = vtkImageData()
    image.SetDimensions(3, 3, 2) if not cells else image.SetDimensions(4, 4, 3)
    array = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
    array.SetName(array_name)
    attributes = image.GetCellData() if cells else image.GetPointData()
    attributes.AddArray(array)
    producer = simple.TrivialProducer()
    producer.GetClientSideObject().SetOutput(image)
    return producer


# 6-component input (XX, YY, ZZ, XY, YZ, XZ) gives the same result as the 9-component one.
nine = D[:18].reshape(18, 9)
six = np.stack([D[:18, 0, 0], D[:18, 1, 1], D[:18, 2, 2], D[:18, 0, 1], D[:18, 1, 2],
                D[:18, 0, 2]], axis=1)
r9 = dtitest.fetch(simple.DTITensorMeasures(Input=image_with("T9", nine), Tensors=["POINTS", "T9"], **ALL))
r6 = dtitest.fetch(simple.DTITensorMeasures(Input=image_with("T6", six), Tensors=["POINTS", "T6"], **ALL))
for name in NAMES:
    check_close("6 vs 9 components: " + name, point_array(r6, name), point_array(r9, name), 1e-15)

# Cell tensors give cell arrays.
cells = dtitest.fetch(simple.DTITensorMeasures(Input=image_with("CT", nine, cells=True),
                                               Tensors=["CELLS", "CT"], ComputeCl=1))
check(cells.GetCellData().GetArray("Cl") is not None and cells.GetPointData().GetArray("Cl") is None,
      "cell tensors give cell arrays")
check_close("cell Cl = point Cl", vtk_to_numpy(cells.GetCellData().GetArray("Cl")),
            point_array(r9, "Cl"), 1e-15)

dtitest.finish()
