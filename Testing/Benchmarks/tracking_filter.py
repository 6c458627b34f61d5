#!/usr/bin/python3
"""What the user runs: the DTI Fiber Tracking filter at its defaults, through pvpython, on the
peers' fields and seeds, beside the core (BenchTracking), Teem `tend fiber` rk4, MRtrix3
`tckgen -algorithm Tensor_Det -rk4` and DIPY EuDX, all in one run, rounds interleaved.

Usage (from the top of the tree, after building; under Debian's /usr/bin/python3):
    /usr/bin/python3 Testing/Benchmarks/tracking_filter.py [--build build]
        [--before /tmp/baseline-lib/paraview-5.11/plugins/DTIFibers/DTIFibers.so]
        [--before-core /tmp/baseline-bin/BenchTracking] [--rounds 5] [--repeat 5]
Prints Markdown (the table and the targets) for docs/tracking-accuracy.md's headline.

Fields (step 0.5 mm, RK4, FA stop 0.1, no angle stop for the peers):
- circles: tracking_benchmark.py's (64 x 64 x 8 voxels of 1 mm, 1000 seeds at radii 2-28 mm,
  60 mm each way); error = distance to the exact circle through the seed;
- helix: the Helix phantom's formula (docs/phantom.md: e1 = (r phi + c z) / sqrt(r^2 + c^2),
  pitch 40 mm a turn), 64 x 64 x 64 voxels of 1 mm, 1000 seeds at radii 6-28 mm (z = 0,
  golden-angle azimuths), 40 mm each way (every fiber stays inside the volume); error = distance
  to the exact helix through the seed (radial offset, and the offset along the cylinder
  perpendicular to the helix: exact to first order in the error).

The filter: a fresh DTIFiberTracking for every timed run, the volume as Input (a
TrivialProducer of a vtkImageData with the 9-component tensors, updated before the clock
starts), the 1000 seeds as a Seed Source (a polydata of points), UpdatePipeline() timed; only
StepUnit (Millimetres), StepSize (0.5), MaximumLength and StoppingThreshold (0.1) set, every
other property (the output arrays included) at its default; 2 threads (vtkSMPTools STDThread).
Each build runs in its own pvpython child per round (its folder on LD_LIBRARY_PATH), so the
before plugin and ours share the machine's state round by round.
Teem: the whole run minus a one-seed run (start-up, reading, ASCII output of one fiber), 1
thread. MRtrix3: tracking_peers.mrtrix's timing workload (an annulus mask at the seeds' radii,
minus a one-seed run), 2 threads; its errors from the run on the same 1000 seeds. DIPY: in the
process around LocalTracking, 1 thread (Euler: a reference, not a target).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import tracking_benchmark as tb  # noqa: E402
import tracking_peers as tp  # noqa: E402

STEP = 0.5
FA_STOP = 0.1
HELIX_PITCH = 40.0  # mm a turn, the phantom's default
LENGTH = {"circles": 60.0, "helix": 40.0}
RADII = {"circles": (2.0, 28.0), "helix": (6.0, 28.0)}


def helix_field():
    """(n, origin, spacing, d) of the Helix phantom's formula on a 64^3 grid of 1 mm."""
    n = (64, 64, 64)
    o = np.array([-31.5, -31.5, -31.5])
    k, j, i = np.meshgrid(np.arange(n[2]), np.arange(n[1]), np.arange(n[0]), indexing="ij")
    x, y = o[0] + i, o[1] + j
    r = np.hypot(x, y)
    r0 = 0.5 * np.sqrt(2.0)
    c = HELIX_PITCH / (2 * np.pi)
    l1, l2 = 1.7e-3, 0.3e-3
    safe = np.maximum(r, 1e-30)
    norm = np.sqrt(r * r + c * c)
    e = np.stack([-y / safe * r / norm, x / safe * r / norm, c / norm + 0 * r], axis=-1)
    d = (l2 * np.broadcast_to(np.eye(3), x.shape + (3, 3)) +
         (l1 - l2) * e[..., :, None] * e[..., None, :])
    d = np.array(d)
    d[r <= r0] = np.eye(3) * (l1 + 2 * l2) / 3
    return n, o, (1.0, 1.0, 1.0), d


def field_of(name):
    if name == "circles":
        n, o, d = tb.circle_field()
        return n, o, (1.0, 1.0, 1.0), d
    return helix_field()


def seeds_of(name, count=1000):
    inner, outer = RADII[name]
    g = np.pi * (3 - np.sqrt(5))
    i = np.arange(count)
    r = inner + (outer - inner) * i / (count - 1)
    return np.stack([r * np.cos(g * i), r * np.sin(g * i), 0 * r], axis=1)


def errors_of(name, lines, seeds):
    """Mean and max distance of every point to the exact curve through its fiber's seed."""
    if name == "circles":
        return tb.circle_errors(lines, seeds)
    c = HELIX_PITCH / (2 * np.pi)
    out = []
    for line, seed in zip(lines, seeds):
        if seed is None or len(line) == 0:
            continue
        p = np.asarray(line, dtype=float)
        r0, phi0 = np.hypot(seed[0], seed[1]), np.arctan2(seed[1], seed[0])
        theta = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
        at = np.argmin(np.linalg.norm(p - seed, axis=1))  # the seed's point: its turn
        theta += 2 * np.pi * np.round((phi0 - theta[at]) / (2 * np.pi))
        dz = p[:, 2] - seed[2] - c * (theta - phi0)
        out.append(np.hypot(np.hypot(p[:, 0], p[:, 1]) - r0, dz * r0 / np.hypot(r0, c)))
    out = np.concatenate(out)
    return out.mean(), out.max()


# ---- the filter, in a pvpython child ------------------------------------------------------

def child(a):
    from paraview import simple
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints, vtkSMPTools
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData, vtkPolyData
    vtkSMPTools.SetBackend("STDThread")
    vtkSMPTools.Initialize(a.threads)
    ns = {"__name__": "dti"}
    simple.LoadPlugin(a.plugin, remote=False, ns=ns)
    n, o, spacing, d = field_of(a.field)
    image = vtkImageData()
    image.SetDimensions(*n)
    image.SetOrigin(*o)
    image.SetSpacing(*spacing)
    tensors = numpy_support.numpy_to_vtk(np.ascontiguousarray(d.reshape(-1, 9)), deep=1)
    tensors.SetName("Tensors")
    image.GetPointData().SetTensors(tensors)
    seed_points = seeds_of(a.field)
    seeds = vtkPolyData()
    points = vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(seed_points, deep=1))
    seeds.SetPoints(points)
    verts = vtkCellArray()
    for s in range(len(seed_points)):
        verts.InsertNextCell(1)
        verts.InsertCellPoint(s)
    seeds.SetVerts(verts)
    volume, seed_source = simple.TrivialProducer(), simple.TrivialProducer()
    volume.GetClientSideObject().SetOutput(image)
    seed_source.GetClientSideObject().SetOutput(seeds)
    volume.UpdatePipeline()
    seed_source.UpdatePipeline()
    result = {"plugin": a.plugin, "field": a.field, "seconds": [], "cpu": []}
    for r in range(a.repeat + 1):  # the first run warms up (page cache, plugin's first use)
        tracking = ns["DTIFiberTracking"](Input=volume, SeedSource=seed_source)
        tracking.StepUnit = "Millimetres"
        tracking.StepSize = STEP
        tracking.MaximumLength = LENGTH[a.field]
        tracking.StoppingThreshold = FA_STOP
        cpu, start = time.process_time(), time.perf_counter()
        tracking.UpdatePipeline()
        seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
        if r > 0:
            result["seconds"].append(seconds)
            result["cpu"].append(cpu)
        if r == 0:
            out = tracking.GetClientSideObject().GetOutputDataObject(0)
            pts = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(float)
            lines = out.GetLines()
            offsets = numpy_support.vtk_to_numpy(lines.GetOffsetsArray()).astype(np.int64)
            conn = numpy_support.vtk_to_numpy(lines.GetConnectivityArray()).astype(np.int64)
            fibers = [pts[conn[offsets[f]:offsets[f + 1]]] for f in range(len(offsets) - 1)]
            # One fiber per seed in seed order (the filter's documented order); a seed that
            # gave no fiber would shift this, so the count is checked.
            if len(fibers) != len(seed_points):
                raise RuntimeError("%d fibers for %d seeds" % (len(fibers), len(seed_points)))
            mean, worst = errors_of(a.field, fibers, list(seed_points))
            pd = out.GetPointData()
            result.update(points=out.GetNumberOfPoints(), fibers=len(fibers),
                          mean_error_mm=mean, max_error_mm=worst,
                          point_type=out.GetPoints().GetData().GetDataTypeAsString(),
                          arrays=["%s(%d %s)" % (pd.GetArrayName(i),
                                                 pd.GetArray(i).GetNumberOfComponents(),
                                                 pd.GetArray(i).GetDataTypeAsString())
                                  for i in range(pd.GetNumberOfArrays())],
                          bytes_per_point=out.GetActualMemorySize() * 1024.0 /
                          max(out.GetNumberOfPoints(), 1))
        simple.Delete(tracking)
    print("RESULT " + json.dumps(result))
    sys.stdout.flush()


def run_filter(plugin, field, repeat, threads):
    env = dict(os.environ)
    lib = os.path.dirname(os.path.abspath(plugin))
    if env.get("LD_LIBRARY_PATH"):
        lib += ":" + env["LD_LIBRARY_PATH"]
    env["LD_LIBRARY_PATH"] = lib
    pvpython = os.environ.get("PVPYTHON", "/usr/bin/pvpython")
    out = subprocess.run([pvpython, os.path.abspath(__file__),
                          "--child", "--plugin", plugin, "--field", field, "--repeat",
                          str(repeat), "--threads", str(threads)],
                         env=env, capture_output=True, text=True)
    lines = [l for l in out.stdout.splitlines() if l.startswith("RESULT ")]
    if out.returncode or not lines:
        raise RuntimeError("filter child failed (%s, %s):\n%s" % (plugin, field,
                                                                  out.stderr[-3000:]))
    r = json.loads(lines[-1][len("RESULT "):])
    r["warnings"] = [l for l in out.stderr.splitlines() if "Warning" in l or "ERROR" in l][:3]
    return r


# ---- the core and the peers -----------------------------------------------------------------

def core_rate(bench, repeat):
    out = subprocess.run([bench, "--only", "rk4", str(STEP), "2", "--repeat", str(repeat)],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    head, row = out[0].split(","), out[1].split(",")
    r = dict(zip(head, row))
    return dict(rate=float(r["points_per_s"]), cpu_rate=float(r["points_per_cpu_s"]),
                mean_error_mm=float(r["mean_error_mm"]), max_error_mm=float(r["max_error_mm"]))


def teem_round(folder, field):
    """One interleaved Teem rk4 measurement: (points/s, points per CPU s)."""
    full = tb.teem_run(folder, "rk4", STEP, "seeds.nrrd", "out.vtk", LENGTH[field])
    one = tb.teem_run(folder, "rk4", STEP, "seed1.nrrd", "one.vtk", LENGTH[field])
    points = len(tb.read_limn_vtk(os.path.join(folder, "out.vtk"))[0])
    return points / max(full[0] - one[0], 1e-9), points / max(full[1] - one[1], 1e-9), points


def teem_errors(folder, field, seed_points):
    pts, lines = tb.read_limn_vtk(os.path.join(folder, "out.vtk"))
    return errors_of(field, [pts[l] for l in lines], list(seed_points))


def mrtrix_cmd(folder, step, length, out, seeding):
    return (["tckgen", "-algorithm", "Tensor_Det", "dwi.nii", "-grad", "grad.b", out, "-force",
             "-quiet", "-nthreads", "2", "-step", str(step), "-angle", "89", "-cutoff",
             str(FA_STOP), "-minlength", "0", "-maxlength", str(2 * length), "-rk4"] + seeding)


def mrtrix_round(folder, field, count):
    """tracking_peers.mrtrix's timing workload once: the annulus mask minus one seed."""
    import nibabel as nib

    def points(out):
        return sum(len(l) for l in nib.streamlines.load(os.path.join(folder, out)).streamlines)
    full = tb.timed_run(mrtrix_cmd(folder, STEP, LENGTH[field], "timed.tck",
                                   ["-seed_grid_per_voxel", "annulus.nii", "1"]), folder)
    one = tb.timed_run(mrtrix_cmd(folder, STEP, LENGTH[field], "one.tck",
                                  tp.seed_options(folder, [count // 2])), folder)
    n = points("timed.tck") - points("one.tck")
    return n / max(full[0] - one[0], 1e-9), n / max(full[1] - one[1], 1e-9), n


def spread(values, fmt="%.3g"):
    values = list(values)
    if not values:
        return "n/a"
    return (fmt + " (" + fmt + "-" + fmt + ")") % (statistics.median(values), min(values),
                                                   max(values))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--plugin", help="our plugin (default: the build's)")
    parser.add_argument("--before", help="the plugin before the rework (the 'before' column)")
    parser.add_argument("--before-core", help="BenchTracking before the rework")
    parser.add_argument("--field", action="append", choices=sorted(LENGTH))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repeat", type=int, default=5, help="timed filter runs per child")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--no-dipy", action="store_true")
    parser.add_argument("--child", action="store_true")
    a = parser.parse_args()
    if a.child:
        a.field = a.field[0]
        child(a)
        return
    plugin = a.plugin or open(os.path.join(a.build, "DTIFibersPluginPath.txt")).read().strip()
    fields = a.field or ["circles", "helix"]
    builds = [("ours", plugin)] + ([("before", a.before)] if a.before else [])
    cores = [("ours", os.path.join(a.build, "bin", "BenchTracking"))] + (
        [("before", a.before_core)] if a.before_core else [])
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    rows = {}  # (field, column) -> list of per-round dicts

    def add(field, column, **r):
        rows.setdefault((field, column), []).append(r)
        print("%s %s: %s" % (field, column, ", ".join(
            "%s %.4g" % kv if isinstance(kv[1], float) else "%s %s" % kv for kv in r.items())),
            flush=True)
    errors, folders, info = {}, {}, {}
    with tempfile.TemporaryDirectory() as top:
        for f in fields:  # inputs and the peers' accuracy runs (once)
            folder = folders[f] = os.path.join(top, f)
            os.makedirs(folder)
            field, seed_points = field_of(f), seeds_of(f)
            tb.write_teem_inputs(folder, seed_points, field)
            tp.write_inputs(folder, field, seed_points)
            info[f] = tp.write_timing_mask(folder, *RADII[f])
            teem_round(folder, f)
            errors[(f, "Teem rk4")] = teem_errors(folder, f, seed_points)
            subprocess.run(mrtrix_cmd(folder, STEP, LENGTH[f], "all.tck",
                                      tp.seed_options(folder, range(len(seed_points))) +
                                      ["-output_seeds", "all.tck.seeds"]),
                           cwd=folder, check=True, capture_output=True)
            import nibabel as nib
            lines = list(nib.streamlines.load(os.path.join(folder, "all.tck")).streamlines)
            s = tp.read_output_seeds(os.path.join(folder, "all.tck.seeds"))
            errors[(f, "MRtrix3 Tensor_Det rk4")] = errors_of(
                f, lines, [s.get(i) for i in range(len(lines))])
        for rnd in range(a.rounds):
            for f in fields:
                for label, p in builds:
                    r = run_filter(p, f, a.repeat, a.threads)
                    add(f, "filter " + label, rate=r["points"] / statistics.median(r["seconds"]),
                        cpu_rate=r["points"] / statistics.median(r["cpu"]),
                        mean=r["mean_error_mm"], worst=r["max_error_mm"], points=r["points"],
                        bpp=r["bytes_per_point"], arrays=" ".join(r["arrays"]),
                        ptype=r["point_type"], warnings=" | ".join(r["warnings"]))
                if f == "circles":  # BenchTracking's field is the circles
                    for label, bench in cores:
                        c = core_rate(bench, a.repeat)
                        add(f, "core " + label, rate=c["rate"], cpu_rate=c["cpu_rate"],
                            mean=c["mean_error_mm"], worst=c["max_error_mm"])
                rate, cpu_rate, n = teem_round(folders[f], f)
                add(f, "Teem rk4", rate=rate, cpu_rate=cpu_rate, points=n)
                rate, cpu_rate, n = mrtrix_round(folders[f], f, 1000)
                add(f, "MRtrix3 Tensor_Det rk4", rate=rate, cpu_rate=cpu_rate, points=n)
                if not a.no_dipy:
                    try:
                        lines, s, secs, cpu = tp.dipy_eudx(field_of(f), seeds_of(f), STEP,
                                                           LENGTH[f], 1)
                    except ImportError:
                        a.no_dipy = True
                    else:
                        n = sum(len(l) for l in lines)
                        mean, worst = errors_of(f, lines, s)
                        add(f, "DIPY EuDX (Euler)", rate=n / secs, cpu_rate=n / cpu, mean=mean,
                            worst=worst, points=n)
    report(rows, errors, fields, started, a, info)


def report(rows, errors, fields, started, a, info):
    import platform
    print("\n## Filter at its defaults against the core and the peers\n")
    print("Run %s to %s, %s; load average %.1f at the end; %d rounds interleaved, medians "
          "(range over rounds) of per-round rates; each filter round the median of %d fresh "
          "filters. MRtrix3 timing seeds: %s." % (
              started, time.strftime("%H:%M UTC", time.gmtime()), tb.machine(),
              os.getloadavg()[0], a.rounds, a.repeat,
              ", ".join("%s %d" % kv for kv in info.items())))
    for f in fields:
        print("\n### %s (step %g mm, RK4, FA stop %g, %g mm each way, 1000 seeds)\n" % (
            f, STEP, FA_STOP, LENGTH[f]))
        print("| column | threads | points/s, median (range) | points per CPU s | mean error (mm) "
              "| max error (mm) | filter ours / this (per round) |")
        print("|---|---|---|---|---|---|---|")
        ours = rows.get((f, "filter ours"), [])
        for (field, column), rs in rows.items():
            if field != f:
                continue
            mean, worst = (rs[0]["mean"], rs[0]["worst"]) if "mean" in rs[0] else errors.get(
                (f, column), (float("nan"), float("nan")))
            threads = 1 if column.startswith(("Teem", "DIPY")) else 2
            ratio = [o["rate"] / r["rate"] for o, r in zip(ours, rs)]
            print("| %s | %d | %s | %s | %.2e | %.2e | %s |" % (
                column, threads, spread(r["rate"] for r in rs), spread(r["cpu_rate"] for r in rs),
                mean, worst, "" if column == "filter ours" else spread(ratio, "%.2f")))
        for column, rs in rows.items():
            if column[0] == f and column[1].startswith("filter"):
                print("\n%s output: %s points, %s, %.1f bytes/point; arrays %s%s" % (
                    column[1], rs[0]["points"], rs[0]["ptype"], rs[0]["bpp"], rs[0]["arrays"],
                    "; stderr: " + rs[0]["warnings"] if rs[0]["warnings"] else ""))
        print()
        for peer, target in (("Teem rk4", 10.0), ("MRtrix3 Tensor_Det rk4", 15.0)):
            rs = rows.get((f, peer))
            if not (ours and rs):
                continue
            pm, pw = errors[(f, peer)]
            ratio = [o["rate"] / r["rate"] for o, r in zip(ours, rs)]
            med = statistics.median(ratio)
            # "no larger error", within the float32 output's rounding (1e-6 mm at 28 mm) and
            # Teem's 6-digit ASCII (3e-5 mm): 1% of the mean.
            ok_err = ours[0]["mean"] <= pm * 1.01 and ours[0]["worst"] <= pw * 1.01
            # CPU-normalised: every thread a core of its own (2 x points per CPU s for the
            # filter and MRtrix3's 2 threads, 1 x for Teem).
            cpu = (a.threads * statistics.median(o["cpu_rate"] for o in ours) /
                   ((1 if peer.startswith("Teem") else 2) *
                    statistics.median(r["cpu_rate"] for r in rs)))
            print("- filter / %s: **%.1fx** (rounds %.1f-%.1f; CPU-normalised %.1fx), target "
                  ">= %gx; error %.2e / %.2e mm against %.2e / %.2e (mean / max): %s error; "
                  "**%s**" % (
                      peer, med, min(ratio), max(ratio), cpu, target, ours[0]["mean"],
                      ours[0]["worst"], pm, pw, "no larger" if ok_err else "LARGER",
                      "met" if med >= target and ok_err else "not met"))
        core = rows.get((f, "core ours"))
        if ours and core:
            ratio = [c["rate"] / o["rate"] for o, c in zip(ours, core)]
            cpu = (statistics.median(c["cpu_rate"] for c in core) /
                   statistics.median(o["cpu_rate"] for o in ours))
            print("- core / filter (2 threads, same field, seeds, step): **%.2fx** (rounds "
                  "%.2f-%.2f; per CPU s %.2fx), target <= 1.3x: **%s**" % (
                      statistics.median(ratio), min(ratio), max(ratio), cpu,
                      "met" if statistics.median(ratio) <= 1.3 else "not met"))
        before = rows.get((f, "filter before"))
        if ours and before:
            ratio = [o["rate"] / b["rate"] for o, b in zip(ours, before)]
            print("- filter ours / filter before: %.2fx (rounds %.2f-%.2f)" % (
                statistics.median(ratio), min(ratio), max(ratio)))
    print("\n(%s)" % platform.platform())


if __name__ == "__main__":
    main()
