"""What a user meets: DTI Fiber Tracking, DTI Spiral Curl and DTI Tensor Measures at their
defaults, timed through paraview.simple (a fresh filter, UpdatePipeline()), beside the core's rate
on the same work (build/bin/BenchTrackingWorkload for the tracker: the same phantom, seeds and
threads).

Run under pvpython (or Debian's /usr/bin/python3), once per plugin build; several --plugin
builds are run in interleaved child processes, so that a before/after comparison shares the
machine's state:

  pvpython Testing/Benchmarks/filter_rates.py --plugin build/lib/.../DTIFibers.so \
      [--plugin /tmp/baseline/DTIFibers.so] [--core build/bin/BenchTrackingWorkload] \
      [--eigen build/bin/BenchEigenSolvers] [--rounds 3] [--workload brain-slice ...]

--eigen puts the measures' core beside DTI Tensor Measures: BenchEigenSolvers --timing's ns per
tensor on its random DTI-like set (ClosedForm (guarded), the filter's default solver, plus
ComputeMeasures), one thread, as tensors/s x the threads (the core's rate had every thread a
core of its own; the set fits in L2, the filter's volume does not).

Peak memory: each workload runs in its own process; the peak resident size (VmHWM, reset through
/proc/self/clear_refs just before UpdatePipeline) less the resident size before it, against the
output's own size (vtkDataObject::GetActualMemorySize).
Prints Markdown tables.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

# (name, pattern label, dimensions, seeding mode) of the tracking workloads.
WORKLOADS = {
    "circles-slice": ("Circles", 3, [64, 64, 8], 1),
    "helix-slice": ("Helix", 4, [96, 96, 48], 1),
    "brain-slice": ("Brain-like", 7, [145, 174, 145], 1),
}


def status_kb(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line.split()[1])
    return 0


def child(args):
    """One workload under one plugin: prints a JSON line."""
    from paraview import simple
    plugin_ns = {"__name__": "dti"}
    simple.LoadPlugin(args.plugin, remote=False, ns=plugin_ns)
    label, _, dims, seeding = WORKLOADS[args.workload]
    phantom = plugin_ns["DTIPhantom"](Pattern=label, Dimensions=dims)
    phantom.UpdatePipeline()
    result = {"workload": args.workload, "plugin": args.plugin}
    if args.what == "tracking":
        times = []
        for r in range(args.repeat):
            tracking = plugin_ns["DTIFiberTracking"](Input=phantom, SeedingMode=seeding)
            rss = status_kb("VmRSS:")
            with open("/proc/self/clear_refs", "w") as f:
                f.write("5")
            start = time.perf_counter()
            tracking.UpdatePipeline()
            times.append(time.perf_counter() - start)
            peak = status_kb("VmHWM:") - rss
            data = simple.servermanager.Fetch(tracking) if r == 0 else None
            if r == 0:
                result["points"] = data.GetNumberOfPoints()
                result["fibers"] = data.GetNumberOfCells()
                result["output_bytes"] = data.GetActualMemorySize() * 1024
                result["peak_bytes"] = peak * 1024
                result["arrays"] = [data.GetPointData().GetArrayName(i)
                                    for i in range(data.GetPointData().GetNumberOfArrays())]
                del data
            simple.Delete(tracking)
        result["seconds"] = statistics.median(times)
    elif args.what == "curl":
        tracking = plugin_ns["DTIFiberTracking"](Input=phantom, SeedingMode=seeding)
        warm = plugin_ns["DTISpiralCurl"](Input=tracking)  # asks the tracking for its tensors
        warm.UpdatePipeline()
        simple.Delete(warm)
        times = []
        for r in range(args.repeat):
            curl = plugin_ns["DTISpiralCurl"](Input=tracking)
            start = time.perf_counter()
            curl.UpdatePipeline()
            times.append(time.perf_counter() - start)
            result["points"] = curl.GetDataInformation().GetNumberOfPoints()
            simple.Delete(curl)
        result["seconds"] = statistics.median(times)
    else:  # measures
        times = []
        for r in range(args.repeat):
            measures = plugin_ns["DTITensorMeasures"](Input=phantom)
            start = time.perf_counter()
            measures.UpdatePipeline()
            times.append(time.perf_counter() - start)
            result["points"] = measures.GetDataInformation().GetNumberOfPoints()
            simple.Delete(measures)
        result["seconds"] = statistics.median(times)
    print("RESULT " + json.dumps(result))
    sys.stdout.flush()


def run_child(plugin, workload, what, repeat):
    env = dict(os.environ)
    lib = os.path.dirname(os.path.abspath(plugin))
    env["LD_LIBRARY_PATH"] = lib + (":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    # pvpython's sys.executable is not a usable interpreter path: name the program.
    out = subprocess.run([os.environ.get("PVPYTHON", "/usr/bin/pvpython"), os.path.abspath(__file__), "--child", "--plugin", plugin,
                          "--workload", workload, "--what", what, "--repeat", str(repeat)],
                         env=env, capture_output=True, text=True, check=True).stdout
    line = [l for l in out.splitlines() if l.startswith("RESULT ")][-1]
    return json.loads(line[len("RESULT "):])


def core_rate(core, workload, threads):
    _, pattern, dims, _ = WORKLOADS[workload]
    out = subprocess.run([core, str(pattern)] + [str(d) for d in dims] + ["slice", str(threads),
                          "--repeat", "3"], capture_output=True, text=True, check=True).stdout
    row = out.strip().splitlines()[-1].split(",")
    return {"seconds": float(row[3]), "points": int(row[4]), "rate": float(row[6])}


def eigen_ns(bench):
    """ns per tensor of the measures' core: ClosedForm (guarded) + ComputeMeasures medians on
    BenchEigenSolvers' random DTI-like set."""
    out = subprocess.run([bench, "--timing"], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        if line.startswith("| random DTI-like"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            return float(cells[2].split()[0]) + float(cells[5].split()[0])
    raise RuntimeError("no random DTI-like row in BenchEigenSolvers --timing")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", action="append", required=True)
    parser.add_argument("--core", help="BenchTrackingWorkload of the build")
    parser.add_argument("--eigen", help="BenchEigenSolvers of the build (measures' core)")
    parser.add_argument("--workload", action="append")
    parser.add_argument("--what", default="tracking,curl,measures")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--child", action="store_true")
    args = parser.parse_args()
    if args.child:
        args.plugin = args.plugin[0]
        args.workload = args.workload[0]
        child(args)
        return
    workloads = args.workload or ["circles-slice", "helix-slice"]
    threads = len(os.sched_getaffinity(0))
    print("# %s, %d threads, %s" % (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), threads,
                                    os.uname().nodename))
    rows = []
    for rnd in range(args.rounds):
        for w in workloads:
            for what in args.what.split(","):
                for plugin in args.plugin:
                    r = run_child(plugin, w, what, args.repeat)
                    r["round"] = rnd
                    r["what"] = what
                    rows.append(r)
            if args.core:
                c = core_rate(args.core, w, threads)
                rows.append({"workload": w, "what": "core tracker", "plugin": args.core,
                             "round": rnd, "seconds": c["seconds"], "points": c["points"]})
            measured = [r for r in rows if r["workload"] == w and r["what"] == "measures"]
            if args.eigen and measured:
                ns = eigen_ns(args.eigen)
                points = measured[-1]["points"]
                rows.append({"workload": w, "what": "measures core", "plugin": args.eigen,
                             "round": rnd, "points": points,
                             "seconds": points * ns * 1e-9 / threads})
    print("\n| workload | what | build | points | seconds (per round) | points/s (per round) "
          "| bytes/point out | peak/out |")
    print("|---|---|---|---|---|---|---|---|")
    keys = []
    for r in rows:
        k = (r["workload"], r["what"], r["plugin"])
        if k not in keys:
            keys.append(k)
    for k in keys:
        rs = [r for r in rows if (r["workload"], r["what"], r["plugin"]) == k]
        secs = ", ".join("%.3f" % r["seconds"] for r in rs)
        rates = ", ".join("%.3g" % (r["points"] / r["seconds"]) for r in rs)
        bpp = ("%.1f" % (rs[0]["output_bytes"] / max(rs[0]["points"], 1))
               if "output_bytes" in rs[0] else "")
        peak = ("%.2f" % (rs[0]["peak_bytes"] / max(rs[0]["output_bytes"], 1))
                if "peak_bytes" in rs[0] else "")
        print("| %s | %s | %s | %d | %s | %s | %s | %s |" % (k[0], k[1], k[2], rs[0]["points"], secs,
                                                        rates, bpp, peak))


if __name__ == "__main__":
    main()
