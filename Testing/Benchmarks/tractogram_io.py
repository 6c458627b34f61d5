#!/usr/bin/python3
"""Reading a large .tck: DTI Tractogram Reader against nibabel's load and MRtrix3's tckinfo /
tckconvert, on the same file, from the page cache.

    /usr/bin/python3 Testing/Benchmarks/tractogram_io.py [--quick] [--plugin DTIFibers.so]

Generates 1M streamlines x 100 points (1.2 GB of float32; --quick: 100k) with numpy straight to
disk, reads the file once to put it in the page cache, then times each reader in its own
process under /usr/bin/time -v (peak RSS) and prints a markdown table: seconds, MB/s of the
file's size, peak resident memory and its ratio to the file. Our reader is timed around
UpdatePipeline() inside pvpython (the process's start and the plugin's load apart), its peak
RSS is the whole process's (pvpython with the plugin loaded alone is given for reference)."""
import argparse
import datetime
import os
import platform
import re
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLUGIN = os.path.join(ROOT, "build", "lib", "paraview-5.11", "plugins", "DTIFibers",
                      "DTIFibers.so")


def generate(path, streamlines, points, seed=16):
    """A .tck of random walks, written in blocks of 10k streamlines (never all in memory)."""
    header = "mrtrix tracks\ncount: %d\ndatatype: Float32LE\nfile: . 128\nEND\n" % streamlines
    rng = np.random.default_rng(seed)
    with open(path, "wb") as f:
        f.write(header.encode().ljust(128, b"\0"))
        for first in range(0, streamlines, 10000):
            n = min(10000, streamlines - first)
            block = np.empty((n, points + 1, 3), "<f4")
            steps = rng.standard_normal((n, points, 3), np.float32) * 0.5
            block[:, :points] = np.cumsum(steps, axis=1) + rng.random((n, 1, 3), np.float32) * 100
            block[:, points] = np.nan
            f.write(block.tobytes())
        f.write(np.full(3, np.inf, "<f4").tobytes())


def timed(command, inner=None):
    """(seconds, peak RSS in MiB) of `command` under /usr/bin/time -v; `inner` parses a time the
    command prints itself (a line 'SECONDS <s>') instead of the process's wall time."""
    done = subprocess.run(["/usr/bin/time", "-v"] + command, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit("%s failed: %s %s" % (command[0], done.stdout[-2000:], done.stderr[-2000:]))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr).group(1))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", done.stderr)
    parts = [float(p) for p in wall.group(1).split(":")]
    seconds = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
    printed = re.search(r"SECONDS ([\d.e+-]+)", done.stdout)
    if inner and printed:
        seconds = float(printed.group(1))
    return seconds, rss / 1024.0, done.stdout


OURS = """
import sys, time
from paraview import simple, servermanager
simple.LoadPlugin(sys.argv[1], remote=False, ns=vars(simple))
if len(sys.argv) > 2:
    r = simple.DTITractogramReader(FileName=sys.argv[2])
    t = time.perf_counter()
    r.UpdatePipeline()
    print("SECONDS %.6f" % (time.perf_counter() - t))
    d = r.GetClientSideObject().GetOutputDataObject(0)
    print("POINTS %d CELLS %d" % (d.GetNumberOfPoints(), d.GetNumberOfCells()))
"""
NIBABEL = """
import sys, time
import nibabel as nib
t = time.perf_counter()
s = nib.streamlines.load(sys.argv[1]).streamlines
print("SECONDS %.6f" % (time.perf_counter() - t))
print("POINTS %d CELLS %d" % (len(s.get_data()), len(s)))
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="100k streamlines")
    parser.add_argument("--plugin", default=PLUGIN)
    parser.add_argument("--dir", default="/tmp/tractogram_io")
    parser.add_argument("--keep", action="store_true", help="keep the generated files")
    args = parser.parse_args()
    os.makedirs(args.dir, exist_ok=True)
    streamlines = 100000 if args.quick else 1000000
    tck = os.path.join(args.dir, "fibers_%d.tck" % streamlines)
    copy = os.path.join(args.dir, "copy.tck")
    t = time.perf_counter()
    generate(tck, streamlines, 100)
    size = os.path.getsize(tck)
    print("generated %s: %.1f MB in %.1f s" % (tck, size / 1e6, time.perf_counter() - t),
          file=sys.stderr)
    rows = []
    # The page cache's read speed: the file read twice into one reused 64 MiB buffer (the first
    # read puts it in the cache), timed the second time.
    buffer = bytearray(64 << 20)
    for attempt in range(2):
        t = time.perf_counter()
        with open(tck, "rb", buffering=0) as f:
            while f.readinto(buffer):
                pass
        seconds = time.perf_counter() - t
    rows.append(("`read()` into a 64 MiB buffer (the page cache's speed)", seconds, float("nan")))
    # The floor of a reader that returns arrays of its own: read() into fresh memory (as the
    # plugin allocates its columns), the file's size alone and with the rest of our output
    # (32-bit connectivity, offsets and FiberId: 4 bytes a point, 12 a streamline).
    fresh = os.path.join(args.dir, "read_fresh")
    subprocess.run(["cc", "-O2", os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                              "read_fresh.c"), "-o", fresh], check=True)
    floor = timed([fresh, tck], True)
    rows.append(("`read()` into fresh memory of the file's size (the floor of any array reader)",
                 floor[0], floor[1]))
    rest = 4 * streamlines * 100 + 12 * streamlines
    floor_all = timed([fresh, tck, str(rest)], True)
    rows.append(("  the same plus the rest of our output (connectivity, offsets, FiberId)",
                 floor_all[0], floor_all[1]))
    env_py = [sys.executable if "pvpython" not in sys.executable else "/usr/bin/python3"]
    base = timed(["/usr/bin/pvpython", "-c", OURS, args.plugin], None)
    ours = timed(["/usr/bin/pvpython", "-c", OURS, args.plugin, tck], True)
    check = re.search(r"POINTS (\d+) CELLS (\d+)", ours[2])
    if not check or int(check.group(1)) != streamlines * 100 or int(check.group(2)) != streamlines:
        raise SystemExit("our reader read %s" % (check.group(0) if check else ours[2]))
    rows.append(("DTI Tractogram Reader, `UpdatePipeline()` (pvpython)", ours[0], ours[1]))
    rows.append(("  (pvpython with the plugin loaded, no file: peak RSS)", float("nan"), base[1]))
    nib_run = timed(env_py + ["-c", NIBABEL, tck], True)
    rows.append(("nibabel 5.0 `streamlines.load(FILE).streamlines`", nib_run[0], nib_run[1]))
    info = timed(["tckinfo", "-count", tck])
    rows.append(("MRtrix3 3.0.3 `tckinfo -count FILE`", info[0], info[1]))
    conv = timed(["tckconvert", "-quiet", "-force", tck, copy])
    rows.append(("MRtrix3 3.0.3 `tckconvert FILE copy.tck`", conv[0], conv[1]))
    print("%s, %s, %d CPUs; %d streamlines x 100 points, %.1f MB .tck, from the page cache\n"
          % (datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"), platform.node(),
             os.cpu_count(), streamlines, size / 1e6))
    print("| reader | seconds | MB/s | peak RSS (MiB) | peak RSS / file |")
    print("|---|---|---|---|---|")
    for name, seconds, rss in rows:
        rate = "%.0f" % (size / 1e6 / seconds) if seconds == seconds else ""
        mem = "%.0f" % rss if rss == rss else ""
        ratio = "%.2f" % (rss * 1048576 / size) if rss == rss else ""
        secs = "%.2f" % seconds if seconds == seconds else ""
        print("| %s | %s | %s | %s | %s |" % (name, secs, rate, mem, ratio))
    if not args.keep:
        for f in (tck, copy, fresh):
            if os.path.exists(f):
                os.remove(f)


if __name__ == "__main__":
    main()
