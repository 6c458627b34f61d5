"""Bad input gets a clear error and no output, never a crash, a hang or NaN: missing and wrong
tensor arrays, NaN/Inf/zero/negative-definite tensors, absurd phantom parameters."""
import numpy as np

import dtitest
from dtitest import CapturedErrors, check, check_close, point_array
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkImageData

simple = dtitest.load_plugin()


def producer_of(name, values):
    image = vtkImageData()
    image.SetDimensions(len(values), 1, 1)
    array = numpy_to_vtk(np.ascontiguousarray(values, dtype=float), deep=1)
    array.SetName(name)
    image.GetPointData().AddArray(array)
    producer = simple.TrivialProducer()
    producer.GetClientSideObject().SetOutput(image)
    return producer


# No tensor array at all.
with CapturedErrors() as log:
    wavelet = simple.Wavelet()
    out = dtitest.fetch(simple.DTITensorMeasures(Input=wavelet))
check("no tensor array" in log.text, "no tensors: error says so")
check(out.GetPointData().GetArray("FA") is None, "no tensors: no FA array")

# A 3-component array chosen as tensors.
with CapturedErrors() as log:
    p = producer_of("Vectors", np.ones((4, 3)))
    out = dtitest.fetch(simple.DTITensorMeasures(Input=p, Tensors=["POINTS", "Vectors"]))
check("3 components: expected 9" in log.text, "3 components: error names the count")
check(out.GetPointData().GetArray("FA") is None, "3 components: no FA array")

# NaN, Inf, zero, negative-definite, isotropic, valid tensors side by side.
good = np.diag([1.7e-3, 0.3e-3, 0.3e-3]).ravel()
rows = np.array([
    np.where(np.arange(9) == 4, np.nan, good),
    np.where(np.arange(9) == 1, np.inf, good),
    np.where(np.arange(9) == 8, -np.inf, good),
    np.zeros(9),
    -good,
    np.eye(3).ravel() * 1e-3,
    good,
    np.diag([2e-3, 1e-3, -0.5e-3]).ravel(),
])
with CapturedErrors() as log:
    p = producer_of("T", rows)
    out = dtitest.fetch(simple.DTITensorMeasures(
        Input=p, Tensors=["POINTS", "T"], ComputeEigenvalues=1, ComputeE1=1, ComputeE2=1,
        ComputeE3=1, ComputeFA=1, ComputeRA=1, ComputeCl=1, ComputeCp=1, ComputeCs=1,
        ComputeNormalizedEigenvalues=1, ComputeMeanDiffusivity=1, ComputeDirectionColor=1,
        ComputeTensorStatus=1))
check("3 of 8 tensors" in log.text and "NaN or Inf" in log.text, "non-finite tensors counted")
check("2 of 8 tensors" in log.text and "negative eigenvalues" in log.text,
      "negative eigenvalues counted")
pd = out.GetPointData()
for i in range(pd.GetNumberOfArrays()):
    values = point_array(out, pd.GetArrayName(i)).astype(float)
    if pd.GetArrayName(i) != "T":
        check(np.all(np.isfinite(values)), "no NaN or Inf in %s" % pd.GetArrayName(i))
check_close("status", point_array(out, "TensorStatus"), [3, 3, 3, 2, 1, 0, 0, 1], 0)
fa = point_array(out, "FA")
check_close("FA of non-finite, zero, negative-definite, isotropic = 0", fa[:6], 0, 1e-12)
l = np.array([1.7, 0.3, 0.3])
check_close("FA of diag(1.7, 0.3, 0.3) e-3", fa[6],
            np.sqrt(1.5 * np.sum((l - l.mean()) ** 2) / np.sum(l ** 2)), 1e-12)
for name in ("FA", "RA", "Cl", "Cp", "Cs", "NormalizedEigenvalues"):
    v = point_array(out, name)
    check(np.all((v >= 0) & (v <= 1)), name + " within [0, 1] for every input")
check_close("cl + cp + cs = 1 for every input",
            point_array(out, "Cl") + point_array(out, "Cp") + point_array(out, "Cs"), 1, 1e-12)
check_close("E1 of non-finite tensors is 0", point_array(out, "E1")[:3], 0, 0)

# An empty input is not an error: an empty output.
with CapturedErrors() as log:
    empty = producer_of("T", np.zeros((0, 9)))
    out = dtitest.fetch(simple.DTITensorMeasures(Input=empty, Tensors=["POINTS", "T"]))
check(out.GetNumberOfPoints() == 0 and "ERROR" not in log.text, "empty input, empty output")

# Absurd phantom parameters: an error that names the property, and an empty image.
absurd = [
    dict(Dimensions=[0, 10, 10]),
    dict(Dimensions=[100000, 100000, 100000]),
    dict(Spacing=[1, -1, 1]),
    dict(Spacing=[1, float("nan"), 1]),
    dict(BundleEigenvalues=[1e-3, 2e-3, 0]),
    dict(BundleEigenvalues=[1e-3, 0, -1e-4]),
    dict(BundleDirection=[0, 0, 0]),
    dict(MeanDiffusivity=-1),
    dict(MinimumLinearity=1.0),
    dict(HelixPitch=0),
    dict(NoiseLevel=float("inf")),
    dict(Pattern=42),
]
for properties in absurd:
    (name, value), = properties.items()
    with CapturedErrors() as log:
        source = simple.DTIPhantom(**properties)
        out = dtitest.fetch(source)
    check(name in log.text and out.GetNumberOfPoints() == 0,
          "%s = %s: error names it, empty output" % (name, value))
    simple.Delete(source)

dtitest.finish()
