"""The hostile-input suite: bad tensors, absurd parameters, broken files and
degenerate geometry for every proxy (DTI Phantom, DTI Tensor Measures, DTI Nrrd Reader, DTI
Fiber Tracking, DTI Spiral Curl) and the Illuminated Shadowed Lines representation. Each case
must give a clear error (one of its words) and an empty output, or no error and a finite
output; never a crash, a hang or NaN; the peak memory of its child process stays bounded.

The cases are in hostile_cases_*.py, the child processes, limits and checks in
hostile_driver.py (its docstring says exactly what is checked). Options after the usual ones:
--only <substring> runs the matching cases; --group <n> sets the cases per child."""
import argparse
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dtitest  # noqa: E402
import hostile_driver  # noqa: E402

GROUP = 40


def options():
    parser = argparse.ArgumentParser()
    parser.add_argument("--only", default="")
    parser.add_argument("--group", type=int, default=GROUP)
    known, _ = parser.parse_known_args()
    return known


def groups_of(cases, size):
    """Groups of cases of one proxy each (the representation's children share a view)."""
    by_proxy = {}
    for case in cases:
        by_proxy.setdefault(case.proxy, []).append(case.name)
    groups = []
    for names in by_proxy.values():
        groups += [names[i:i + size] for i in range(0, len(names), size)]
    groups.sort(key=len, reverse=True)
    return groups


def first_message(record):
    """' | ' and the first error or warning of a case (the text after VTK's 'In file, line'),
    shortened, so that the table shows what each case was told."""
    if not record:
        return ""
    if record.get("exception"):
        return " | " + record["exception"][:110]
    lines = [line.strip() for line in record.get("log", "").splitlines() if line.strip()]
    for i, line in enumerate(lines):
        if line.startswith(("ERROR", "Warning")) and i + 1 < len(lines):
            text = lines[i + 1].split("): ", 1)[-1]
            return " | %s %s" % ("E:" if line.startswith("ERROR") else "W:", text[:110])
    return ""


def main():
    start = time.time()
    opts = options()
    table = hostile_driver.all_cases()
    cases = [case for case in table.values() if opts.only in case.name]
    work = os.path.join(os.path.abspath(dtitest.args().output_dir), "HostileInputs")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    pvpython = os.path.join(os.path.dirname(sys.executable), "pvpython")
    if not os.path.exists(pvpython):
        pvpython = shutil.which("pvpython") or "pvpython"
    results = hostile_driver.run_groups(pvpython, os.path.abspath(dtitest.args().plugin), work,
                                        groups_of(cases, opts.group))
    failed = []
    counts = {}
    print("%-78s %-6s %s" % ("case", "result", "outcome"))
    for case in cases:
        record = results.get(case.name)
        passed, outcome = hostile_driver.judge(case, record)
        counts.setdefault(case.proxy, [0, 0, 0.0])[0 if passed else 1] += 1
        counts[case.proxy][2] += (record or {}).get("seconds", 0.0)
        print("%-78s %-6s %s%s" % (case.name[:78], "ok" if passed else "FAIL", outcome,
                                    first_message(record)))
        if not passed:
            failed.append((case, record, outcome))
    peak = max([r.get("rss_mb", 0) for r in results.values()] or [0])
    print("\n%-20s %6s %6s %9s" % ("proxy", "passed", "failed", "seconds"))
    for proxy, (good, bad, seconds) in sorted(counts.items()):
        print("%-20s %6d %6d %9.1f" % (proxy, good, bad, seconds))
    print("%d cases, %d failed, peak child memory %.0f MB (bound %d MB), %.0f s"
          % (len(cases), len(failed), peak, hostile_driver.MEMORY_BOUND_MB, time.time() - start))
    for case, record, outcome in failed:
        print("\n--- FAIL %s: %s" % (case.name, outcome))
        if record:
            print((record.get("exception", "") + "\n" + record.get("log", ""))[-1500:])
    if failed:
        raise AssertionError("%d of %d hostile cases failed" % (len(failed), len(cases)))
    dtitest.finish()


main()
