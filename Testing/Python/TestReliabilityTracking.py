"""DTI Fiber Tracking on hostile requests: one check per finding of the
sweep, each with its reproducer in ../shared/repro/reliability/.

- Out of memory (tracking_badalloc_abort.py): the Circles phantom seeded everywhere with
  MaximumLength 10000 (8.2e7 points). Under a memory budget (DTIFIBERS_MEMORY_LIMIT_MB) the
  filter warns before it tracks and stops with an error when the output outgrows the budget;
  with the budget forced high under an address-space limit (RLIMIT_AS), allocation fails (in the
  output or in an SMP worker) and ends in an error. Each case runs in a child pvpython, so that a
  regression (SIGABRT, minutes of work) ends the child, not this test: the child must exit 0 with
  an empty output, and its next execution must work.
- Runaway work (tracking_unclamped_limits.py, tracking_tiny_stepsize.py): MaximumNumberOfSteps
  2^31-1, MaximumLength 1e9, StepSize 1e-12 and 1e6 are errors that name the parameter and its
  documented range, at once (children under a time and an address-space limit).
- The legal but huge workload (tracking_legal_workload.py): a warning before tracking starts,
  and an abort from pvpython (a ProgressEvent observer) stops it with an empty output.
- Silently empty (tracking_silent_empty.py): every fiber dropped gives a warning that says why;
  MinimumLength above twice MaximumLength is an error naming both.
- Unclear messages (tracking_spacing_message.py): spacing 1e120 and 1e-120 are reported as a
  spacing problem, not a singular direction matrix; StepSize -1e-12 is printed as -1e-12.
- Huge origin (tracking_huge_origin.py): an origin of 1e300 mm is an error (not 801 copies of
  each seed with a length of 400 mm); 1e4 mm still tracks with distinct points.
- Image seed source (image_seed_source_cropped.py): a seed image larger or smaller than the
  tensor volume is used whole (16384 and 64 seeds), without an extent error.

Every check runs and failures are listed at the end, so that a run against an old build says
which findings it still has."""
import os
import subprocess
import sys
import textwrap
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkImageData

import dtitest
from dtitest import CapturedErrors

simple = dtitest.load_plugin()
failures = []


def check(condition, message):
    print(("ok  " if condition else "FAIL ") + message, flush=True)
    if not condition:
        failures.append(message)


# --- Children: out of memory, runaway parameters, the legal huge workload --------------------
CHILD = textwrap.dedent("""
    import os, resource, sys, time
    from paraview import simple
    simple.LoadPlugin(sys.argv[1], remote=False, ns=vars(simple))
    case, room = sys.argv[2], float(sys.argv[3])
    circles = simple.DTIPhantom(Pattern="Circles", Dimensions=[32, 32, 4])
    circles.UpdatePipeline()
    seed = simple.PointSource(Center=[10, 0, 0], NumberOfPoints=1, Radius=0)
    bundle = simple.DTIPhantom(Pattern="Oblique Bundle", Dimensions=[16, 16, 8])
    bundle.UpdatePipeline()
    if case in ("budget", "rlimit", "legal"):
        tr = simple.DTIFiberTracking(Input=circles, MaximumLength=10000)
    elif case == "worker":  # two seeds, 2e6 points each: the threads' buffers do not fit
        seed2 = simple.PointSource(Center=[10, 0, 0], NumberOfPoints=2, Radius=1)
        tr = simple.DTIFiberTracking(Input=circles, SeedSource=seed2, MaximumLength=10000,
                                     StepUnit=0, StepSize=0.005, MaximumNumberOfSteps=1000000)
    elif case == "steps":
        tr = simple.DTIFiberTracking(Input=circles, SeedSource=seed, MaximumLength=10000,
                                     MaximumNumberOfSteps=2**31 - 1)
    elif case == "length":
        tr = simple.DTIFiberTracking(Input=circles, SeedSource=seed, MaximumLength=1e9)
    elif case == "tiny":
        tr = simple.DTIFiberTracking(Input=bundle, StepSize=1e-12)
    elif case == "huge":
        tr = simple.DTIFiberTracking(Input=bundle, StepSize=1e6)
    def vm_size():
        for line in open("/proc/self/status"):
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    limit = vm_size() + int(room * 1024**3)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    algorithm = tr.GetClientSideObject()
    if case == "legal":
        def abort(o, e):
            if o.GetProgress() > 0.02:
                print("ABORTING at %.3f" % o.GetProgress(), file=sys.stderr, flush=True)
                o.SetAbortExecute(1)
        algorithm.AddObserver("ProgressEvent", abort)
    start = time.time()
    tr.UpdatePipeline()
    out = algorithm.GetOutputDataObject(0)
    print("SURVIVED points=%d seconds=%.1f" % (out.GetNumberOfPoints(), time.time() - start),
          flush=True)
    if case in ("budget", "rlimit", "worker"):
        tr.MaximumLength = 20
        tr.MaximumNumberOfSteps = 10000
        tr.StepUnit = 1
        tr.StepSize = 0.5
        tr.UpdatePipeline()
        print("AGAIN points=%d" % algorithm.GetOutputDataObject(0).GetNumberOfPoints(),
              flush=True)
""")
child_script = os.path.join(dtitest.args().output_dir, "ReliabilityTrackingChild.py")
with open(child_script, "w") as f:
    f.write(CHILD)
pvpython = os.path.join(os.path.dirname(sys.executable), "pvpython")
if not os.path.exists(pvpython):
    pvpython = "pvpython"


def child(case, room_gib, limit_mb=None, timeout=90):
    """(stdout, stdout + stderr) of a child running `case` under RLIMIT_AS = its size + room."""
    env = dict(os.environ)
    env.pop("DTIFIBERS_MEMORY_LIMIT_MB", None)
    if limit_mb is not None:
        env["DTIFIBERS_MEMORY_LIMIT_MB"] = str(limit_mb)
    try:
        run = subprocess.run([pvpython, "--dr", child_script, dtitest.args().plugin, case,
                              str(room_gib)], capture_output=True, text=True, timeout=timeout,
                             env=env)
        out, text, code = run.stdout, run.stdout + run.stderr, run.returncode
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"").decode(errors="replace")
        text, code = out + (e.stderr or b"").decode(errors="replace"), "timeout %d s" % timeout
    survived = code == 0 and "SURVIVED" in out
    if not survived:
        print(text[-2000:])
    check(survived, "%s: the process survives and finishes within %d s (exit %s)"
          % (case, timeout, code))
    return out, text


def seconds(out):
    return float(out.split("seconds=")[1].split()[0]) if "seconds=" in out else 1e9


# Item 4: out of memory. The budget (200 MiB) warns, then refuses the growth with an error.
out, text = child("budget", 1.5, limit_mb=200)
check("SURVIVED points=0 " in out, "budget: the output is empty")
check("may come out of 4096 seeds" in text, "budget: a warning gives the worst case first")
check("outgrew the memory budget of 200.0 MiB" in text and "DTIFIBERS_MEMORY_LIMIT_MB" in text,
      "budget: the error says the output outgrew the budget and how to raise it")
check("AGAIN points=" in out and "AGAIN points=0" not in out, "budget: the next execution works")
# The budget forced high (10 TB) under a 0.4 GiB address-space room: allocation fails.
out, text = child("rlimit", 0.4, limit_mb=10 ** 7)
check("SURVIVED points=0 " in out, "rlimit: out of memory leaves an empty output")
check("out of memory" in text.lower() and "ERR" in text,
      "rlimit: the error says memory ran out")
check("AGAIN points=" in out and "AGAIN points=0" not in out, "rlimit: the next execution works")
# In the SMP workers: two seeds of 2e6 points, the threads' buffers (~64 MB each) in 0.1 GiB.
out, text = child("worker", 0.1, limit_mb=10 ** 7)
check("SURVIVED points=0 " in out, "worker: out of memory in a worker leaves an empty output")
check("out of memory in the tracking threads" in text,
      "worker: the error says memory ran out in the tracking threads")
check("AGAIN points=" in out and "AGAIN points=0" not in out, "worker: the next execution works")

# Item 5: runaway parameters are errors naming the parameter and its documented range, at once.
for case, words in (("steps", "MaximumNumberOfSteps is 2.14748e+09: expected 1 to 1e+06"),
                    ("length", "MaximumLength is 1e+09: expected 0.001 to 10000 mm"),
                    ("tiny", "StepSize is 1e-12: expected 0.0001 to 10"),
                    ("huge", "StepSize is 1e+06: expected 0.0001 to 10")):
    out, text = child(case, 2.0, timeout=60)
    check(words in text, "%s: the error reads '%s'" % (case, words))
    check("SURVIVED points=0 " in out and seconds(out) < 10,
          "%s: empty output, refused at once (%.1f s)" % (case, seconds(out)))

# Item 5: the legal 8.2e7-point request warns before tracking and can be aborted from pvpython.
out, text = child("legal", 3.0, limit_mb=1000, timeout=120)
warned = text.find("may come out of 4096 seeds")
check(warned >= 0 and (text.find("ABORTING") < 0 or warned < text.find("ABORTING")),
      "legal workload: warns with the worst case before the first progress step")
check("ABORTING" in text and "SURVIVED points=0 " in out and seconds(out) < 30,
      "legal workload: an abort from pvpython stops it with an empty output (%.1f s)"
      % seconds(out))


# --- In this process: small, quick cases -----------------------------------------------------
def tracked(**properties):
    with CapturedErrors() as log:
        proxy = simple.DTIFiberTracking(**properties)
        data = dtitest.fetch(proxy)
    simple.Delete(proxy)
    return data, log.text


def image_source(spacing=1.0, origin=(0.0, 0.0, 0.0)):
    image = vtkImageData()
    image.SetDimensions(8, 8, 8)
    image.SetSpacing(spacing, spacing, spacing)
    image.SetOrigin(*origin)
    a = numpy_to_vtk(np.tile(np.diag([1.7e-3, 3e-4, 3e-4]).reshape(1, 9), (512, 1)), deep=1)
    a.SetName("Tensors")
    image.GetPointData().SetTensors(a)
    source = simple.PVTrivialProducer()
    source.GetClientSideObject().SetOutput(image)
    return source


bundle = simple.DTIPhantom(Pattern="Oblique Bundle", Dimensions=[16, 16, 8])
# Item 7: every fiber dropped says so, with the reason, outside a field array.
data, log = tracked(Input=bundle, StepSize=10.0)
check(data.GetNumberOfCells() == 0 and "No fiber was kept from 2048 seeds" in log
      and "shorter than MinimumLength" in log,
      "StepSize 10 voxels: a warning says no fiber was kept from the 2048 seeds and why")
data, log = tracked(Input=bundle, MinimumLength=100.0, MaximumLength=10.0)
check(data.GetNumberOfCells() == 0 and "MinimumLength is 100" in log and "MaximumLength" in log,
      "MinimumLength 100 > 2 x MaximumLength 10: an error naming both")

# Item 7: extreme spacing is a spacing error; small values are printed as they are.
for s in (1e120, 1e-120):
    data, log = tracked(Input=image_source(spacing=s))
    check("spacing" in log and "%g" % s in log and "singular" not in log,
          "spacing %g: the error is about the spacing, not a singular direction matrix" % s)
data, log = tracked(Input=bundle, StepSize=-1e-12)
check("StepSize is -1e-12" in log and "0.000000" not in log, "StepSize -1e-12 printed as such")

# Item 6: an origin where a step is below the coordinates' resolution is refused.
data, log = tracked(Input=image_source(origin=(1e300, 0.0, 0.0)))
check(data.GetNumberOfCells() == 0 and "origin" in log and "ERR" in log,
      "origin 1e300: an error about the origin, no fibers of identical points")
data, log = tracked(Input=image_source(origin=(1e4, 0.0, 0.0)))
x = vtk_to_numpy(data.GetPoints().GetData())[:, 0] if data.GetNumberOfPoints() else np.zeros(0)
check(data.GetNumberOfCells() > 0 and len(np.unique(x)) > 8 and "ERR" not in log,
      "origin 1e4 mm: fibers with distinct points (%d distinct x)" % len(np.unique(x)))

# Item 6: an image seed source is read whole, whatever its extent against the volume's.
seeds = simple.ResampleToImage(Input=bundle, SamplingDimensions=[32, 32, 16])
data, log = tracked(Input=bundle, SeedSource=seeds)
used = data.GetFieldData().GetArray("NumberOfSeeds")
check(used is not None and used.GetValue(0) == 16384,
      "a 32x32x16 seed image gives 16384 seeds (%s)" % (used.GetValue(0) if used else None))
small = simple.Wavelet(WholeExtent=[0, 3, 0, 3, 0, 3])
data, log = tracked(Input=bundle, SeedSource=small)
used = data.GetFieldData().GetArray("NumberOfSeeds")
check(used is not None and used.GetValue(0) == 64 and "outside" not in log,
      "a 4x4x4 seed image gives 64 seeds, no extent error (%s)"
      % (used.GetValue(0) if used else None))

if failures:
    raise AssertionError("%d checks failed:\n  " % len(failures) + "\n  ".join(failures))
dtitest.finish()
