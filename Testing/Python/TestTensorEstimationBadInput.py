"""DTI Tensor Estimation on bad and stiff input: a clear error naming what is wrong (no
gradients, sizes that disagree, 5 directions, a non-image input, a missing mask array), and for
bad voxels (NaN, zero, negative signals, a b0 of 0) finite output with their FitStatus, never a
crash or NaN. Also what must hold on clean synthetic signals S = S0 exp(-b g^T D g) made here:
the tensor back to rounding, b0 written as b = 5, gradient norms of 2 (b scaled by |g|^2), the
mask array and the S0 mask."""
import numpy as np

import dtitest
from dtitest import CapturedErrors, check, check_close, point_array
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData

simple = dtitest.load_plugin()
DIMS = (4, 3, 2)
N = DIMS[0] * DIMS[1] * DIMS[2]
ROTATION = np.linalg.qr(np.array([[2.0, 1, 0], [0.5, 1, 1], [1, -1, 3]]))[0]
D = ROTATION @ np.diag([1.7e-3, 0.4e-3, 0.2e-3]) @ ROTATION.T  # mm^2/s, white-matter-like
# Twelve directions: the icosahedron's six axes, and six more from its faces.
phi = (1 + 5 ** 0.5) / 2
DIRS = np.array([[0, 1, phi], [0, -1, phi], [1, phi, 0], [-1, phi, 0], [phi, 0, 1], [-phi, 0, 1],
                 [1, 1, 1], [1, 1, -1], [1, -1, 1], [-1, 1, 1], [0, phi, 1 / phi],
                 [1 / phi, 0, phi]], dtype=float)
DIRS /= np.linalg.norm(DIRS, axis=1)[:, None]


def scheme(directions=DIRS, b=1000.0, b0=0.0):
    g = np.vstack([np.zeros(3), directions])
    bvals = np.concatenate([[b0], np.full(len(directions), b)])
    return bvals, g


def signals(bvals, g, s0=1000.0, d=D):
    adc = np.einsum("vi,ij,vj->v", g, d, g)
    return np.tile(s0 * np.exp(-bvals * adc), (N, 1))


def producer(values, bvals=None, g=None, extra=None):
    image = vtkImageData()
    image.SetDimensions(DIMS)
    array = numpy_to_vtk(np.ascontiguousarray(values, dtype=float), deep=1)
    array.SetName("DWI")
    image.GetPointData().SetScalars(array)
    for name, field in (("DWIBValues", bvals), ("DWIGradients", g)):
        if field is not None:
            a = numpy_to_vtk(np.ascontiguousarray(field, dtype=float), deep=1)
            a.SetName(name)
            image.GetFieldData().AddArray(a)
    for name, v in (extra or {}).items():
        a = numpy_to_vtk(np.ascontiguousarray(v, dtype=float), deep=1)
        a.SetName(name)
        image.GetPointData().AddArray(a)
    p = simple.TrivialProducer()
    p.GetClientSideObject().SetOutput(image)
    return p


def run(source, **properties):
    with CapturedErrors() as log:
        fit = simple.DTITensorEstimation(Input=source, **properties)
        out = dtitest.fetch(fit)
    simple.Delete(fit)
    return out, log.text


def failed(out, text, words, what):
    check("ERROR" in text and words in text, "%s: the error says '%s'" % (what, words))
    check(out.GetPointData().GetArray("Tensors") is None, "%s: no tensors" % what)


def finite(out):
    pd = out.GetPointData()
    return all(np.all(np.isfinite(vtk_to_numpy(pd.GetArray(i)))) for i in
               range(pd.GetNumberOfArrays()))


bvals, g = scheme()
clean = signals(bvals, g)

# Errors: what is wrong and what was expected.
out, text = run(producer(clean))
failed(out, text, "no gradient scheme", "no gradients")
out, text = run(producer(clean, bvals[:-1], g[:-1]))
failed(out, text, "for 13 volumes", "12 b-values for 13 volumes")
out, text = run(producer(clean, bvals, g[:, :2]))
failed(out, text, "expected 1 and 3", "2-component gradients")
b5, g5 = scheme(DIRS[:5])
out, text = run(producer(signals(b5, g5), b5, g5))
message = [line for line in text.splitlines() if "vtkDTITensorEstimation" in line and
           "direction" in line]
check("ERROR" in text and message and "6" in message[0] and
      out.GetPointData().GetArray("Tensors") is None,
      "5 directions: an error naming the 6 needed (%s)" % (message or ["none"])[0][-200:])
data = vtkPolyData()
data.SetPoints(vtkPoints())
p = simple.TrivialProducer()
p.GetClientSideObject().SetOutput(data)
with CapturedErrors() as log:
    fit = simple.DTITensorEstimation(Input=p)
    fit.UpdatePipeline()
check("Expected a vtkImageData input" in log.text, "a polydata input: a clear error")
out, text = run(producer(clean, bvals, g), MaskArray="NoSuchArray")
failed(out, text, "'NoSuchArray' is not a point array", "a missing mask array")
out, text = run(producer(clean, bvals, g), FitMethod=7)
failed(out, text, "expected 0 (OLS) to 4 (RESTORE)", "FitMethod 7")

# Clean signals: every method gives D back (world axes: the directions' own).
for method in ["OLS", "WLS", "Iterated WLS", "NLLS"]:
    out, text = run(producer(clean, bvals, g), FitMethod=method, ComputeMD=1)
    check("ERROR" not in text, "clean %s: no error" % method)
    t = dtitest.tensors33(point_array(out, "Tensors"))
    check_close("clean %s: D recovered (mm^2/s)" % method, t, D, 1e-12)
    check_close("clean %s: S0" % method, point_array(out, "S0"), 1000.0, 1e-8)
    check_close("clean %s: residual 0" % method, point_array(out, "Residual"), 0.0, 1e-10)
    check(np.all(point_array(out, "FitStatus") == 0), "clean %s: FitStatus 0" % method)
    check_close("clean %s: MD" % method, point_array(out, "MeanDiffusivity"),
                np.trace(D) / 3, 1e-15)
    check(out.GetPointData().GetTensors().GetName() == "Tensors", "Tensors are active")
    check(out.GetDimensions() == DIMS, "same geometry")

# b0 written as b = 5 (under the B0 Threshold of 10), and gradients of length 2 with b / 4.
b_five, _ = scheme(b0=5.0)
out, _ = run(producer(signals(bvals, g), b_five, g))
check_close("b0 written as 5: D", dtitest.tensors33(point_array(out, "Tensors")), D, 1e-12)
out, _ = run(producer(clean, bvals / 4, g * 2))
check_close("|g| = 2 with b / 4: b scaled by |g|^2, D", dtitest.tensors33(point_array(out,
            "Tensors")), D, 1e-12)

# Bad voxels: NaN, all zero, negative, a b0 of 0; outside the masks.
bad = clean.copy()
bad[0, 3] = np.nan
bad[1, :] = 0.0
bad[2, :] = -5.0
bad[3, 0] = 0.0
bad[4, 5] = -1.0
bad[5, 2] = 2000.0  # S > S0
bad[6, :] = np.inf
for method in ["OLS", "WLS", "Iterated WLS", "NLLS"]:
    out, text = run(producer(bad, bvals, g), FitMethod=method, ComputeMD=1)
    check(finite(out), "bad voxels %s: every output value finite" % method)
    status = point_array(out, "FitStatus")
    check(status[1] == 3 and status[2] == 3, "bad voxels %s: all-zero and negative voxels: "
          "FitStatus 3" % method)
    check(np.all(status <= 3), "bad voxels %s: FitStatus in 0..3 (%s)" % (method, status[:8]))
    check(np.all(status[8:] == 0), "bad voxels %s: the clean voxels fitted" % method)
    t = dtitest.tensors33(point_array(out, "Tensors"))
    check_close("bad voxels %s: clean voxels' D" % method, t[8:], D, 1e-12)
    check(np.all(t[status == 3] == 0), "bad voxels %s: failed voxels' tensors are 0" % method)
    warned = np.sum(status == 3) - 1  # voxel 1 is all 0: background, not warned about
    check("%d of 24 voxels have no usable signal" % warned in text, "bad voxels %s: a warning "
          "counts the %d failed voxels that are not all 0" % (method, warned))

mask = np.ones(N)
mask[:5] = 0
out, _ = run(producer(clean, bvals, g, {"Brain": mask}), MaskArray="Brain")
status = point_array(out, "FitStatus")
check(np.all(status[:5] == 2) and np.all(status[5:] == 0), "mask array: outside FitStatus 2")
check(np.all(point_array(out, "Tensors")[:5] == 0), "mask array: outside tensors 0")
dim = clean.copy()
dim[:7] *= 0.01  # S0 = 10 there
out, _ = run(producer(dim, bvals, g), S0MaskThreshold=50)
status = point_array(out, "FitStatus")
check(np.all(status[:7] == 2) and np.all(status[7:] == 0), "S0 mask: S0 <= 50 masked")
# Progress in blocks and abort on a 200 000-voxel image; the threads do not change a bit.
from vtkmodules.vtkCommonCore import vtkSMPTools
big = vtkImageData()
big.SetDimensions(100, 100, 20)
rng = np.random.default_rng(17)
noisy = np.tile(clean[0], (200000, 1)) * rng.uniform(0.9, 1.1, (200000, len(bvals)))
array = numpy_to_vtk(np.ascontiguousarray(noisy, dtype=np.float32), deep=1)
array.SetName("DWI")
big.GetPointData().SetScalars(array)
for name, field in (("DWIBValues", bvals), ("DWIGradients", g)):
    a = numpy_to_vtk(np.ascontiguousarray(field, dtype=float), deep=1)
    a.SetName(name)
    big.GetFieldData().AddArray(a)
source = simple.TrivialProducer()
source.GetClientSideObject().SetOutput(big)
fit = simple.DTITensorEstimation(Input=source, FitMethod="NLLS")
algorithm = fit.GetClientSideObject()
progress = []
watch = algorithm.AddObserver("ProgressEvent", lambda o, e: progress.append(o.GetProgress()))
fit.UpdatePipeline()
algorithm.RemoveObserver(watch)  # the first run's progress only
results = {}
for threads in (1, 2):
    vtkSMPTools.Initialize(threads)
    fit.FitMethod = "OLS"
    fit.UpdatePipeline()
    fit.FitMethod = "NLLS"
    fit.UpdatePipeline()
    results[threads] = vtk_to_numpy(algorithm.GetOutput().GetPointData().GetArray("Tensors")).copy()
vtkSMPTools.Initialize(0)
check(len(progress) >= 10 and progress == sorted(progress) and progress[-1] == 1.0,
      "progress in %d increasing steps up to 1" % len(progress))
check(np.array_equal(results[1], results[2]), "NLLS tensors on 1 and 2 threads: the same bits")
tag = algorithm.AddObserver("ProgressEvent", lambda o, e: o.AbortExecuteOn())
fit.FitMethod = "WLS"
with CapturedErrors() as log:
    fit.UpdatePipeline()
aborted = algorithm.GetOutput()
check(aborted.GetNumberOfPoints() == 0 and "ERROR" not in log.text,
      "aborted: an empty output, no error")
algorithm.RemoveObserver(tag)
algorithm.AbortExecuteOff()
fit.FitMethod = "OLS"
fit.UpdatePipeline()
check(algorithm.GetOutput().GetNumberOfPoints() == 200000, "the next run: all 200000 voxels")
dtitest.finish()
