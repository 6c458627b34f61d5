"""Every long-running proxy moves ParaView's progress bar (ProgressEvent with increasing values
in (0, 1)) and stops when aborted (the GUI's abort button sets AbortExecute): DTI Phantom, DTI
Tensor Measures, DTI Fiber Tracking, DTI Spiral Curl, DTI Nrrd Reader. An aborted execution
leaves an empty output, never a partial one that looks complete, and the next execution
(after the abort flag is cleared) gives the full result again."""
import os

from paraview import simple

import dtitest
from dtitest import check

dtitest.load_plugin()
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# Sizes that take a few blocks each (a filter reports progress between blocks of work).
phantom = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[96, 96, 48], Spacing=[1, 1, 1])
measures = simple.DTITensorMeasures(Input=phantom, ComputeEigenvalues=1, ComputeE1=1)
small = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[64, 64, 16], Spacing=[1.5, 1.5, 1.5])
fibers = simple.DTIFiberTracking(Input=small, SeedingMode="Slice", SeedsPerVoxel=3,
                                 ComputeTensors=1)
curls = simple.DTISpiralCurl(Input=fibers)
reader = simple.DTINrrdReader(FileName=os.path.join(root, "Testing", "Data", "nrrd",
                                                    "helix-DTI.nhdr"))
proxies = {"DTI Phantom": phantom, "DTI Tensor Measures": measures,
           "DTI Fiber Tracking": fibers, "DTI Spiral Curl": curls, "DTI Nrrd Reader": reader}
for name, proxy in proxies.items():  # inputs up to date, so each run below is the proxy alone
    proxy.UpdatePipeline()


# The VTK algorithms themselves (builtin session): the proxy layer would not re-execute a
# proxy whose properties did not change.
def run(algorithm):
    algorithm.Modified()
    algorithm.Update()


def size_of(proxy):
    data = proxy.GetClientSideObject().GetOutputDataObject(0)
    return data.GetNumberOfPoints()


for name, proxy in proxies.items():
    algorithm = proxy.GetClientSideObject()
    full = size_of(proxy)
    check(full > 0, "%s: %d output points" % (name, full))

    values = []
    tag = algorithm.AddObserver("ProgressEvent", lambda o, e: values.append(o.GetProgress()))
    run(algorithm)
    algorithm.RemoveObserver(tag)
    inner = [v for v in values if 0.0 < v < 1.0]
    # The reader converts a small file in one block after parsing it (0.2): one step.
    least = 1 if proxy is reader else 2
    check(len(inner) >= least and inner == sorted(inner),
          "%s: progress moves through %d increasing values in (0, 1) (%s)"
          % (name, len(inner), ", ".join("%.2f" % v for v in inner[:6])))

    def abort(o, e):
        if 0.0 < o.GetProgress() < 1.0:
            o.SetAbortExecute(1)
    tag = algorithm.AddObserver("ProgressEvent", abort)
    run(algorithm)
    algorithm.RemoveObserver(tag)
    check(size_of(proxy) == 0, "%s: aborted during the run, the output is empty (%d points)"
          % (name, size_of(proxy)))
    algorithm.SetAbortExecute(0)
    run(algorithm)
    check(size_of(proxy) == full, "%s: the next run gives the full %d points again"
          % (name, size_of(proxy)))
dtitest.finish()
