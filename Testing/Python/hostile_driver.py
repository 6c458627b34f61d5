"""The driver of the hostile-input suite (TestHostileInputs.py): cases, child processes, checks.

A case is a name, the proxy it exercises, a function that builds its pipeline (it returns the
proxy whose output is checked, or None when the case checks a rendering), what is expected
(`expect`) and the words of which one must appear in an error (`words`).

The cases run in child pvpython processes, a group of them per child, each case isolated in
try/except; a child has an address-space limit (RLIMIT_AS: its size after start-up plus
CHILD_ROOM_GB) and a timeout. When a child dies or hangs, the cases of its group that did not
report are run again one per child, so that a crash or a hang is one failed case. Every case
reports one line (RESULT + JSON) with what it logged, its output's size and finiteness, and the
child's peak memory (ru_maxrss) after it.

Checks of a case (`judge`): the child survived and reported; either an ERROR (or a Python
exception raised when a property was set) that contains one of `words` and an empty output, or
no error and a finite output (points, image origin / spacing / direction, float arrays); the
peak memory of the child stays below MEMORY_BOUND_MB (and the growth during the case below the
case's `max_mb`). expect = "error": an error is required; "flagged": an error or a warning
with one of the words is required (NaN / Inf parameters); "ok": no error; "quiet": no error
and no warning (valid input); "either": an error or a defined result.
"""
import json
import math
import os
import resource
import subprocess
import sys
import threading
import time

RESULT = "HOSTILE-RESULT "
CHILD_ROOM_GB = 3.0
CASE_TIMEOUT_S = 60
MEMORY_BOUND_MB = 2500
DEFAULT_CASE_MB = 600


class Case:
    def __init__(self, name, proxy, build, expect="either", words=(), max_mb=DEFAULT_CASE_MB,
                 produced=None, nonfinite_ok=()):
        self.name = name
        self.proxy = proxy
        self.build = build
        self.expect = expect
        self.words = tuple(words)
        self.max_mb = max_mb
        self.produced = produced          # arrays the filter adds: "empty" = none of them
        self.nonfinite_ok = tuple(nonfinite_ok)  # input arrays passed through unchanged


# --- The child side ------------------------------------------------------------------------
def _vm_size():
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    return 0


def _maxrss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _finite_array(array):
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if array is None or array.GetDataType() not in (10, 11):   # VTK_FLOAT, VTK_DOUBLE
        return True
    if array.GetNumberOfTuples() == 0:
        return True
    return bool(np.all(np.isfinite(vtk_to_numpy(array))))


def _leaves(data):
    if data is None:
        return []
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        leaves = []
        while not it.IsDoneWithTraversal():
            leaves.append(it.GetCurrentDataObject())
            it.GoToNextItem()
        return leaves
    return [data]


def _zero_length_lines(poly):
    """Polylines of 2 or more points that are all the same point (a fiber of no length)."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    lines = poly.GetLines()
    if lines.GetNumberOfCells() == 0 or poly.GetPoints() is None:
        return 0
    offsets = vtk_to_numpy(lines.GetOffsetsArray()).astype(np.int64)
    ids = vtk_to_numpy(lines.GetConnectivityArray()).astype(np.int64)
    points = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)[ids]
    count = 0
    for start, end in zip(offsets[:-1], offsets[1:]):
        if end - start >= 2 and np.all(points[start:end] == points[start]):
            count += 1
    return count


def inspect(data, case):
    """Size and finiteness of an output data object (composite: every leaf)."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    info = {"points": 0, "finite": True, "bad": [], "produced": False,
            "type": data.GetClassName() if data is not None else None}
    for leaf in _leaves(data):
        if not leaf.IsA("vtkDataSet"):
            continue
        info["points"] += leaf.GetNumberOfPoints()
        if "geometry" in case.nonfinite_ok:   # the input's points or image geometry, passed on
            pass
        elif leaf.IsA("vtkImageData") and leaf.GetNumberOfPoints():
            geometry = list(leaf.GetOrigin()) + list(leaf.GetSpacing())
            matrix = leaf.GetDirectionMatrix()
            geometry += [matrix.GetElement(i, j) for i in range(3) for j in range(3)]
            if not all(math.isfinite(v) for v in geometry):
                info["bad"].append("image geometry")
        elif leaf.IsA("vtkPointSet") and leaf.GetPoints() is not None:
            points = leaf.GetPoints().GetData()
            if points.GetNumberOfTuples() and not np.all(np.isfinite(vtk_to_numpy(points))):
                info["bad"].append("points")
        if case.proxy == "DTIFiberTracking" and leaf.IsA("vtkPolyData"):
            info["zero_length"] = info.get("zero_length", 0) + _zero_length_lines(leaf)
        for attributes in (leaf.GetPointData(), leaf.GetCellData()):
            for i in range(attributes.GetNumberOfArrays()):
                array = attributes.GetArray(i)
                name = attributes.GetArrayName(i)
                if case.produced is not None and name in case.produced:
                    info["produced"] = True
                if array is not None and name not in case.nonfinite_ok \
                        and not _finite_array(array):
                    info["bad"].append("array " + str(name))
    info["finite"] = not info["bad"]
    return info


def _delete_all(simple):
    for view in simple.GetViews():
        for source in simple.GetSources().values():
            simple.Hide(source, view)
    sources = sorted(simple.GetSources().items(), key=lambda item: -int(item[0][1]))
    for _, source in sources:
        try:
            simple.Delete(source)
        except Exception:
            pass


def run_case(case, context):
    from dtitest import CapturedErrors
    simple = context.simple
    record = {"case": case.name}
    before = _maxrss_mb()
    start = time.time()
    with CapturedErrors() as log:
        try:
            proxy = case.build(context)
            if proxy is not None:
                proxy.UpdatePipeline()
                data = proxy.GetClientSideObject().GetOutputDataObject(0)
                record.update(inspect(data, case))
        except Exception as error:  # a Python exception when a property was set, or a bug
            record["exception"] = "%s: %s" % (type(error).__name__, error)
        try:
            _delete_all(simple)
        except Exception as error:
            record["cleanup"] = str(error)
    record["log"] = log.text[-3000:]
    record["seconds"] = round(time.time() - start, 2)
    record["rss_mb"] = round(_maxrss_mb(), 1)
    record["growth_mb"] = round(_maxrss_mb() - before, 1)
    print(RESULT + json.dumps(record), flush=True)


def child_main(argv):
    """pvpython hostile_driver.py --child <plugin> <work dir> <case name>..."""
    plugin, work = argv[0], argv[1]
    sys.argv = [sys.argv[0], "--plugin", plugin, "--output-dir", work]
    import dtitest
    import hostile_context
    simple = dtitest.load_plugin()
    context = hostile_context.Context(simple, work)
    limit = _vm_size() + int(CHILD_ROOM_GB * 1024 ** 3)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    table = all_cases()
    for name in argv[2:]:
        run_case(table[name], context)
    sys.stdout.flush()
    os._exit(0)   # no teardown of the render windows: what is tested is the cases


def all_cases():
    import hostile_cases_sources
    import hostile_cases_nrrd
    import hostile_cases_tracking
    import hostile_cases_curl
    import hostile_cases_render
    import hostile_cases_profile
    table = {}
    for module in (hostile_cases_sources, hostile_cases_nrrd, hostile_cases_tracking,
                   hostile_cases_curl, hostile_cases_render, hostile_cases_profile):
        for case in module.cases():
            if case.name in table:
                raise AssertionError("two cases named %r" % case.name)
            table[case.name] = case
    return table


# --- The parent side -----------------------------------------------------------------------
def run_child(pvpython, plugin, work, names, timeout):
    """Runs the named cases in one child; returns ({name: record}, exit code, tail of output)."""
    here = os.path.dirname(os.path.abspath(__file__))
    env = dict(os.environ, PYTHONPATH=here + os.pathsep + os.environ.get("PYTHONPATH", ""))
    command = [pvpython, "--dr", os.path.join(here, "hostile_driver.py"), "--child", plugin,
               work] + list(names)
    try:
        run = subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env,
                             start_new_session=True)
        code, text = run.returncode, run.stdout + run.stderr
    except subprocess.TimeoutExpired as expired:
        out = expired.stdout or b""
        text = out.decode() if isinstance(out, bytes) else out
        code = "timeout"
    records = {}
    for line in text.splitlines():
        if line.startswith(RESULT):
            record = json.loads(line[len(RESULT):])
            records[record["case"]] = record
    return records, code, text[-2000:]


def run_groups(pvpython, plugin, work, groups, workers=2):
    """Runs the groups, `workers` children at a time; cases of a dead child again one by one."""
    results = {}
    lock = threading.Lock()
    pending = list(groups)

    def worker():
        while True:
            with lock:
                if not pending:
                    return
                group = pending.pop(0)
            timeout = min(30 + 10 * len(group), 300)
            records, code, tail = run_child(pvpython, plugin, work, group, timeout)
            missing = [name for name in group if name not in records]
            if code != 0:
                for name in missing:
                    single, single_code, single_tail = run_child(
                        pvpython, plugin, work, [name], CASE_TIMEOUT_S + 30)
                    if name in single and single_code == 0:
                        records[name] = single[name]
                    else:
                        records[name] = {"case": name, "died": str(single_code),
                                         "log": single_tail}
            with lock:
                results.update(records)

    threads = [threading.Thread(target=worker) for _ in range(workers)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return results


def judge(case, record):
    """(passed, outcome) of a case from its record."""
    if record is None:
        return False, "no report"
    if "died" in record:
        return False, "child died (%s)" % record["died"]
    text = (record.get("log", "") + " " + record.get("exception", "")).lower()
    if record.get("exception", "").startswith(("TypeError: SetElement", "OverflowError")):
        return True, "rejected by the proxy (%s)" % record["exception"].split(":")[0]
    errored = "ERROR" in record.get("log", "") or "exception" in record
    warned = "warning" in record.get("log", "").lower()
    worded = any(word.lower() in text for word in case.words) if case.words else True
    if record.get("growth_mb", 0) > case.max_mb or record.get("rss_mb", 0) > MEMORY_BOUND_MB:
        return False, "memory %.0f MB (case +%.0f)" % (record["rss_mb"], record["growth_mb"])
    if record.get("seconds", 0) > CASE_TIMEOUT_S:
        return False, "slow (%.0f s)" % record["seconds"]
    if errored:
        if case.expect == "ok":
            return False, "unexpected error"
        if not worded:
            return False, "unclear error"
        empty = record.get("points", 0) == 0 or (
            case.produced is not None and not record.get("produced"))
        if not empty and "exception" not in record:
            return False, "error but output (%d points)" % record.get("points", 0)
        return True, "error" if "exception" not in record else "rejected"
    if not record.get("finite", True):
        return False, "non-finite " + ", ".join(record.get("bad", []))
    if record.get("zero_length"):
        return False, "%d fibers of zero length" % record["zero_length"]
    if case.expect == "error":
        return False, "missing error"
    if case.expect == "quiet" and warned:
        return False, "unexpected warning"
    if case.expect == "flagged" and not (warned and worded):
        return False, "not flagged"
    return True, ("warned" if warned else "defined") + " (%d points)" % record.get("points", 0)


if __name__ == "__main__" and len(sys.argv) > 1 and sys.argv[1] == "--child":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    child_main(sys.argv[2:])
