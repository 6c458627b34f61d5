#!/usr/bin/python3
"""Error against run time of fiber tracking: our integrators (build/bin/BenchTracking) and Teem's
`tend fiber` (euler, midpoint = RK2, rk4) on the same field, seeds and steps.

Usage (from the top of the tree, after building):
    /usr/bin/python3 Testing/Benchmarks/tracking_benchmark.py [--build build] [--repeat 5]
Writes docs/tracking-accuracy.md (tables) and docs/tracking-accuracy.png (log-log plot).

Fields: the Circles phantom of the tracking targets (64 x 64 x 8 voxels of 1 mm, eigenvalues 1.7, 0.3, 0.3
e-3 mm^2/s, isotropic within 0.707 mm of the axis), 1000 seeds at radii 2-28 mm (z = 0,
golden-angle azimuths), 60 mm each way, FA stop 0.1. Error: distance of every fiber point to
the exact circle through its seed (mean and max over all points). And BenchTracking's ellipse
field (curvature varying 64x along each fiber; closed form and on 0.25 / 1 mm grids), where the
adaptive method is compared with every fixed step at equal error (mean distance per mm of fiber)
by CPU time per mm, and its tolerance is checked against the achieved error of every fiber.
"""
import argparse
import csv
import io
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from tracking_report_template import KEPT_BEGIN, KEPT_END, REPORT

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STEPS = [2.0, 1.0, 0.5, 0.25, 0.125]


def circle_field():
    """The Circles phantom's voxel tensors (same formula as Filters/Core/DTIPhantom.cxx)."""
    n = (64, 64, 8)
    o = np.array([-31.5, -31.5, -3.5])
    k, j, i = np.meshgrid(np.arange(n[2]), np.arange(n[1]), np.arange(n[0]), indexing="ij")
    x, y = o[0] + i, o[1] + j
    r = np.hypot(x, y)
    r0 = 0.5 * np.sqrt(2.0)
    l1, l2 = 1.7e-3, 0.3e-3
    safe = np.maximum(r, 1e-30)
    px, py = np.where(r > r0, -y / safe, 0), np.where(r > r0, x / safe, 0)
    d = np.zeros(x.shape + (3, 3))
    for a in range(3):
        d[..., a, a] = l2
    d[..., 0, 0] += (l1 - l2) * px * px
    d[..., 0, 1] += (l1 - l2) * px * py
    d[..., 1, 0] += (l1 - l2) * px * py
    d[..., 1, 1] += (l1 - l2) * py * py
    d[r <= r0] = np.eye(3) * (l1 + 2 * l2) / 3
    return n, o, d


def seeds(count=1000):
    g = np.pi * (3 - np.sqrt(5))
    i = np.arange(count)
    r = 2 + 26 * i / (count - 1)
    return np.stack([r * np.cos(g * i), r * np.sin(g * i), 0 * i], axis=1), r


def write_teem_inputs(folder, seed_points, field=None):
    """field: (n, origin, spacing, d) as in tracking_peers.py; default the circles."""
    if field is None:
        n, o, d = circle_field()
        spacing = (1.0, 1.0, 1.0)
    else:
        n, o, spacing, d = field
    values = np.stack([np.ones(d.shape[:3]), d[..., 0, 0], d[..., 0, 1], d[..., 0, 2],
                       d[..., 1, 1], d[..., 1, 2], d[..., 2, 2]], axis=-1).astype(np.float32)
    # NRRD: voxel centre i sits at space origin + i * space direction (node-centred), the same
    # convention as vtkImageData points: checked by the errors below (a half-voxel offset would
    # cost ~0.5 mm).
    header = ("NRRD0004\ntype: float\ndimension: 4\nspace: right-anterior-superior\n"
              "sizes: 7 %d %d %d\nspace directions: none (%r,0,0) (0,%r,0) (0,0,%r)\n"
              "kinds: 3D-masked-symmetric-matrix domain domain domain\nendian: little\n"
              "encoding: raw\nspace origin: (%r,%r,%r)\n\n"
              % (tuple(n) + tuple(float(x) for x in spacing) + tuple(float(x) for x in o)))
    with open(os.path.join(folder, "circle.nrrd"), "wb") as f:
        f.write(header.encode() + values.tobytes())
    for name, pts in (("seeds.nrrd", seed_points), ("seed1.nrrd", seed_points[500:501])):
        with open(os.path.join(folder, name), "w") as f:
            f.write("NRRD0004\ntype: double\ndimension: 2\nsizes: 3 %d\nencoding: ascii\n\n"
                    % len(pts))
            f.write("\n".join("%.17g %.17g %.17g" % tuple(p) for p in pts) + "\n")


def read_limn_vtk(path):
    """Points and polylines of Teem's ASCII limnPolyData .vtk output."""
    with open(path) as f:
        tokens = f.read().split()
    at = tokens.index("POINTS")
    count = int(tokens[at + 1])
    pts = np.array(tokens[at + 3: at + 3 + 3 * count], dtype=float).reshape(-1, 3)
    at = tokens.index("LINES")
    cells, size = int(tokens[at + 1]), int(tokens[at + 2])
    flat = np.array(tokens[at + 3: at + 3 + size], dtype=np.int64)
    lines, k = [], 0
    for _ in range(cells):
        m = flat[k]
        lines.append(flat[k + 1: k + 1 + m])
        k += m + 1
    return pts, lines


def child_cpu():
    """CPU seconds (user + system) of the finished children so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed_run(cmd, cwd):
    """(wall seconds, CPU seconds) of one subprocess run."""
    cpu, start = child_cpu(), time.perf_counter()
    subprocess.run(cmd, cwd=cwd, check=True, capture_output=True)
    return time.perf_counter() - start, child_cpu() - cpu


def medians(runs):
    runs = list(runs)
    return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)


def teem_run(folder, method, step, seed_file, out, length=60):
    return timed_run(["teem-tend", "fiber", "-i", "circle.nrrd", "-ns", seed_file, "-wsp", "-ap",
                      "-n", method, "-k", "tent", "-step", str(step), "-stop",
                      "aniso:fa,0.1", "len:%g" % length, "steps:100000", "-o", out], folder)


def teem(method, step, folder, repeat, seed_radii):
    def run(seed_file, out):
        return teem_run(folder, method, step, seed_file, out)
    full, full_cpu = medians(run("seeds.nrrd", "out.vtk") for _ in range(repeat))
    one, one_cpu = medians(run("seed1.nrrd", "one.vtk") for _ in range(repeat))
    pts, lines = read_limn_vtk(os.path.join(folder, "out.vtk"))
    errors = []
    # limnPolyData keeps the seed order; one line per seed.
    for line, r0 in zip(lines, seed_radii):
        p = pts[line]
        errors.append(np.hypot(np.hypot(p[:, 0], p[:, 1]) - r0, p[:, 2]))
    errors = np.concatenate(errors)
    seconds = max(full - one, 1e-9)
    cpu = max(full_cpu - one_cpu, 1e-9)
    return dict(field="grid1mm", method="teem-" + method, step_mm=step, threads=1,
                seconds=seconds, points=len(pts), points_per_s=len(pts) / seconds,
                points_per_cpu_s=len(pts) / cpu,
                mean_error_mm=errors.mean(), max_error_mm=errors.max(), lines=len(lines))


# Peers' steps: tckgen Tensor_Det fits a tensor to 61 interpolated signals at every stage
# (~15 s for 1000 seeds at 0.5 mm with -rk4 here), so its finest steps are left out.
PEER_STEPS = {"Tensor_Det": [2.0, 1.0, 0.5], "FACT": STEPS, "dipy": STEPS}


def circle_errors(lines, seeds):
    errors = []
    for line, seed in zip(lines, seeds):
        if seed is None:
            continue
        p = np.asarray(line, dtype=float)
        errors.append(np.hypot(np.hypot(p[:, 0], p[:, 1]) - np.hypot(seed[0], seed[1]),
                               p[:, 2] - seed[2]))
    errors = np.concatenate(errors)
    return errors.mean(), errors.max()


def peer_row(method, step, threads, lines, seeds, seconds, cpu, timed_points):
    mean, worst = circle_errors(lines, seeds)
    return dict(field="grid1mm", method=method, step_mm=step, threads=threads, seconds=seconds,
                points=sum(len(l) for l in lines), points_per_s=timed_points / seconds,
                points_per_cpu_s=timed_points / cpu,
                mm=timed_points * step, mean_error_mm=mean, max_error_mm=worst,
                lines=len(lines))


def mrtrix_and_dipy(folder, seed_points, repeat):
    import tracking_peers as tp
    n, o, d = circle_field()
    field = (n, o, (1.0, 1.0, 1.0), d)
    tp.write_inputs(folder, field, seed_points)
    tp.write_timing_mask(folder, 2.0, 28.0)
    rows = []
    for label, algorithm, rk4 in (("mrtrix-tensor_det", "Tensor_Det", False),
                                  ("mrtrix-tensor_det-rk4", "Tensor_Det", True),
                                  ("mrtrix-fact", "FACT", False)):
        for step in PEER_STEPS[algorithm]:
            lines, seeds, seconds, cpu, points = tp.mrtrix(folder, algorithm, rk4, step, 60,
                                                           repeat, timed_run)
            rows.append(peer_row(label, step, 2, lines, seeds, seconds, cpu, points))
            print_row(rows[-1])
    for step in PEER_STEPS["dipy"]:
        lines, seeds, seconds, cpu = tp.dipy_eudx(field, seed_points, step, 60, repeat)
        rows.append(peer_row("dipy-eudx", step, 1, lines, seeds, seconds, cpu,
                             sum(len(l) for l in lines)))
        print_row(rows[-1])
    return rows


def conventions_check(folder):
    """Every peer on the straight oblique bundle (tracking_peers.oblique_field): distance of
    its points to the exact line through the seed."""
    import tracking_peers as tp
    field, seed_points = tp.oblique_field(), tp.oblique_seeds()
    tp.write_inputs(folder, field, seed_points)
    write_teem_inputs(folder, seed_points, field)
    rows = []
    teem_run(folder, "rk4", 0.5, "seeds.nrrd", "out.vtk", length=20)
    pts, lines = read_limn_vtk(os.path.join(folder, "out.vtk"))
    rows.append(("teem-rk4", len(lines)) + tp.line_errors([pts[l] for l in lines], seed_points))
    for label, algorithm, rk4 in (("mrtrix-tensor_det", "Tensor_Det", False),
                                  ("mrtrix-tensor_det-rk4", "Tensor_Det", True),
                                  ("mrtrix-fact", "FACT", False)):
        lines, seeds, _, _, _ = tp.mrtrix(folder, algorithm, rk4, 0.5, 20, 1, timed_run,
                                          timed=False)
        rows.append((label, len(lines)) + tp.line_errors(lines, seeds))
    lines, seeds, _, _ = tp.dipy_eudx(field, seed_points, 0.5, 20, 1)
    rows.append(("dipy-eudx", len(lines)) + tp.line_errors(lines, seeds))
    for r in rows:
        print("conventions %s: %d fibers, mean %.2e max %.2e mm, %.0f%% through the seed" % (
            r[0], r[1], r[2], r[3], 100 * r[4]))
    return rows


def print_row(r):
    print("%s %g: %.3g points/s, mean %.2e max %.2e (%d lines)" % (
        r["method"], r["step_mm"], r["points_per_s"], r["mean_error_mm"], r["max_error_mm"],
        r["lines"]))


def ours(build, repeat):
    out = subprocess.run([os.path.join(build, "bin", "BenchTracking"), "--repeat", str(repeat)],
                         check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    for r in rows:
        for k in r:
            if k not in ("field", "method"):
                r[k] = float(r[k])
    return rows


def machine():
    cpu = "unknown CPU"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return "%s, %d logical CPUs, %s" % (cpu, os.cpu_count(), platform.platform())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--peer-repeat", type=int, default=3,
                        help="repetitions of each MRtrix3 / DIPY run (they are slow)")
    a = parser.parse_args()
    seed_points, seed_radii = seeds()
    rows = ours(a.build, a.repeat)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    peers = []
    with tempfile.TemporaryDirectory() as folder:
        write_teem_inputs(folder, seed_points)
        for method in ("euler", "midpoint", "rk4"):
            for step in STEPS:
                peers.append(teem(method, step, folder, a.repeat, seed_radii))
                print_row(peers[-1])
        peers += mrtrix_and_dipy(folder, seed_points, a.peer_repeat)
    with tempfile.TemporaryDirectory() as folder:
        check = conventions_check(folder)
    write_report(rows, peers, check, a.repeat, a.peer_repeat)


def cpu_per_mm(r):
    """CPU seconds per mm of fiber (one thread: independent of what else ran)."""
    return r["cpu_seconds"] / r["length_mm"]


def adaptive_lines(rows, field):
    """For each tolerance: the adaptive method's error (mean per mm of fiber, and max) and CPU
    time per mm against the cheapest fixed step (any method) whose mean error per mm is at
    least as small, on one thread."""
    fixed = [r for r in rows if r["field"] == field and r["method"] != "rk45"
             and int(r["threads"]) == 1]
    lines = []
    for r in [r for r in rows if r["field"] == field and r["method"] == "rk45"
              and int(r["threads"]) == 1]:
        rivals = [f for f in fixed if f["arc_mean_error_mm"] <= r["arc_mean_error_mm"]]
        best = min(rivals, key=cpu_per_mm) if rivals else None
        verdict = ("adaptive cheaper (%.2fx)" % (cpu_per_mm(best) / cpu_per_mm(r))
                   if best is None or cpu_per_mm(r) < cpu_per_mm(best) else
                   "fixed step cheaper (%.2fx)" % (cpu_per_mm(r) / cpu_per_mm(best)))
        lines.append(
            "- %s, adaptive rk45, tolerance %g mm: mean error %.2e mm per mm of fiber (max "
            "%.2e) at %.2e CPU s/mm; the cheapest fixed step at least as accurate: %s: **%s**" % (
                field, r["tolerance_mm"], r["arc_mean_error_mm"], r["max_error_mm"],
                cpu_per_mm(r),
                "%s %g mm (mean %.2e, max %.2e) at %.2e CPU s/mm" % (
                    best["method"], best["step_mm"], best["arc_mean_error_mm"],
                    best["max_error_mm"], cpu_per_mm(best)) if best else "none",
                "adaptive cheaper (no fixed step in the sweep is as accurate)"
                if best is None else verdict))
    return lines


def tolerance_lines(rows, field):
    """The stated bound, checked: every fiber's largest distance to its exact curve against
    the sum of its accepted steps' error estimates, and against steps x tolerance."""
    lines = []
    for r in [r for r in rows if r["field"] == field and r["method"] == "rk45"
              and int(r["threads"]) == 1]:
        lines.append("| %g | %d | %d | %.2e | %.2e | %.1f%% | %.1f%% |" % (
            r["tolerance_mm"], r["steps"], r["rejected_steps"], r["arc_mean_error_mm"],
            r["max_error_mm"], 100 * r["within_estimate"], 100 * r["within_steps_tolerance"]))
    return "\n".join(["| tolerance (mm) | accepted steps | rejected steps | mean error per mm "
                      "(mm) | max error (mm) | fibers within their summed estimates | fibers "
                      "within steps x tolerance |", "|---|---|---|---|---|---|---|"] + lines)


def targets(rows, peers):
    """The issue's speed target, from this run: step 0.5 mm, ours on 2 threads."""
    def find(sel, method, threads=None):
        for r in sel:
            if r["method"] == method and r["step_mm"] == 0.5 and r["field"] == "grid1mm" and (
                    threads is None or int(r["threads"]) == threads):
                return r
        return None
    us = find(rows, "rk4", 2)
    lines = []
    for method, factor, peer_threads in (("teem-rk4", 10, 1), ("mrtrix-tensor_det-rk4", 15, 2)):
        peer = find(peers, method)
        if not (us and peer):
            lines.append("- %s: no row at 0.5 mm in this run" % method)
            continue
        accurate = us["mean_error_mm"] <= peer["mean_error_mm"] * 1.001 and (
            us["max_error_mm"] <= peer["max_error_mm"] * 1.001)
        wall = us["points_per_s"] / peer["points_per_s"]
        # 2-thread rates had each thread had a core: 2 x points per CPU second (the peer's
        # thread count likewise); an estimate, since this machine could not give them cores.
        cpu = 2 * us["points_per_cpu_s"] / (peer_threads * peer["points_per_cpu_s"])
        lines.append(
            "- against %s at 0.5 mm (mean %.2e, max %.2e mm; ours rk4 %.2e, %.2e mm: %s "
            "error): wall clock, ours on 2 threads %.3g points/s against %.3g: **%.1fx**; "
            "CPU-normalised (2 x points per CPU s against %d x): %.3g against %.3g: **%.1fx**. "
            "Target >= %dx with no larger error: **%s** by wall clock, **%s** CPU-normalised" % (
                method, peer["mean_error_mm"], peer["max_error_mm"], us["mean_error_mm"],
                us["max_error_mm"], "no larger" if accurate else "LARGER", us["points_per_s"],
                peer["points_per_s"], wall, peer_threads, 2 * us["points_per_cpu_s"],
                peer_threads * peer["points_per_cpu_s"], cpu, factor,
                "met" if wall >= factor and accurate else "not met",
                "met" if cpu >= factor and accurate else "not met"))
    one = find(rows, "rk4", 1)
    teem = find(peers, "teem-rk4")
    if one and teem:
        lines.append("- for reference, ours rk4 on **1** thread against teem-rk4 (1 thread), 0.5 mm: "
                     "wall clock %.3g against %.3g points/s: %.1fx; per CPU s %.3g against %.3g: "
                     "%.1fx (the 2-thread wall rate above is bounded by what the loaded machine "
                     "gave the run, not by the second thread)" % (
                         one["points_per_s"], teem["points_per_s"],
                         one["points_per_s"] / teem["points_per_s"], one["points_per_cpu_s"],
                         teem["points_per_cpu_s"],
                         one["points_per_cpu_s"] / teem["points_per_cpu_s"]))
    fact = find(peers, "mrtrix-fact")
    if us and fact:
        lines.append("- against MRtrix3 FACT (%.3g points/s, mean error %.2e mm): ours rk4 is "
                     "%.2fx its speed at %.0fx smaller mean error" % (
                         fact["points_per_s"], fact["mean_error_mm"],
                         us["points_per_s"] / fact["points_per_s"],
                         fact["mean_error_mm"] / us["mean_error_mm"]))
    lines += adaptive_lines(rows, "grid1mm")
    return "\n".join(lines)


def annulus_seeds():
    import tracking_peers as tp
    with tempfile.TemporaryDirectory() as folder:
        return tp.write_timing_mask(folder, 2.0, 28.0)


def write_report(rows, peers, check, repeat=5, peer_repeat=3):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    docs = os.path.join(ROOT, "docs")

    def mm_of(r):
        # Ours and Teem: every seed gives one fiber of 2 x 60 mm here (no stop on this field).
        # MRtrix3: the millimetres its timed points stand for (points minus the baseline's).
        if "length_mm" in r:
            return r["length_mm"]
        return r["mm"] if "mm" in r else 120.0 * (r.get("fibers") or r.get("lines"))

    def per_mm(r):
        return r["seconds"] / mm_of(r)

    date = time.strftime("%Y-%m-%d %H:%M %Z")
    timed = [r for r in rows if r["field"] == "grid1mm"]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(15, 6))
    styles = {"euler": ("o-", "C0"), "rk2": ("s-", "C1"), "rk4": ("^-", "C2"),
              "rk45": ("D-", "C3")}
    for method, (style, colour) in styles.items():
        for threads in (1, 2):
            sel = [r for r in timed if r["method"] == method and r["threads"] == threads]
            if sel:
                ax.loglog([per_mm(r) for r in sel],
                          [r["mean_error_mm"] for r in sel], style,
                          color=colour,
                          label="ours %s, %d thread%s" % (method, threads, "s" * (threads > 1)),
                          alpha=1.0 if threads == 2 else 0.5)
    for method, style, colour, threads in (
            ("teem-euler", "o--", "k", 1), ("teem-midpoint", "s--", "k", 1),
            ("teem-rk4", "^--", "k", 1), ("mrtrix-tensor_det", "v:", "C4", 2),
            ("mrtrix-tensor_det-rk4", "^:", "C4", 2), ("mrtrix-fact", "x:", "C5", 2),
            ("dipy-eudx", "P-.", "C6", 1)):
        sel = [r for r in peers if r["method"] == method]
        if sel:
            ax.loglog([per_mm(r) for r in sel],
                      [r["mean_error_mm"] for r in sel], style, color=colour, alpha=0.7,
                      label="%s (%d thread%s)" % (method, threads, "s" * (threads > 1)))
    floor = [r for r in rows if r["field"] == "grid1mm" and r["method"] == "rk4" and r["step_mm"] == 0.125]
    if floor:
        ax.axhline(floor[0]["mean_error_mm"], color="k", lw=0.5, ls=":")
    ax.set_xlabel("run time per mm of fiber (s/mm, wall clock)")
    ax.set_ylabel("mean distance to the exact circle (mm)")
    ax.set_title("Circles 64x64x8 @ 1 mm, 1000 seeds, 60 mm each way (%s)" % date[:10])
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    for field, alpha in (("ellipse-analytic", 1.0), ("ellipse-grid0.25mm", 0.6),
                         ("ellipse-grid1mm", 0.3)):
        for method, (style, colour) in styles.items():
            sel = [r for r in rows if r["field"] == field and r["method"] == method]
            if sel:
                ax2.loglog([cpu_per_mm(r) for r in sel],
                           [max(r["arc_mean_error_mm"], 1e-12) for r in sel], style,
                           color=colour, alpha=alpha, label="%s %s" % (method, field))
    ax2.set_xlabel("CPU time per mm of fiber (s/mm, 1 thread)")
    ax2.set_ylabel("mean distance to the exact ellipse per mm of fiber (mm)")
    ax2.set_title("Ellipses (curvature varies 64x along each fiber), 1000 seeds, 60 mm each way")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=6, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "tracking-accuracy.png"), dpi=110)

    def table(sel, with_threads=True):
        lines = ["| field | method | step (mm) | tolerance (mm) | threads | points | points/s | points per CPU s | s per mm of fiber | mean error (mm) | max error (mm) | mean error per mm of fiber (mm) | rejected steps |",
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in sel:
            mm = mm_of(r)
            lines.append("| %s | %s | %g | %s | %s | %d | %.3g | %.3g | %s | %.2e | %.2e | %s | %s |" % (
                r["field"], r["method"], r["step_mm"],
                "%g" % r["tolerance_mm"] if r.get("tolerance_mm") else "",
                int(r["threads"]) if r.get("threads") else "", r["points"],
                r["points_per_s"] if r.get("points_per_s") else float("nan"),
                r["points_per_cpu_s"] if r.get("points_per_cpu_s") else float("nan"),
                "%.2e" % (r["seconds"] / mm) if mm and r.get("seconds") else "",
                r["mean_error_mm"], r["max_error_mm"],
                "%.2e" % r["arc_mean_error_mm"] if "arc_mean_error_mm" in r else "",
                "%d" % r["rejected_steps"] if r.get("method") == "rk45" else ""))
        return "\n".join(lines)

    # Sections written by other benchmarks (the filter headline of tracking_filter.py and
    # filter_rates.py, between KEPT_BEGIN and KEPT_END) survive a regeneration.
    # So do sections this script does not write (e.g. "Noisy in-vivo tensors"): appended.
    kept, extra, old = "", "", ""
    try:
        with open(os.path.join(docs, "tracking-accuracy.md")) as f:
            old = f.read()
    except OSError:
        pass
    if KEPT_BEGIN in old and KEPT_END in old:
        kept = old[old.index(KEPT_BEGIN):old.index(KEPT_END) + len(KEPT_END)] + "\n\n"
        old = old.replace(kept.strip(), "")
    ours_headings = {line for line in REPORT.replace("{kept}", "").splitlines()
                     if line.startswith("## ")}
    for section in old.split("\n## ")[1:]:
        if "## " + section.splitlines()[0] not in ours_headings:
            extra += "\n## " + section.rstrip("\n") + "\n"
    with open(os.path.join(docs, "tracking-accuracy.md"), "w") as f:
        check_table = "\n".join(
            ["| peer | fibers | mean distance (mm) | max distance (mm) | fibers through their seed |",
             "|---|---|---|---|---|"] +
            ["| %s | %d | %.2e | %.2e | %.0f%% |" % (r[0], r[1], r[2], r[3], 100 * r[4])
             for r in check])
        f.write(REPORT.format(kept=kept, date=date, machine=machine(), targets=targets(rows, peers),
                              repeat=repeat, peer_repeat=peer_repeat,
                              arguments="".join(" " + x for x in sys.argv[1:]),
                              annulus=annulus_seeds(),
                              load="%.1f" % os.getloadavg()[0],
                              check=check_table, timed=table(timed), peers=table(peers),
                              accuracy=table([r for r in rows if r["field"] != "grid1mm"
                                              and not r["field"].startswith("ellipse")]),
                              ellipse=table([r for r in rows if r["field"].startswith("ellipse")]),
                              ellipse_targets="\n".join(
                                  adaptive_lines(rows, "ellipse-analytic") +
                                  adaptive_lines(rows, "ellipse-grid0.25mm") +
                                  adaptive_lines(rows, "ellipse-grid1mm")),
                              tolerance_analytic=tolerance_lines(rows, "ellipse-analytic"),
                              tolerance_grid=tolerance_lines(rows, "ellipse-grid0.25mm")) +
                extra)


if __name__ == "__main__":
    main()
