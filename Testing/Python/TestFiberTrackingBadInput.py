"""DTI Fiber Tracking on bad input: a clear error and an empty output, never a crash, a hang or
NaN. Missing / wrong tensor and mask arrays, NaN, Inf, negative-definite and zero tensors,
absurd parameters, zero seeds, seeds outside, a mask, an empty image."""
import numpy as np

import dtitest
from dtitest import CapturedErrors, check, point_array
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData

simple = dtitest.load_plugin()


def image_producer(dims, tensors, extra=None):
    image = vtkImageData()
    image.SetDimensions(dims)
    array = numpy_to_vtk(np.ascontiguousarray(tensors, dtype=float), deep=1)
    array.SetName("T")
    if array.GetNumberOfComponents() in (6, 9):
        image.GetPointData().SetTensors(array)
    else:
        image.GetPointData().AddArray(array)
    for name, values in (extra or {}).items():
        a = numpy_to_vtk(np.ascontiguousarray(values, dtype=float), deep=1)
        a.SetName(name)
        image.GetPointData().AddArray(a)
    producer = simple.TrivialProducer()
    producer.GetClientSideObject().SetOutput(image)
    return producer


def points_producer(points):
    p = vtkPoints()
    for x in points:
        p.InsertNextPoint(*x)
    data = vtkPolyData()
    data.SetPoints(p)
    producer = simple.TrivialProducer()
    producer.GetClientSideObject().SetOutput(data)
    return producer


def all_finite(data):
    ok = data.GetNumberOfPoints() == 0 or np.all(np.isfinite(vtk_to_numpy(data.GetPoints().GetData())))
    pd = data.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        ok = ok and np.all(np.isfinite(vtk_to_numpy(pd.GetArray(i))))
    return ok


# No tensor array / a 3-component array.
with CapturedErrors() as log:
    out = dtitest.fetch(simple.DTIFiberTracking(Input=simple.Wavelet()))
check("no tensor array" in log.text and out.GetNumberOfCells() == 0, "no tensors: error, no fibers")
with CapturedErrors() as log:
    p = image_producer([4, 1, 1], np.ones((4, 3)))
    out = dtitest.fetch(simple.DTIFiberTracking(Input=p, Tensors=["POINTS", "T"]))
check("3 components: expected 9" in log.text and out.GetNumberOfCells() == 0,
      "3 components: error names the count")

# Absurd parameters: the error names the property, the output is empty.
phantom = simple.DTIPhantom(Pattern="Circles", Dimensions=[24, 24, 4])
absurd = [dict(StepSize=0), dict(StepSize=-1), dict(StepSize=float("nan")),
          dict(MinimumStepSize=2, MaximumStepSize=1), dict(Tolerance=0),
          dict(StoppingThreshold=2), dict(StoppingThreshold=float("nan")), dict(MaximumAngle=0),
          dict(MaximumAngle=120), dict(MaximumLength=0), dict(MaximumLength=float("inf")),
          dict(MinimumLength=-1), dict(MaximumNumberOfSteps=0), dict(SeedsPerVoxel=0),
          dict(SeedingMode=1, SeedSliceIndex=1000), dict(NegativeEigenvalueTolerance=-1)]
for properties in absurd:
    with CapturedErrors() as log:
        f = simple.DTIFiberTracking(Input=phantom)
        for k, v in properties.items():
            f.GetProperty(k).SetData(v)
        out = dtitest.fetch(f)
    name = list(properties)[-1] if "SeedSliceIndex" not in properties else "SeedSliceIndex"
    name = "MinimumStepSize" if "MinimumStepSize" in properties else name
    check(name in log.text and out.GetNumberOfCells() == 0,
          "%s: error names it, no fibers" % properties)
    simple.Delete(f)

# NaN, Inf, negative-definite and zero tensors in the path of a straight field along x.
n = 20
good = np.diag([1.7e-3, 0.3e-3, 0.3e-3]).ravel()
field = np.tile(good, (n * 3 * 3, 1))
index = lambda i, j, k: i + n * (j + 3 * k)
field[index(14, 1, 1)] = np.nan
field[index(5, 1, 1)] = -good
field[index(17, 0, 0)] = np.inf
with CapturedErrors() as log:
    p = image_producer([n, 3, 3], field)
    seeds = points_producer([[10, 1, 1], [10, 0.5, 0.5], [100, 0, 0], [-1, 1, 1]])
    f = simple.DTIFiberTracking(Input=p, SeedSource=seeds, ComputeE1=1, ComputeCl=1,
                                ComputeEigenvalues=1)
    out = dtitest.fetch(f)
check("2 of 180 tensors" in log.text and "NaN or Inf" in log.text,
      "non-finite tensors counted in a warning")
check(out.GetNumberOfCells() == 2, "two seeds inside, two outside: 2 fibers")
reasons = vtk_to_numpy(out.GetCellData().GetArray("TerminationReason"))
check(np.all(reasons[:, 1] == 7), "forward ends: InvalidTensor (7) before the NaN cells")
# The negative-definite voxel (5, 1, 1) is judged on the interpolated tensor: on the line
# y = z = 1 that is (2 x - 11) good, valid down to its zero at x = 5.5 (FA 0 there:
# LowAnisotropy), invalid below; at y = z = 0.5 it has a quarter of the weight against three
# good voxels, the tensor stays positive and the fiber goes on to the volume's end.
check(reasons[0, 0] in (1, 7), "through the negative voxel: InvalidTensor or LowAnisotropy")
check(reasons[1, 0] == 5, "beside it (a quarter of the weight): LeftVolume")
check(all_finite(out), "no NaN or Inf in the output")
offsets = vtk_to_numpy(out.GetLines().GetOffsetsArray())
x = vtk_to_numpy(out.GetPoints().GetData())[:, 0]
first = x[offsets[0]:offsets[1]]
check(first.min() > 5.5 - 1e-6 and x.max() < 13.0 + 1e-6,
      "fibers stop where the interpolated tensor turns invalid (%.3f .. %.3f)"
      % (first.min(), x.max()))
rejected = vtk_to_numpy(out.GetFieldData().GetArray("RejectedSeeds")).ravel()
check(rejected[5] == 2, "seeds outside rejected as LeftVolume")

# Zero tensors: with a threshold, LowAnisotropy; no NaN.
zero = np.tile(good, (n * 3 * 3, 1))
for k in range(3):
    for j in range(3):
        for i in range(15, n):
            zero[index(i, j, k)] = 0
with CapturedErrors() as log:
    out = dtitest.fetch(simple.DTIFiberTracking(Input=image_producer([n, 3, 3], zero),
                                                SeedSource=points_producer([[8, 1, 1]])))
check(out.GetNumberOfCells() == 1 and all_finite(out) and "ERROR" not in log.text,
      "zero background: one fiber, no error")
check(vtk_to_numpy(out.GetCellData().GetArray("TerminationReason"))[0][1] == 1,
      "zero background: LowAnisotropy")

# A mask: fibers stop on leaving it (LeftMask), seeds outside it are rejected.
mask = np.zeros(n * 9)
for k in range(3):
    for j in range(3):
        for i in range(0, 13):
            mask[index(i, j, k)] = 1
with CapturedErrors() as log:
    f = simple.DTIFiberTracking(Input=image_producer([n, 3, 3], np.tile(good, (n * 9, 1)),
                                                     {"M": mask}), MaskArray="M")
    out = dtitest.fetch(f)
reasons = vtk_to_numpy(out.GetCellData().GetArray("TerminationReason"))
check(out.GetNumberOfCells() == 13 * 9 and np.all(reasons[:, 1] == 6),
      "mask: seeds only inside it, every fiber ends with LeftMask")
with CapturedErrors() as log:
    f.MaskArray = "Nope"
    out = dtitest.fetch(f)
check("mask array 'Nope'" in log.text and out.GetNumberOfCells() == 0, "a missing mask array is an error")

# Zero seeds and an empty image: empty output, no error.
with CapturedErrors() as log:
    out = dtitest.fetch(simple.DTIFiberTracking(Input=phantom, SeedSource=points_producer([])))
check(out.GetNumberOfCells() == 0 and "ERROR" not in log.text, "zero seeds: no fibers, no error")
with CapturedErrors() as log:
    out = dtitest.fetch(simple.DTIFiberTracking(Input=image_producer([0, 0, 0], np.zeros((0, 9)))))
check(out.GetNumberOfCells() == 0 and "ERROR" not in log.text, "empty image: no fibers, no error")

dtitest.finish()
