"""DTI Spiral Curl on requests that do not fit, huge requests and misplaced tensors: a
clear error and an empty output, never an abort of the process.

- The memory budget (vtkDTIMemoryBudget.h): an output that cannot fit is refused before anything
  is allocated, with its size and how to lower it (Frequency 1e4, SamplesPerTurn 1000 on one
  100 mm fiber: 1.6e8 vertices, ~60 GB); a request over half the budget (or 1 GiB) warns.
- Allocation failure where the budget let the request through (an address-space limit below
  the budget, which DTIFIBERS_MEMORY_LIMIT_MB raised): on the calling thread and in a vtkSMPTools
  worker, an error, an empty output, and the next execution works. These run in a child process
  with RLIMIT_AS (as ../shared/repro/reliability/curl_badalloc_abort.py), so that a regression
  ends the child (SIGABRT), not the test, and cannot take the machine's memory.
- Few long fibers report progress and can be aborted during the analysis, not only between
  blocks of 1000 fibers.
- A cell tensor array: the error says the tensors must be a point array and names Cell Data to
  Point Data."""
import os
import subprocess
import sys
import textwrap

import numpy as np

import curlfibers
import dtitest
from dtitest import CapturedErrors, check

simple = dtitest.load_plugin()
ISOTROPIC = [1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3]


def straight_fibers(count, length=100.0):
    """`count` two-point fibers of `length` mm along x, isotropic tensors 'Tensors'."""
    fibers = [np.array([[0.0, 2.0 * i, 0.0], [length, 2.0 * i, 0.0]]) for i in range(count)]
    data = curlfibers.polylines(fibers, {"Tensors": np.tile(ISOTROPIC, (2 * count, 1))})
    data.GetPointData().SetActiveTensors("Tensors")
    return data


def vertices_of(fibers, length, frequency, samples):
    return fibers * (1 + int(np.ceil(length / (2 * np.pi / (frequency * samples)))))


# --- Out of memory, in a child process under an address-space limit -------------------------
CHILD = textwrap.dedent("""
    import os, resource, sys, time
    import numpy as np
    from paraview import simple
    sys.path.insert(0, sys.argv[3])
    import curlfibers
    simple.LoadPlugin(sys.argv[1], remote=False, ns=vars(simple))
    case = sys.argv[2]
    # Two fibers for the worker case: vtkSMPTools runs a range of one on the calling thread.
    fibers = [np.array([[0.0, y, 0.0], [100.0, y, 0.0]])
              for y in range(2 if case == "worker" else 1)]
    iso = [1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3]
    data = curlfibers.polylines(fibers, {"Tensors": np.tile(iso, (2 * len(fibers), 1))})
    data.GetPointData().SetActiveTensors("Tensors")
    src = curlfibers.producer(data)
    if case == "worker":   # 2 x 5e6 vertices: the output arrays (1.1 GB) fit, the two worker
        # threads' scratch (1.4 GB each, analysis not cached) does not
        curl = simple.DTISpiralCurl(Input=src, Frequency=1e4, SamplesPerTurn=32, CacheAnalysis=0)
        room = 1.5
    else:                  # 1.6e8 vertices (~60 GB)
        curl = simple.DTISpiralCurl(Input=src, Frequency=1e4, SamplesPerTurn=1000)
        room = 3.0
    def vm_size():
        for line in open("/proc/self/status"):
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    limit = vm_size() + int(room * 1024**3)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    start = time.time()
    curl.UpdatePipeline()
    out = curl.GetClientSideObject().GetOutputDataObject(0)
    print("SURVIVED points=%d seconds=%.1f" % (out.GetNumberOfPoints(), time.time() - start),
          flush=True)  # errors go to stderr, which the test reads
    curl.Frequency = 1.0
    curl.SamplesPerTurn = 16
    curl.UpdatePipeline()
    out = curl.GetClientSideObject().GetOutputDataObject(0)
    print("AGAIN points=%d" % out.GetNumberOfPoints(), flush=True)
""")
child_script = os.path.join(dtitest.args().output_dir, "ReliabilityCurlChild.py")
with open(child_script, "w") as f:
    f.write(CHILD)
pvpython = os.path.join(os.path.dirname(sys.executable), "pvpython")
if not os.path.exists(pvpython):
    pvpython = "pvpython"
here = os.path.dirname(os.path.abspath(__file__))


def child(case, limit_mb):
    env = dict(os.environ, DTIFIBERS_MEMORY_LIMIT_MB=str(limit_mb))
    run = subprocess.run([pvpython, "--dr", child_script, dtitest.args().plugin, case, here],
                         capture_output=True, text=True, timeout=300, env=env)
    text = run.stdout + run.stderr
    if run.returncode != 0 or "SURVIVED" not in run.stdout:
        print(text[-3000:])
    check(run.returncode == 0 and "SURVIVED" in run.stdout,
          "%s: the process survives (exit %d)" % (case, run.returncode))
    return run.stdout, text


# The budget refuses the 60 GB request before allocating: quickly, with the size and the way out.
out, text = child("budget", 1000)
check("SURVIVED points=0 " in out, "budget: the output is empty")
check("%d vertices" % vertices_of(1, 100.0, 1e4, 1000) in text and "GiB" in text
      and "needs about" in text,
      "budget: the error gives the vertex count and the size")
check("DTIFIBERS_MEMORY_LIMIT_MB" in text and "Lower Frequency or SamplesPerTurn" in text,
      "budget: the error says how to get it to fit")
check(float(out.split("seconds=")[1].split()[0]) < 20, "budget: refused without working on it")
check("AGAIN points=" in out and "AGAIN points=0" not in out, "budget: the next execution works")

# A budget raised above what the address space allows: allocation fails on the calling thread
# (the 3.8 GB of output points), then in a worker (the analysis scratch of CacheAnalysis off).
for case in ("main", "worker"):
    out, text = child(case, 10 ** 7)
    check("SURVIVED points=0 " in out, "%s: out of memory leaves an empty output" % case)
    check("Out of memory" in text and "vertices" in text,
          "%s: the error says memory ran out and how big the request was" % case)
    check("AGAIN points=" in out and "AGAIN points=0" not in out,
          "%s: the next execution works" % case)

# --- Huge but legal: a warning, and the work can be aborted ----------------------------------
os.environ["DTIFIBERS_MEMORY_LIMIT_MB"] = "250"  # read on every execution
data = straight_fibers(100)
expected = vertices_of(100, 100.0, 10.0, 63)
with CapturedErrors() as log:
    proxy = simple.DTISpiralCurl(Input=curlfibers.producer(data), Frequency=10, SamplesPerTurn=63)
    out = dtitest.fetch(proxy)
check(out.GetNumberOfPoints() == expected, "a request of %d vertices within the budget is made"
      % out.GetNumberOfPoints())
check("Warning" in log.text and "large request" in log.text and "MiB" in log.text,
      "a request over half the memory budget warns")
simple.Delete(proxy)
del os.environ["DTIFIBERS_MEMORY_LIMIT_MB"]

# Fifty long fibers (1.6e6 vertices): progress moves during the analysis, and an abort there
# stops it with an empty output.
data = straight_fibers(50)
proxy = simple.DTISpiralCurl(Input=curlfibers.producer(data), Frequency=40, SamplesPerTurn=50,
                             CacheAnalysis=0)
proxy.UpdatePipeline()
algorithm = proxy.GetClientSideObject()
full = algorithm.GetOutputDataObject(0).GetNumberOfPoints()
check(full == vertices_of(50, 100.0, 40.0, 50), "%d vertices" % full)
values = []
tag = algorithm.AddObserver("ProgressEvent", lambda o, e: values.append(o.GetProgress()))
algorithm.Modified()
algorithm.Update()
algorithm.RemoveObserver(tag)
analysis = [v for v in values if 0.1 < v < 1.0]
check(len(analysis) >= 3, "progress moves during the analysis of 50 fibers (%s)"
      % ", ".join("%.2f" % v for v in values))


def abort(o, e):
    if 0.3 <= o.GetProgress() < 1.0:
        o.SetAbortExecute(1)


tag = algorithm.AddObserver("ProgressEvent", abort)
algorithm.Modified()
algorithm.Update()
algorithm.RemoveObserver(tag)
check(algorithm.GetOutputDataObject(0).GetNumberOfPoints() == 0,
      "aborted during the analysis: the output is empty")
algorithm.SetAbortExecute(0)
algorithm.Modified()
algorithm.Update()
check(algorithm.GetOutputDataObject(0).GetNumberOfPoints() == full, "the next run is complete")
simple.Delete(proxy)

# --- A cell tensor array -----------------------------------------------------------------------
fibers = [np.stack([np.arange(10.0), np.zeros(10), np.zeros(10)], axis=1)]
data = curlfibers.polylines(fibers, cell_arrays={"CT": np.array([[1e-3, 0, 0, 0, 5e-4, 0, 0, 0,
                                                                  3e-4]])})
data.GetCellData().SetActiveTensors("CT")
for label, tensors in (("active cell tensors", None), ("CT chosen", ["CELLS", "CT"])):
    with CapturedErrors() as log:
        properties = {} if tensors is None else {"Tensors": tensors}
        proxy = simple.DTISpiralCurl(Input=curlfibers.producer(data), **properties)
        out = dtitest.fetch(proxy)
    check(out.GetNumberOfPoints() == 0, "%s: empty output" % label)
    check("'CT' is a cell array" in log.text and "Cell Data to Point Data" in log.text
          and "point or cell" not in log.text,
          "%s: the error says the tensors must be a point array and how to get one" % label)
    simple.Delete(proxy)
# No tensors at all: the error asks for a point array only.
data = curlfibers.polylines(fibers)
with CapturedErrors() as log:
    proxy = simple.DTISpiralCurl(Input=curlfibers.producer(data))
    out = dtitest.fetch(proxy)
check(out.GetNumberOfPoints() == 0 and "point array" in log.text
      and "point or cell" not in log.text, "no tensors: the error asks for a point array")
dtitest.finish()
