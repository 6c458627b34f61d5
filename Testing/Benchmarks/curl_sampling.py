"""Accuracy against cost of the DTI Spiral Curl's resampling (property SamplesPerTurn).

    pvpython Testing/Benchmarks/curl_sampling.py --plugin <DTIFibers.so> [--threads 2]
        [--frequency 2] [--plot docs/spiral-curl-sampling.png]

Workload: the fibers DTI Fiber Tracking gives on SlicerDMRI's helix (0.5 mm steps, volume seeding,
21 seeds per Mask voxel; Testing/Data/nrrd/helix-DTI.nhdr), A = 2 mm, W = --frequency rad/mm.

The curl is a smooth curve, Eq. 11 along the piecewise-linear fiber with the tensor interpolated
linearly along each segment; the filter draws it as a polyline through samples of it. The error
of a SamplesPerTurn N is the distance from that curve to the polyline: for every vertex of a
reference curl (N = 1000, within ~5e-6 of the curve's radius of it) the distance to the segment
of the N-curl at the same arc length (an extra point array "S", the fiber's arc length,
interpolated by the filter like any carried array, gives both vertices their arc length). Errors
on every 20th fiber; times on all of them (the filter's own execution after a change of the
input's tensors, median of --repetitions, defaults otherwise).
Prints a Markdown table and, with --plot, writes a log-log plot of error against time.
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import curlfibers  # noqa: E402
from paraview import simple  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--repetitions", type=int, default=9)
parser.add_argument("--frequency", type=float, default=2.0, help="W, rad/mm")
parser.add_argument("--plot", help="PNG to write")
args, _ = parser.parse_known_args()
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
vtkSMPTools.SetBackend("STDThread")
vtkSMPTools.Initialize(args.threads)
AMPLITUDE = 2.0
SAMPLES = (3, 4, 6, 8, 12, 16, 24, 32, 48, 64)
REFERENCE = 1000


def fiber_lists(data):
    """Per line: its point ids, in order."""
    offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray()).astype(np.int64)
    ids = vtk_to_numpy(data.GetLines().GetConnectivityArray()).astype(np.int64)
    return [ids[a:b] for a, b in zip(offsets[:-1], offsets[1:])]


def with_arc_length(data, every=1):
    """Every `every`-th fiber of `data` with its Tensors and a point array S, the arc length
    from the fiber's first vertex."""
    points = vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)
    tensors = vtk_to_numpy(data.GetPointData().GetArray("Tensors"))
    fibers, chosen = [], fiber_lists(data)[::every]
    for ids in chosen:
        fibers.append(points[ids])
    s = [np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(f, axis=0), axis=1))])
         for f in fibers]
    all_ids = np.concatenate(chosen)
    return curlfibers.polylines(fibers, {"Tensors": tensors[all_ids], "S": np.concatenate(s)})


def curl_of(data, samples):
    source = curlfibers.producer(data)
    curl = simple.DTISpiralCurl(Input=source, Tensors=["POINTS", "Tensors"], Amplitude=AMPLITUDE,
                                Frequency=args.frequency, SamplesPerTurn=samples, RandomSeed=1)
    curl.UpdatePipeline()
    return source, curl


def curves_of(data, samples):
    """Per fiber of the curls of `data`: (arc lengths S, points)."""
    source, curl = curl_of(data, samples)
    out = curl.GetClientSideObject().GetOutputDataObject(0)
    points = vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
    s = vtk_to_numpy(out.GetPointData().GetArray("S")).astype(np.float64)
    found = [(s[ids], points[ids]) for ids in fiber_lists(out)]
    simple.Delete(curl)
    simple.Delete(source)
    return found


def distances(coarse, reference):
    """Distance of every reference vertex to the coarse polyline's segment at its arc length."""
    found = []
    for (sc, pc), (sr, pr) in zip(coarse, reference):
        if len(sc) < 2:
            continue
        j = np.clip(np.searchsorted(sc, sr, side="right") - 1, 0, len(sc) - 2)
        a, b = pc[j], pc[j + 1]
        ab = b - a
        u = np.clip(np.einsum("ij,ij->i", pr - a, ab) / np.maximum(
            np.einsum("ij,ij->i", ab, ab), 1e-300), 0.0, 1.0)
        found.append(np.linalg.norm(pr - (a + u[:, None] * ab), axis=1))
    return np.concatenate(found)


def execution_seconds(source, curl, data):
    """Median wall seconds of the filter's own execution after its input's tensors changed."""
    clock, times = {}, []
    algorithm = curl.GetClientSideObject()
    algorithm.AddObserver("StartEvent", lambda o, e: clock.update(start=time.perf_counter()))
    algorithm.AddObserver("EndEvent", lambda o, e: clock.update(end=time.perf_counter()))
    tensors = data.GetPointData().GetArray("Tensors")
    for _ in range(args.repetitions):
        tensors.Modified()
        source.GetClientSideObject().Modified()
        source.MarkModified(source)
        clock.clear()
        curl.UpdatePipeline()
        assert "end" in clock, "the filter did not execute"
        times.append(clock["end"] - clock["start"])
    return float(np.median(times))


tracked = curlfibers.tracked_helix()
everything = with_arc_length(tracked)
subset = with_arc_length(tracked, every=20)
reference = curves_of(subset, REFERENCE)
turn = 2 * np.pi / args.frequency
print("%d fibers tracked through the helix (%d input vertices, 0.5 mm steps: %.1f per turn of "
      "%.2f mm); errors on %d of them; A = %g mm, W = %g rad/mm, %d threads"
      % (tracked.GetNumberOfLines(), tracked.GetNumberOfPoints(), turn / 0.5, turn,
         subset.GetNumberOfLines(), AMPLITUDE, args.frequency, args.threads))
print("| SamplesPerTurn | output vertices | ms (median) | M vertices/s | error (mm): RMS | "
      "99.9th percentile | max | (A/2)(1 - cos(pi/n)), n = max(N, fiber's own) |")
print("|---|---|---|---|---|---|---|---|")
rows = []
for n in SAMPLES:
    d = distances(curves_of(subset, n), reference)
    source, curl = curl_of(everything, n)
    seconds = execution_seconds(source, curl, everything)
    vertices = curl.GetClientSideObject().GetOutputDataObject(0).GetNumberOfPoints()
    own = max(n, turn / 0.5)
    rms, tail = np.sqrt(np.mean(d * d)), np.percentile(d, 99.9)
    rows.append((n, vertices, seconds, d.max(), tail, rms))
    print("| %d | %d | %.1f | %.1f | %.2e | %.2e | %.2e | %.2e |" % (
        n, vertices, 1e3 * seconds, vertices / seconds / 1e6, rms, tail, d.max(),
        AMPLITUDE / 2 * (1 - np.cos(np.pi / own))))
    simple.Delete(curl)
    simple.Delete(source)

if args.plot:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n, vertices, seconds, worst, tail, rms = (np.array(c) for c in zip(*rows))
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    for ax, x, label in ((axes[0], vertices, "output vertices"),
                         (axes[1], 1e3 * seconds, "filter execution, ms (%d threads, median of "
                          "%d)" % (args.threads, args.repetitions))):
        ax.loglog(x, worst, "o-", label="max distance to the smooth curl")
        ax.loglog(x, tail, "^-", label="99.9th percentile")
        ax.loglog(x, rms, "s-", label="RMS distance")
        for k in range(len(n)):  # one label for the N that give the same curls
            if k == 0 or vertices[k] != vertices[k - 1]:
                same = ", ".join("%d" % m for m, v in zip(n, vertices) if v == vertices[k])
                ax.annotate(same, (x[k], tail[k]), textcoords="offset points", xytext=(4, 4),
                            fontsize=8)
        ax.set_xlabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("mm (A = %g mm)" % AMPLITUDE)
    axes[0].legend(loc="lower left")
    fig.suptitle("DTI Spiral Curl: SamplesPerTurn (labels) against cost; helix fibers, W = %g "
                 "rad/mm, %s" % (args.frequency, time.strftime("%Y-%m-%d %H:%M UTC",
                                                              time.gmtime())))
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    print("wrote", args.plot)
