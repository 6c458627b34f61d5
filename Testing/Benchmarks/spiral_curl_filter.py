"""Benchmark of the DTI Spiral Curl filter (not a ctest: the name does not start with Test).

    pvpython Testing/Benchmarks/spiral_curl_filter.py --plugin <DTIFibers.so> [--threads 2]
        [--repetitions 7] [--tensors tracked|random] [--step 0.3|1.0]

2000 random-walk fibers of 500 vertices (0.3 mm steps; with --step 1.0, 150 vertices whose
segments are all resampled x3), DTI-like tensors (9 components; as along tracked fibers, or with
a random frame at every vertex) plus a scalar point array, A = 2 mm, W = 1 rad/mm, 16 samples
per turn: about 1M output vertices.
Times (median of the repetitions) the executions after a change of the input (resampling +
eigen-analysis + carried arrays + curls), with CacheAnalysis on (the default: the analysis is
also kept) and off, the re-executions after changing only Amplitude or RandomSeed (cached
analysis), and, once, the very first execution (fresh memory for everything).
Runs the STDThread SMP backend (Debian's ParaView defaults to Sequential).
"""
import argparse
import sys
import time

import numpy as np

sys.path.insert(0, __file__.rsplit("/", 1)[0] + "/../Python")  # curlfibers.py, the tests' fibers
import curlfibers  # noqa: E402
from paraview import servermanager, simple  # noqa: E402
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--repetitions", type=int, default=7)
parser.add_argument("--tensors", choices=("tracked", "random"), default="tracked")
parser.add_argument("--step", type=float, default=0.3, help="mm; 1.0: every segment resampled x3")
parser.add_argument("--fibers", choices=("random-walk", "helix"), default="random-walk",
                    help="helix: fibers tracked by DTI Fiber Tracking (0.5 mm steps, 21 seeds "
                    "per voxel) through SlicerDMRI's helix, Testing/Data/nrrd/helix-DTI.nhdr")
parser.add_argument("--dump", help="also write the fibers (points, 9-component tensors) for "
                    "build/bin/BenchSpiralCurl's fourth argument")
args, _ = parser.parse_known_args()
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
vtkSMPTools.SetBackend("STDThread")
vtkSMPTools.Initialize(args.threads)

if args.fibers == "helix":
    data = curlfibers.tracked_helix()
    count, length = data.GetNumberOfLines(), data.GetNumberOfPoints() / data.GetNumberOfLines()
else:
    rng = np.random.default_rng(42)
    parts = int(np.ceil(args.step / (2 * np.pi / 16)))  # curl vertices per segment (h = 0.39 mm)
    count, length = 2000, 500 // parts + 1 if parts > 1 else 500
    # Random-walk fibers: every step turns the direction by noise of 0.05 per component.
    directions = np.empty((count, length, 3))
    direction = rng.normal(size=(count, 3))
    for k in range(length):
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        directions[:, k] = direction
        direction = direction + 0.05 * rng.normal(size=(count, 3))
    fibers = list(np.cumsum(args.step * directions, axis=1))
    L = np.array([1.7e-3, 0.5e-3, 0.3e-3])
    if args.tensors == "random":
        # A random frame at every vertex: the warm-started frame never applies (worst case).
        q = rng.normal(size=(count * length, 4))
        q /= np.linalg.norm(q, axis=1)[:, None]
        w, x, y, z = q.T
        R = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
                     axis=1).reshape(-1, 3, 3)
        T = np.einsum("nij,j,nkj->nik", R, L, R).reshape(-1, 9)
    else:
        # As along tracked fibers: e1 along the step, e2 carried along and twisting 0.01 rad per
        # step about e1, eigenvalues varying smoothly (as BenchSpiralCurl.cxx).
        e2 = np.cross(directions[:, 0], rng.normal(size=(count, 3)))
        E2 = np.empty_like(directions)
        for k in range(length):
            e1 = directions[:, k]
            e2 = e2 - np.sum(e2 * e1, axis=1)[:, None] * e1
            e2 /= np.linalg.norm(e2, axis=1)[:, None]
            e2 = np.cos(0.01) * e2 + np.sin(0.01) * np.cross(e1, e2)
            E2[:, k] = e2
        E1 = directions
        E3 = np.cross(E1, E2)
        c = np.sin(0.05 * np.arange(length)[None, :] + rng.uniform(0, 2 * np.pi, size=(count, 1)))
        l1, l2, l3 = 1.7e-3 + 1e-4 * c, 0.5e-3 + 0.5e-4 * c, 0.3e-3 - 0.5e-4 * c
        T = (l1[..., None, None] * E1[..., :, None] * E1[..., None, :] +
             l2[..., None, None] * E2[..., :, None] * E2[..., None, :] +
             l3[..., None, None] * E3[..., :, None] * E3[..., None, :]).reshape(-1, 9)
    data = curlfibers.polylines(fibers, {"Tensors": T, "S": rng.uniform(size=count * length)})
if args.dump:
    from vtkmodules.util.numpy_support import vtk_to_numpy
    offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray()).astype(np.int64)
    ids = vtk_to_numpy(data.GetLines().GetConnectivityArray()).astype(np.int64)
    points = vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)[ids]
    tensors = vtk_to_numpy(data.GetPointData().GetArray("Tensors")).astype(np.float64)[ids]
    with open(args.dump, "wb") as f:
        np.array([len(offsets) - 1, len(ids)], dtype=np.int64).tofile(f)
        offsets.tofile(f)
        points.tofile(f)
        tensors.reshape(-1, 9).tofile(f)
source = curlfibers.producer(data)
curl = simple.DTISpiralCurl(Input=source, Tensors=["POINTS", "Tensors"])
algorithm = curl.GetClientSideObject()


cpu = {"very first": [], "first": [], "first, no cache": [], "cached": []}
tensor_array = data.GetPointData().GetArray("Tensors")


def input_changed():
    tensor_array.Modified()
    source.GetClientSideObject().Modified()
    source.MarkModified(source)  # else the proxies skip the update


clock = {}
algorithm.AddObserver("StartEvent", lambda o, e: clock.update(
    start=time.perf_counter(), start_cpu=time.process_time()))
algorithm.AddObserver("EndEvent", lambda o, e: clock.update(
    end=time.perf_counter(), end_cpu=time.process_time()))


def timed(change, kind):
    """Wall seconds of the filter's own execution (from its StartEvent to its EndEvent: not the
    proxies' work around it, e.g. ParaView's data information of a modified source); its CPU
    seconds (all threads) go to cpu[kind]: on a shared machine the CPU time is the steadier
    figure."""
    change()
    clock.clear()
    curl.UpdatePipeline()
    assert "end" in clock, "the filter did not execute"
    cpu[kind].append(clock["end_cpu"] - clock["start_cpu"])
    return clock["end"] - clock["start"]


very_first = [timed(lambda: None, "very first")]
first, uncached, cached = [], [], []
for r in range(args.repetitions):
    first.append(timed(input_changed, "first"))
    cached.append(timed(lambda: setattr(curl, "Amplitude", 1.0 + 0.1 * r), "cached"))
    cached.append(timed(lambda: setattr(curl, "RandomSeed", r + 1), "cached"))
    curl.CacheAnalysis = 0
    uncached.append(timed(input_changed, "first, no cache"))
    curl.CacheAnalysis = 1
    curl.UpdatePipeline()
vertices = algorithm.GetOutputDataObject(0).GetNumberOfPoints()
if args.fibers == "helix":
    print("%d fibers tracked through the helix, %d input vertices"
          % (count, data.GetNumberOfPoints()))
else:
    print("%s tensors, %.2f mm steps, %d input vertices"
          % (args.tensors, args.step, count * length))
print("| execution | threads | output vertices | median ms | median M vertices/s | "
      "median CPU ns / vertex (all threads) |")
print("|---|---|---|---|---|---|")
for name, kind, times in (
        ("very first (fresh process memory)", "very first", very_first),
        ("input changed (analysis + curls, analysis kept)", "first", first),
        ("input changed, CacheAnalysis off", "first, no cache", uncached),
        ("new Amplitude or RandomSeed (cached)", "cached", cached)):
    median = float(np.median(times))
    print("| %s | %d | %d | %.1f | %.1f | %.0f |" % (
        name, args.threads, vertices, 1e3 * median, vertices / median / 1e6,
        1e9 * float(np.median(cpu[kind])) / vertices))
