"""DTI Fiber Selection as a user runs it: a fresh filter's UpdatePipeline() on synthetic fibers
(1M fibers x 100 points, float32, 1 mm steps through a 100 mm cube; --fibers to change), at its
defaults (no region) and with one region (include box, exclude box, include sphere, include
plane), best of --rounds, on --threads threads. Then the same fibers' core alone
(build/bin/BenchRegion, when --core is given), and MRtrix3 `tckedit -include` against the
filter on the in-vivo .tck with the same sphere (counts and time; see docs/bundles.md).

    pvpython Testing/Benchmarks/fiber_selection.py --plugin <DTIFibers.so> [--threads 2]
        [--core build/bin/BenchRegion] [--fibers 1000000]
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from paraview import simple
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints, vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

HERE = os.path.dirname(os.path.abspath(__file__))
TCK = os.path.join(HERE, "..", "Data", "tractograms", "invivo-tensordet.tck")

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--fibers", type=int, default=1000000)
parser.add_argument("--points", type=int, default=100)
parser.add_argument("--rounds", type=int, default=3)
parser.add_argument("--core", default="")
args, _ = parser.parse_known_args()
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
vtkSMPTools.SetBackend("STDThread")
vtkSMPTools.Initialize(args.threads)


def synthetic(fibers, points):
    """Straight fibers of 1 mm steps from x = -50, spread over y, z in [-50, 50] (the fibers of
    build/bin/BenchRegion), built in chunks into one float32 array."""
    xyz = np.empty((fibers * points, 3), dtype=np.float32)
    steps = np.arange(points, dtype=np.float64)[None, :, None]
    for first in range(0, fibers, 100000):
        f = np.arange(first, min(fibers, first + 100000), dtype=np.float64)
        u, v = np.mod(f * 0.6180339887, 1.0), np.mod(f * 0.7548776662, 1.0)
        start = np.stack([np.full_like(u, -50.0), 100 * u - 50, 100 * v - 50], axis=1)
        step = np.stack([np.ones_like(u), 0.3 * (v - 0.5), 0.3 * (u - 0.5)], axis=1)
        step /= np.linalg.norm(step, axis=1)[:, None]
        block = start[:, None, :] + steps * step[:, None, :]
        xyz[first * points:(first + len(f)) * points] = block.reshape(-1, 3)
    data = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(xyz, deep=0))
    data.SetPoints(p)
    offsets = np.arange(0, fibers * points + 1, points, dtype=np.int64)
    connectivity = np.arange(fibers * points, dtype=np.int64)
    lines = vtkCellArray()
    lines.SetData(numpy_to_vtk(offsets, deep=0), numpy_to_vtk(connectivity, deep=0))
    data.SetLines(lines)
    return data, (xyz, offsets, connectivity)  # the numpy arrays must outlive the polydata


def time_filter(source, configure):
    """Best wall time and best CPU time (all threads: the steadier figure on a shared machine)
    of a fresh filter's UpdatePipeline, and the number of fibers it kept."""
    best, cpu, selected = float("inf"), float("inf"), None
    for _ in range(args.rounds):
        selection = simple.DTIFiberSelection(Input=source)
        configure(selection)
        start, start_cpu = time.perf_counter(), time.process_time()
        selection.UpdatePipeline()
        best = min(best, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
        selected = selection.GetDataInformation().GetNumberOfCells()
        simple.Delete(selection)
    return best, cpu, selected


def box(role, lo, length):
    def configure(selection):
        setattr(selection, role, "Box")
        getattr(selection, role).Position = lo
        getattr(selection, role).Length = length
    return configure


def sphere(center, radius):
    def configure(selection):
        selection.IncludeRegion = "Sphere"
        selection.IncludeRegion.Center = center
        selection.IncludeRegion.Radius = radius
    return configure


def plane(selection):
    selection.IncludeRegion = "Plane"
    selection.IncludeRegion.Origin = [20, 0, 0]
    selection.IncludeRegion.Normal = [1, 0.1, 0]


def benchmark_filter():
    start = time.perf_counter()
    data, keep_alive = synthetic(args.fibers, args.points)
    print("synthetic input: %d fibers x %d points (float32), made in %.1f s"
          % (args.fibers, args.points, time.perf_counter() - start))
    source = simple.PVTrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    source.UpdatePipeline()
    cases = [("defaults (no region)", lambda s: None),
             ("include box 10 mm", box("IncludeRegion", [-5, -5, -5], [10, 10, 10])),
             ("exclude box 10 mm", box("ExcludeRegion", [-5, -5, -5], [10, 10, 10])),
             ("include sphere r 10 mm", sphere([0, 0, 0], 10)),
             ("include plane", plane)]
    print("\n| case | threads | selected | best wall s | fibers/s | best CPU s (all threads) |")
    print("|---|---|---|---|---|---|")
    for name, configure in cases:
        seconds, cpu, selected = time_filter(source, configure)
        print("| %s | %d | %d | %.3f | %.3g | %.3f |" % (name, args.threads, selected, seconds,
                                                        args.fibers / seconds, cpu))
    simple.Delete(source)
    del keep_alive


def mrtrix_sphere(center, radius, tck=TCK):
    """tckedit -include on a .tck (the in-vivo one by default): (count, best seconds), or None
    without MRtrix3."""
    if not shutil.which("tckedit"):
        print("tckedit not found: MRtrix3 comparison skipped")
        return None
    out = os.path.join(tempfile.mkdtemp(), "out.tck")
    best = float("inf")
    for _ in range(args.rounds):
        start = time.perf_counter()
        subprocess.run(["tckedit", tck, out, "-force", "-quiet", "-nthreads", str(args.threads),
                        "-include", ",".join("%.6f" % c for c in list(center) + [radius])],
                       check=True)
        best = min(best, time.perf_counter() - start)
    count = int(subprocess.run(["tckinfo", out, "-count"], check=True, capture_output=True,
                               text=True).stdout.split("actual count in file:")[1].split()[0])
    return count, best


def benchmark_thin_sphere():
    """Segments against vertices: 2000 straight fibers of 2 mm steps (vertices at odd x), a
    sphere of radius 0.5 mm centred on x = 0, between two vertices of every fiber; written as
    .tck (DTI Tractogram Writer) for tckedit."""
    rng = np.random.default_rng(3)
    xs = np.arange(-19.0, 20.0, 2.0)
    yz = rng.uniform(-1.0, 1.0, size=(2000, 2))
    xyz = np.concatenate([np.stack([xs, np.full_like(xs, y), np.full_like(xs, z)], axis=1)
                          for y, z in yz]).astype(np.float32)
    data = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(xyz, deep=1))
    data.SetPoints(p)
    lines = vtkCellArray()
    lines.SetData(numpy_to_vtk(np.arange(0, len(xyz) + 1, len(xs), dtype=np.int64), deep=1),
                  numpy_to_vtk(np.arange(len(xyz), dtype=np.int64), deep=1))
    data.SetLines(lines)
    source = simple.PVTrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    path = os.path.join(tempfile.mkdtemp(), "two-mm-steps.tck")
    simple.SaveData(path, proxy=source)
    inside = int(np.count_nonzero(np.hypot(yz[:, 0], yz[:, 1]) <= 0.5))
    _, _, selected = time_filter(source, sphere([0, 0, 0], 0.5))
    peer = mrtrix_sphere([0, 0, 0], 0.5, path)
    print("\n2 mm steps past a sphere of radius 0.5 mm (no vertex inside): %d fibers pass "
          "through it; DTI Fiber Selection keeps %d, MRtrix3 tckedit -include keeps %s"
          % (inside, selected, peer[0] if peer else "-"))
    simple.Delete(source)


def benchmark_mrtrix():
    reader = simple.DTITractogramReader(FileName=TCK)
    reader.UpdatePipeline()
    info = reader.GetDataInformation()
    bounds = np.array(info.GetBounds())
    center = 0.5 * (bounds[0::2] + bounds[1::2])
    print("\nIn-vivo .tck (%d streamlines), include sphere at the centre of its bounds"
          % info.GetNumberOfCells())
    print("| radius mm | DTI Fiber Selection | best s | MRtrix3 tckedit | best s |")
    print("|---|---|---|---|---|")
    for radius in (1.0, 3.0, 10.0):
        seconds, _, selected = time_filter(reader, sphere(list(center), radius))
        peer = mrtrix_sphere(center, radius)
        print("| %.0f | %d | %.3f | %s | %s |" % (radius, selected, seconds,
                                                 peer[0] if peer else "-",
                                                 "%.3f" % peer[1] if peer else "-"))
    simple.Delete(reader)


print("DTI Fiber Selection benchmark, %s, %d threads" % (time.strftime("%Y-%m-%d %H:%M UTC",
                                                                    time.gmtime()), args.threads))
benchmark_filter()
if args.core:
    sys.stdout.flush()
    subprocess.run([args.core, str(args.fibers)], check=True)
benchmark_mrtrix()
benchmark_thin_sphere()
