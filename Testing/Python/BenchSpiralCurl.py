"""Benchmark of the DTI Spiral Curl filter (not a ctest: the name does not start with Test).

    pvpython Testing/Python/BenchSpiralCurl.py --plugin <DTIFibers.so> [--threads 2] [--repetitions 7]

2000 fibers of 500 vertices (0.3 mm steps, random DTI-like tensors, 9 components, plus a scalar
point array), A = 2 mm, W = 1 rad/mm, 16 samples per turn (no resampling): 1M output vertices.
Times (median of the repetitions) the first execution (resampling + eigen-analysis + carried
arrays + curls) and re-executions after changing only Amplitude or RandomSeed (cached analysis).
Runs the STDThread SMP backend (Debian's ParaView defaults to Sequential).
"""
import argparse
import sys
import time

import numpy as np

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import curlfibers  # noqa: E402
from paraview import servermanager, simple  # noqa: E402
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--repetitions", type=int, default=7)
args, _ = parser.parse_known_args()
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
vtkSMPTools.SetBackend("STDThread")
vtkSMPTools.Initialize(args.threads)

rng = np.random.default_rng(42)
fibers, tensors = [], []
for _ in range(2000):
    direction = rng.normal(size=3)
    steps = []
    for _ in range(500):
        direction = direction / np.linalg.norm(direction)
        steps.append(0.3 * direction)
        direction = direction + 0.05 * rng.normal(size=3)
    fibers.append(np.cumsum(steps, axis=0))
q = rng.normal(size=(1000000, 4))
q /= np.linalg.norm(q, axis=1)[:, None]
w, x, y, z = q.T
R = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
              2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
              2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1).reshape(-1, 3, 3)
L = np.array([1.7e-3, 0.5e-3, 0.3e-3])
T = np.einsum("nij,j,nkj->nik", R, L, R).reshape(-1, 9)
data = curlfibers.polylines(fibers, {"Tensors": T, "S": rng.uniform(size=1000000)})
source = curlfibers.producer(data)
curl = simple.DTISpiralCurl(Input=source, Tensors=["POINTS", "Tensors"])
algorithm = curl.GetClientSideObject()


cpu = {"first": [], "cached": []}


def timed(change, kind):
    """Wall seconds of one update; its CPU seconds (all threads) go to cpu[kind]: on a shared
    machine the CPU time is the steadier figure."""
    change()
    start, start_cpu = time.perf_counter(), time.process_time()
    curl.UpdatePipeline()
    cpu[kind].append(time.process_time() - start_cpu)
    return time.perf_counter() - start


first, cached = [], []
for r in range(args.repetitions):
    first.append(timed(lambda: curl.SetPropertyWithName("CacheAnalysis", 0), "first"))
    curl.CacheAnalysis = 1
    curl.UpdatePipeline()
    cached.append(timed(lambda: setattr(curl, "Amplitude", 1.0 + 0.1 * r), "cached"))
    cached.append(timed(lambda: setattr(curl, "RandomSeed", r), "cached"))
vertices = algorithm.GetOutputDataObject(0).GetNumberOfPoints()
print("| execution | threads | output vertices | median ms | median M vertices/s | "
      "median CPU ns / vertex (all threads) |")
print("|---|---|---|---|---|---|")
for name, kind, times in (("first (analysis + curls)", "first", first),
                          ("new Amplitude or RandomSeed (cached)", "cached", cached)):
    median = float(np.median(times))
    print("| %s | %d | %d | %.1f | %.1f | %.0f |" % (
        name, args.threads, vertices, 1e3 * median, vertices / median / 1e6,
        1e9 * float(np.median(cpu[kind])) / vertices))
