#!/usr/bin/python3
"""Speed and peak memory of DTI Nifti Reader on a large tensor volume, beside nibabel.

    /usr/bin/python3 Testing/Benchmarks/nifti_reader.py --build build [--size 192 192 120]
                                                         [--rounds 3] [--work /tmp/nifti-bench]

Writes one FSL-layout 4-D float32 tensor volume (random positive definite tensors, an oblique
sform) as .nii and .nii.gz, then runs each reader in a fresh process (/usr/bin/time -v for the
peak resident memory), the file already in the page cache (one untimed read first):
- "DTI Nifti Reader": pvpython, DTINiftiReader(FileName=...).UpdatePipeline() (9-component
  world tensors and the Mask: 40 bytes a voxel of output);
- "nibabel": np.array(nibabel.load(...).get_fdata(dtype=float32)) (the 6 volumes in memory, 24
  bytes a voxel, no rotation: less work than the reader does) and, as "nibabel + numpy to world", the same
  followed by the 3x3 matrices rotated into world with numpy (what a user would do by hand).
Prints a Markdown table (seconds: the median of the rounds, MB/s of file bytes, peak RSS)."""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time

import numpy as np
import nibabel as nib


def make_volume(work, size):
    rng = np.random.default_rng(1)
    shape = tuple(size)
    d = np.empty(shape + (6,), dtype=np.float32)  # FSL order xx xy xz yy yz zz
    d[..., 0] = 1.5e-3 + 2e-4 * rng.random(shape, dtype=np.float32)
    d[..., 3] = 0.6e-3 + 2e-4 * rng.random(shape, dtype=np.float32)
    d[..., 5] = 0.4e-3 + 2e-4 * rng.random(shape, dtype=np.float32)
    for c in (1, 2, 4):
        d[..., c] = 1e-4 * (rng.random(shape, dtype=np.float32) - 0.5)
    affine = np.array([[1.9, 0.2, 0.1, -90], [-0.2, 1.9, -0.3, -120], [-0.1, 0.3, 2.0, -70],
                       [0, 0, 0, 1]])
    paths = []
    for ext in (".nii", ".nii.gz"):
        path = os.path.join(work, "tensors" + ext)
        image = nib.Nifti1Image(d, affine)
        image.header.set_qform(affine, code=1)
        image.header.set_sform(affine, code=1)
        nib.save(image, path)
        paths.append(path)
    return paths


READER = """
import sys
from paraview import simple
simple.LoadPlugin(sys.argv[1], remote=False, ns=vars(simple))
import time
t = time.perf_counter()
r = simple.DTINiftiReader(FileName=sys.argv[2], TensorLayout=2)
r.UpdatePipeline()
print("SECONDS %.6f" % (time.perf_counter() - t))
"""

NIBABEL = """
import sys, time
import numpy as np, nibabel as nib
t = time.perf_counter()
image = nib.load(sys.argv[1])
d = np.array(image.get_fdata(dtype=np.float32))  # in memory (a .nii is memory-mapped lazily)
if sys.argv[2] == "world":
    a = image.affine[:3, :3]
    u, _, vt = np.linalg.svd(a)
    q = (u @ vt) @ np.diag([-1.0, 1, 1] if np.linalg.det(a) > 0 else [1.0, 1, 1])
    m = np.empty(d.shape[:3] + (3, 3), dtype=np.float32)
    for c, (i, j) in enumerate([(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]):
        m[..., i, j] = d[..., c]
        m[..., j, i] = d[..., c]
    m = np.einsum("ij,...jk,lk->...il", q.astype(np.float32), m, q.astype(np.float32))
print("SECONDS %.6f" % (time.perf_counter() - t))
"""


def run(command):
    out = subprocess.run(["/usr/bin/time", "-v"] + command, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit("failed: %s\n%s" % (" ".join(command), out.stderr[-2000:]))
    seconds = float(re.search(r"SECONDS ([0-9.]+)", out.stdout).group(1))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", out.stderr).group(1))
    return seconds, rss / 1024.0


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", required=True)
    parser.add_argument("--size", type=int, nargs=3, default=[192, 192, 120])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--work", default="/tmp/nifti-bench")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    plugin = open(os.path.join(args.build, "DTIFibersPluginPath.txt")).read().strip()
    script_reader = os.path.join(args.work, "reader.py")
    script_nibabel = os.path.join(args.work, "nibabel_load.py")
    open(script_reader, "w").write(READER)
    open(script_nibabel, "w").write(NIBABEL)
    paths = make_volume(args.work, args.size)
    voxels = int(np.prod(args.size))
    print("%s, %d voxels x 6 float32 (%.0f MB of values), %s UTC, %d CPUs" % (
        " x ".join(map(str, args.size)), voxels, voxels * 24 / 1e6,
        time.strftime("%Y-%m-%d %H:%M", time.gmtime()), os.cpu_count()))
    baseline = run(["/usr/bin/python3", "-c", "print('SECONDS 0')"])[1]
    pv_baseline = run(["/usr/bin/pvpython", "-c", "from paraview import simple; print('SECONDS 0')"])[1]
    print("\n| file | reader | seconds (median of %d) | MB/s of file | peak RSS MB (interpreter alone) |"
          % args.rounds)
    print("|---|---|---|---|---|")
    for path in paths:
        size = os.path.getsize(path) / 1e6
        cases = [("DTI Nifti Reader (pvpython)", ["/usr/bin/pvpython", script_reader, plugin, path], pv_baseline),
                 ("nibabel get_fdata", ["/usr/bin/python3", script_nibabel, path, "load"], baseline),
                 ("nibabel + numpy to world", ["/usr/bin/python3", script_nibabel, path, "world"], baseline)]
        for name, command, alone in cases:
            run(command)  # page cache, imports
            results = [run(command) for _ in range(args.rounds)]
            seconds = statistics.median(r[0] for r in results)
            rss = max(r[1] for r in results)
            print("| %s (%.0f MB) | %s | %.3f | %.0f | %.0f (%.0f) |" % (
                os.path.basename(path), size, name, seconds, size / seconds, rss, alone))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
