"""DTI Tract Profile as a user runs it (a fresh filter's UpdatePipeline() at its defaults: 100
nodes, oriented as the first fiber, AFQ weights) against DIPY 1.6's afq_profile with
gaussian_weights and orient_by, on the same bundle: 10k fibers x 100 points (a curved bundle of
arcs with noise, 10% reversed) through a scalar volume that DIPY samples and that the filter gets
as a point array sampled at the fibers' points. Best of --rounds; the filter on all threads
and on one. Prints one line each and how far the two profiles are apart.

    xvfb-run -a /usr/bin/pvpython Testing/Benchmarks/tract_profile.py --plugin DTIFibers.so
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import profiletest as pt  # noqa: E402
from dipy.stats.analysis import afq_profile, gaussian_weights  # noqa: E402
from dipy.tracking.streamline import Streamlines  # noqa: E402
from paraview import simple  # noqa: E402
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402


def bundle(fibers, points, rng):
    """Arcs of radius 30 mm in the x-y plane over 120 degrees, each shifted by up to 3 mm and
    jittered by 0.2 mm per point; every tenth reversed."""
    angle = np.linspace(np.radians(30), np.radians(150), points)
    arc = np.c_[30 * np.cos(angle), 30 * np.sin(angle), np.zeros(points)]
    out = []
    for i in range(fibers):
        f = arc + rng.normal(0, 1.0, 3) + rng.normal(0, 0.2, (points, 3))
        out.append(f[::-1] if i % 10 == 0 else f)
    return out


def volume():
    """A smooth FA-like field on a 1 mm grid covering the bundle."""
    affine = np.eye(4)
    affine[:3, 3] = (-40.0, -10.0, -10.0)
    i, j, k = np.meshgrid(np.arange(81), np.arange(51), np.arange(21), indexing="ij")
    x, y, z = i - 40.0, j - 10.0, k - 10.0
    return 0.5 + 0.3 * np.sin(x / 9.0) * np.cos(y / 13.0) + 0.01 * z, affine


def best_of(rounds, run):
    """The best time of `rounds` calls of run() -> (seconds, result), and the last result."""
    runs = [run() for _ in range(rounds)]
    return min(seconds for seconds, _ in runs), runs[-1][1]


def timed(call):
    start = time.perf_counter()
    result = call()
    return time.perf_counter() - start, result


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", default="build/lib/paraview-5.11/plugins/DTIFibers/DTIFibers.so")
    parser.add_argument("--fibers", type=int, default=10000)
    parser.add_argument("--points", type=int, default=100)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))

    fibers = bundle(args.fibers, args.points, np.random.default_rng(7))
    data, affine = volume()
    source = pt.producer(pt.polydata_of(fibers, {"FA": pt.sample(data, affine, fibers)}))
    label = "%d fibers x %d points, 100 nodes" % (args.fibers, args.points)

    def ours():
        profile = simple.DTITractProfile(Input=source, Scalars=["POINTS", "FA"])
        seconds, _ = timed(profile.UpdatePipeline)
        mean = pt.table(profile)["Mean"]
        simple.Delete(profile)
        return seconds, mean

    threads = vtkSMPTools.GetEstimatedNumberOfThreads()
    seconds, mean = best_of(args.rounds, ours)
    print("DTI Tract Profile (UpdatePipeline, %d threads): %.3f s  %s" % (threads, seconds, label))
    vtkSMPTools.Initialize(1)
    seconds1, _ = best_of(args.rounds, ours)
    print("DTI Tract Profile (UpdatePipeline, 1 thread):  %.3f s" % seconds1)

    streamlines = Streamlines(fibers)
    dipy_seconds, dipy_mean = best_of(args.rounds, lambda: timed(lambda: afq_profile(
        data, streamlines, affine, orient_by=streamlines[0], weights=gaussian_weights)))
    print("DIPY 1.6 afq_profile + gaussian_weights:     %.3f s  (%.0fx the filter's time)"
          % (dipy_seconds, dipy_seconds / seconds))
    print("max |Mean - afq_profile| / max |afq_profile| = %.2e (volume sampled at the nodes"
          " by DIPY, along the fibers by the filter)"
          % (np.max(np.abs(mean - dipy_mean)) / np.max(np.abs(dipy_mean))))


main()
