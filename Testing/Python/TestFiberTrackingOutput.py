"""DTI Fiber Tracking's output at its defaults and under every combination of its output switches:
lean by default (float points and FA only, 32-bit connectivity, at most 40 bytes a point), the
single-precision output equal to the double-precision one rounded once, no message for any
combination, and the Tensors made on request of a downstream DTI Spiral Curl (REQUEST_TENSORS)."""
import itertools

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import dtitest
from dtitest import CapturedErrors, check, point_array

simple = dtitest.load_plugin()
phantom = simple.DTIPhantom(Pattern="Circles", Dimensions=[64, 64, 8])
phantom.UpdatePipeline()


def names(data):
    pd = data.GetPointData()
    return sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))


# --- Defaults: what a user meets. ---
with CapturedErrors() as log:
    default = simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice")
    lean = dtitest.fetch(default)
check(log.text == "", "defaults: no message (%r)" % log.text[:200])
points = lean.GetNumberOfPoints()
check(points > 10 ** 6, "defaults: %d points from the Circles slice" % points)
check(names(lean) == ["FA"], "defaults: only FA (%s)" % names(lean))
check(lean.GetPoints().GetData().GetDataTypeAsString() == "float", "defaults: float points")
check(lean.GetPointData().GetArray("FA").GetDataTypeAsString() == "float", "defaults: float FA")
check(not lean.GetLines().IsStorage64Bit(), "defaults: 32-bit offsets and connectivity")
check(lean.GetPointData().GetTensors() is None, "defaults: no Tensors")
per_point = lean.GetActualMemorySize() * 1024.0 / points
check(per_point <= 40.0, "defaults: %.1f bytes a point <= 40" % per_point)

# --- Single precision is the double-precision output rounded once to nearest. ---
double = dtitest.fetch(simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice",
                                               OutputPrecision="Double", ComputeTensors=1,
                                               ComputeArcLength=1))
single = dtitest.fetch(simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice",
                                               ComputeTensors=1, ComputeArcLength=1))
check(double.GetPoints().GetData().GetDataTypeAsString() == "double", "Double: double points")
for name, of in (("points", lambda d: vtk_to_numpy(d.GetPoints().GetData())),
                 ("FA", lambda d: point_array(d, "FA")),
                 ("ArcLength", lambda d: point_array(d, "ArcLength")),
                 ("Tensors", lambda d: point_array(d, "Tensors"))):
    a, b = of(single), of(double)
    check(a.dtype == np.float32 and np.array_equal(a, b.astype(np.float32)),
          "single %s == float32(double %s), bit for bit" % (name, name))
check(point_array(double, "Tensors").shape[1] == 6, "Tensors: 6 components XX YY ZZ XY YZ XZ")
check(np.array_equal(vtk_to_numpy(double.GetLines().GetOffsetsArray()),
                     vtk_to_numpy(lean.GetLines().GetOffsetsArray())),
      "the fibers do not depend on the output switches")

# --- Every combination of the switches: no message, exactly the arrays asked for. ---
switches = ("ComputeTensors", "ComputeFA", "ComputeArcLength", "ComputeE1", "ComputeCl")
arrays = {"ComputeTensors": "Tensors", "ComputeFA": "FA", "ComputeArcLength": "ArcLength",
          "ComputeE1": "E1", "ComputeCl": "Cl"}
small = simple.DTIPhantom(Pattern="Helix", Dimensions=[24, 24, 12])
combinations = 0
for precision in ("Single", "Double"):
    for on in itertools.product((0, 1), repeat=len(switches)):
        settings = dict(zip(switches, on))
        with CapturedErrors() as log:
            f = simple.DTIFiberTracking(Input=small, SeedingMode="Slice",
                                        OutputPrecision=precision, **settings)
            data = dtitest.fetch(f)
        expected = sorted(arrays[s] for s, v in settings.items() if v)
        check(log.text == "" and names(data) == expected and data.GetNumberOfCells() > 50,
              "%s %s: arrays %s, no message" % (precision, on, names(data)) if log.text == ""
              else "%s %s: message %r" % (precision, on, log.text[:300]))
        simple.Delete(f)
        combinations += 1
check(combinations == 64, "64 combinations tried")

# --- A curl downstream asks for the Tensors; nobody else gets them unasked. ---
tracking = simple.DTIFiberTracking(Input=small, SeedingMode="Slice")
before = dtitest.fetch(tracking)
check(before.GetPointData().GetArray("Tensors") is None, "before the curl: no Tensors")
with CapturedErrors() as log:
    curl = simple.DTISpiralCurl(Input=tracking)
    curled = dtitest.fetch(curl)
check(log.text == "", "curl on default fibers: no message (%r)" % log.text[:300])
check(curled.GetNumberOfCells() == before.GetNumberOfCells() and curled.GetNumberOfPoints() >
      before.GetNumberOfPoints(), "one curl per fiber (%d), resampled" % curled.GetNumberOfCells())
after = dtitest.fetch(tracking)
tensors = after.GetPointData().GetTensors()
check(tensors is not None and tensors.GetNumberOfComponents() == 6,
      "after the curl: the tracking made its Tensors (6 components), active")
# The curl of the requested tensors equals the curl of tensors asked for by the checkbox.
explicit = simple.DTISpiralCurl(Input=simple.DTIFiberTracking(Input=small, SeedingMode="Slice",
                                                              ComputeTensors=1))
same = dtitest.fetch(explicit)
check(np.array_equal(vtk_to_numpy(same.GetPoints().GetData()),
                     vtk_to_numpy(curled.GetPoints().GetData())),
      "requested tensors give the same curls as ComputeTensors")
dtitest.finish()
