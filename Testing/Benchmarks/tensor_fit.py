#!/usr/bin/python3
"""Error against run time of the DWI tensor fit: our core (DTITensorFit) beside MRtrix3
dwi2tensor, Teem tend estim and DIPY 1.6 TensorModel, on the same synthetic DWI.

    /usr/bin/python3 Testing/Benchmarks/tensor_fit.py --build build [--voxels 20000] [--full]
                                                        [--work /tmp/tensor-fit-bench]
                                                        [--only b1000-30-snr20,...]
    /usr/bin/python3 Testing/Benchmarks/tensor_fit.py --plot table.md plot.png

Data (per condition: b = 1000 or 3000, 30 or 64 directions, Rician SNR inf / 40 / 20 / 10):
known tensors of random orientation, white-matter-like and crossing-free: mean diffusivity
0.6-1.0e-3 mm^2/s, shape cl in [0, 0.7], cp in [0, 0.7 - cl] (cs >= 0.3), S0 = 1000, one b = 0
volume first, then the directions (a Fibonacci half-sphere lattice, unit vectors, world axes).
Rician noise: |S + n1 + i n2|, n ~ N(0, (S0 / SNR)^2). --voxels per condition (default 20000;
--full: 100000, the issue's whole-brain size).

Files and conventions, how the peers see the same world gradients g:
- NIfTI + FSL bval/bvec for MRtrix3 (dwi2tensor -fslgrad): identity affine, so voxel axes =
  scanner axes; its determinant is > 0, so FSL's convention flips x in the bvecs: bvec =
  (-gx, gy, gz), which MRtrix3 turns back into g. Its tensor comes out in scanner axes (xx yy zz
  xy xz yz).
- NRRD (raw, the DWI axis fastest, DWMRI_gradient_NNNN = g, DWMRI_b-value = b, identity space
  directions and measurement frame) for Teem tend estim -B kvp -knownB0 false (S0 estimated
  with the tensor, as ours and the others do); output 7 values (confidence xx xy xz yy yz zz).
- DIPY gets the signals and the same g (the bvec file read back with its x flip undone) and
  fits in process: TensorModel(gradient_table(bvals, g), fit_method=...).fit(data).
- Ours: Testing/Benchmarks/BenchTensorFit --fit (the core in process, 1 and 2 threads, std::thread).
Errors against the truth per voxel (eigenvalues clamped at 0): |FA - FA_true|, |MD - MD_true| / MD_true, the angle of e1 to
the true e1 (degrees, over the voxels with true cl >= 0.25 where e1 is defined); mean and 95th
percentile. Rates: voxels / s; ours in process; MRtrix3 and Teem: (whole run - the same run on
a 1-voxel file) so that start-up and the fixed costs drop out; DIPY: its fit() call.
Prints one Markdown table per condition."""
import argparse
import os
import subprocess
import sys
import time

import numpy as np
import nibabel as nib

METHODS = ["OLS", "WLS", "IWLS", "NLLS"]


def directions(n):
    golden = np.pi * (3 - np.sqrt(5.0))
    i = np.arange(n)
    z = 1 - (i + 0.5) / n
    r = np.sqrt(1 - z * z)
    return np.stack([r * np.cos(golden * i), r * np.sin(golden * i), z], axis=1)


def truth(voxels, rng):
    md = rng.uniform(0.6e-3, 1.0e-3, voxels)
    cl = rng.uniform(0, 0.7, voxels)
    cp = rng.uniform(0, 1, voxels) * (0.7 - cl)
    cs = 1 - cl - cp
    tr = 3 * md
    l3 = cs * tr / 3
    l2 = l3 + cp * tr / 2
    l1 = l2 + cl * tr
    q, _ = np.linalg.qr(rng.normal(size=(voxels, 3, 3)))
    d = np.einsum("nij,nj,nkj->nik", q, np.stack([l1, l2, l3], axis=1), q)
    return d, cl


def signals(d, b, g, snr, rng):
    bvals = np.concatenate([[0.0], np.full(len(g), b)])
    gg = np.concatenate([np.zeros((1, 3)), g])
    s = 1000 * np.exp(-bvals[None, :] * np.einsum("vi,nij,vj->nv", gg, d, gg))
    if np.isfinite(snr):
        sigma = 1000 / snr
        s = np.hypot(s + rng.normal(0, sigma, s.shape), rng.normal(0, sigma, s.shape))
    return bvals, gg, s


def write_files(work, name, bvals, gg, s, shape):
    """NIfTI + bval/bvec and NRRD of the signals s (voxels x volumes, x fastest in voxels)."""
    v = s.shape[1]
    vol = s.reshape(shape[2], shape[1], shape[0], v).transpose(2, 1, 0, 3).astype(np.float32)
    img = nib.Nifti1Image(vol, np.eye(4))
    img.header.set_qform(np.eye(4), code=1)
    img.header.set_sform(np.eye(4), code=1)
    base = os.path.join(work, name)
    nib.save(img, base + ".nii")
    flipped = gg * np.array([-1.0, 1.0, 1.0])  # FSL: x flipped when det(affine) > 0
    np.savetxt(base + ".bvec", flipped.T, fmt="%.10f")
    np.savetxt(base + ".bval", bvals[None, :], fmt="%g")
    s.astype(np.float32).tofile(base + ".raw")
    bmax = bvals.max()
    with open(base + ".nhdr", "w") as f:
        f.write("NRRD0005\ntype: float\ndimension: 4\nspace: right-anterior-superior\n")
        f.write("sizes: %d %d %d %d\n" % (v, shape[0], shape[1], shape[2]))
        f.write("space directions: none (1,0,0) (0,1,0) (0,0,1)\n")
        f.write("kinds: list space space space\nendian: little\nencoding: raw\n")
        f.write("space origin: (0,0,0)\nmeasurement frame: (1,0,0) (0,1,0) (0,0,1)\n")
        f.write("data file: %s.raw\nmodality:=DWMRI\nDWMRI_b-value:=%g\n" % (name, bmax))
        for i, (b, g) in enumerate(zip(bvals, gg)):
            g = g * np.sqrt(b / bmax)  # NRRD DWI: b scales with |g|^2
            f.write("DWMRI_gradient_%04d:=%.10f %.10f %.10f\n" % (i, g[0], g[1], g[2]))
    with open(base + ".scheme", "w") as f:
        for b, g in zip(bvals, gg):
            f.write("%g %.17g %.17g %.17g\n" % (b, g[0], g[1], g[2]))
    s.astype(np.float64).tofile(base + ".f64")
    return base


def run(cmd, repeats=1):
    """Seconds of the fastest of `repeats` runs of `cmd` (a shared machine: best of N)."""
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        best = min(best, time.perf_counter() - t)
    return best


def tensors_from6(t6, order):
    xx, a, b, c, e, f = (t6[:, k] for k in range(6))
    if order == "mrtrix":  # xx yy zz xy xz yz
        xx, yy, zz, xy, xz, yz = xx, a, b, c, e, f
    else:  # nrrd: xx xy xz yy yz zz
        xy, xz, yy, yz, zz = a, b, c, e, f
    return np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], axis=1).reshape(-1, 3, 3)


def peers(base, tiny, voxels, shape, repeats):
    """{name: (tensors n x 3 x 3, voxels per second)} of MRtrix3 and Teem; the runs (and their
    1-voxel runs) of the goal's methods, OLS and WLS, the best of `repeats`, the others once."""
    out = {}
    # dwi2tensor: -ols sets the initial fit only, -iter the reweightings after it (default 2);
    # its default initial WLS weighs by the measured signals squared (ours: by the OLS fit).
    for name, extra in (("MRtrix3 OLS", ["-ols", "-iter", "0"]), ("MRtrix3 WLS", ["-iter", "0"]),
                        ("MRtrix3 IWLS", [])):
        times = []
        for b in (base, tiny):
            cmd = ["dwi2tensor", "-quiet", "-force", "-nthreads", "2", "-fslgrad", b + ".bvec",
                   b + ".bval"] + extra + [b + ".nii", b + "-mrtrix.nii"]
            times.append(run(cmd, 1 if name == "MRtrix3 IWLS" else repeats))
        t = np.asarray(nib.load(base + "-mrtrix.nii").dataobj, dtype=np.float64)
        t6 = t.transpose(2, 1, 0, 3).reshape(-1, 6)
        out[name] = (tensors_from6(t6, "mrtrix"), voxels / max(times[0] - times[1], 1e-9))
    for name, est in (("Teem OLS", "lls"), ("Teem WLS", "wls"), ("Teem NLLS", "nls")):
        times = []
        try:
            for b in (base, tiny):
                cmd = ["teem-tend", "estim", "-est", est, "-B", "kvp", "-knownB0", "false",
                       "-t", "-1", "-i", b + ".nhdr", "-o", b + "-teem.nrrd"]
                times.append(run(cmd, repeats if est == "lls" else 1))
        except subprocess.CalledProcessError as e:
            # Debian's Teem 1.12 nls stops at the first voxel ("got bad args: sigma 0, ...,
            # B0 nan" with -knownB0 false); said in the table rather than hidden.
            lines = e.stderr.decode(errors="replace").strip().splitlines()
            out[name] = lines[-1].strip() if lines else "failed"
            continue
        t7 = read_teem(base + "-teem.nrrd", voxels)
        out[name] = (tensors_from6(t7[:, 1:], "nrrd"), voxels / max(times[0] - times[1], 1e-9))
    return out


def read_teem(path, voxels):
    with open(path, "rb") as f:
        data = f.read()
    header, _, body = data.partition(b"\n\n")
    assert b"encoding: raw" in header and b"type: float" in header, header
    return np.frombuffer(body, dtype="<f4").reshape(voxels, 7).astype(np.float64)


def dipy_fits(bvals, gg, s, repeats):
    from dipy.core.gradients import gradient_table
    from dipy.reconst.dti import TensorModel
    import warnings
    gtab = gradient_table(bvals, gg, b0_threshold=10)
    out = {}
    for method in ("OLS", "WLS", "NLLS"):
        model = TensorModel(gtab, fit_method=method)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            # DIPY 1.6's NLLS breaks on more than its 10000-voxel step (its OLS start returns
            # 7 columns into a 12-column buffer), so every method fits 10000 voxels a call.
            best = np.inf
            for _ in range(1 if method == "NLLS" else repeats):  # goal: OLS, WLS
                t = time.perf_counter()
                q = np.concatenate([np.asarray(model.fit(s[i:i + 10000]).quadratic_form)
                                    for i in range(0, len(s), 10000)])
                best = min(best, time.perf_counter() - t)
        out["DIPY " + method] = (q.reshape(-1, 3, 3), len(s) / best)
    return out


def ours(build, base, voxels):
    """Our rates: BenchTensorFit --fit reports the fastest of 5 fits in one process."""
    out = {}
    exe = os.path.join(build, "bin", "BenchTensorFit")
    for m, name in enumerate(METHODS):
        rates = []
        for threads in (1, 2):
            r = subprocess.run([exe, "--fit", base + ".scheme", base + ".f64", str(voxels), str(m),
                                str(threads), base + "-ours.f64"], check=True,
                               capture_output=True, text=True)
            rates.append(float(r.stdout.split()[-1]))
        o = np.fromfile(base + "-ours.f64").reshape(voxels, 8)
        out["ours " + name] = (tensors_from6(o[:, :6], "nrrd"), rates[1], rates[0],
                               int(np.sum(o[:, 7] == 3)))
    return out


def measures(d):
    # Eigenvalues clamped at 0 for FA and MD, for every program alike, as DTI Tensor Measures
    # (DTIMeasures.h) and DIPY (min_diffusivity) do: a fit with a negative eigenvalue would
    # otherwise count an FA above 1 against whichever program does not clamp.
    w, v = np.linalg.eigh(np.nan_to_num(d))
    w = np.maximum(w, 0)
    md = w.mean(axis=1)
    den = np.sqrt((w ** 2).sum(axis=1))
    fa = np.sqrt(1.5) * np.sqrt(((w - md[:, None]) ** 2).sum(axis=1)) / np.where(den > 0, den, 1)
    return fa, md, v[:, :, 2]


def errors(d, ref, cl):
    fa, md, e1 = measures(d)
    fa0, md0, e10 = measures(ref)
    dfa = np.abs(fa - fa0)
    dmd = np.abs(md - md0) / md0
    ang = np.degrees(np.arccos(np.clip(np.abs((e1 * e10).sum(axis=1)), 0, 1)))[cl >= 0.25]
    stats = lambda x: (np.mean(x), np.percentile(x, 95))
    return stats(dfa) + stats(dmd) + stats(ang)


def condition(args, b, ndir, snr, rng):
    name = "b%d-%d-snr%s" % (b, ndir, "inf" if not np.isfinite(snr) else "%d" % snr)
    n = args.voxels
    shape = (50, 40, n // 2000)
    n = shape[0] * shape[1] * shape[2]
    d, cl = truth(n, rng)
    g = directions(ndir)
    bvals, gg, s = signals(d, b, g, snr, rng)
    base = write_files(args.work, name, bvals, gg, s, shape)
    tiny = write_files(args.work, name + "-tiny", bvals, gg, s[:1], (1, 1, 1))
    results = ours(args.build, base, n)
    rows = [(k, v[0], v[1], v[2], v[3]) for k, v in results.items()]
    failures = []
    for k, v in peers(base, tiny, n, shape, args.repeats).items():
        if isinstance(v, str):
            failures.append((k, v))
        else:
            rows.append((k, v[0], v[1], None, None))
    # DIPY reads the bvecs as written and undoes FSL's x flip (identity affine, det > 0).
    bvec = np.loadtxt(base + ".bvec").T * np.array([-1.0, 1.0, 1.0])
    for k, v in dipy_fits(np.loadtxt(base + ".bval"), bvec, s, args.repeats).items():
        rows.append((k, v[0], v[1], None, None))
    print("\n### b = %d, %d directions, SNR %s, %d voxels\n" % (b, ndir, name.split("snr")[1], n))
    print("| method | FA err mean | FA err p95 | MD rel err mean | MD p95 | e1 deg mean | "
          "e1 deg p95 | voxels/s (2 thr) | voxels/s (1 thr) | failed |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    summary = {}
    for k, t, rate2, rate1, failed in rows:
        e = errors(t, d, cl)
        summary[k] = (e, rate2)
        print("| %s | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %s | %s |" % (
            (k,) + e + (rate2, "%.3g" % rate1 if rate1 else "", "" if failed is None else failed)))
    GOALS.append((name, summary))
    for k, why in failures:
        print("| %s | failed: %s |||||||||" % (k, why.replace("|", "/")))
    sys.stdout.flush()


GOALS = []
# The peers' same methods. Teem's "wls" refits once more after its first weighted fit (-wlsi 1
# by default): an iterated WLS, so it is compared with our IWLS, not with our single WLS.
SAME = {"OLS": ("MRtrix3 OLS", "Teem OLS", "DIPY OLS"), "WLS": ("MRtrix3 WLS", "DIPY WLS"),
        "IWLS": ("MRtrix3 IWLS", "Teem WLS"), "NLLS": ("DIPY NLLS", "Teem NLLS")}


def goal_table():
    """Ours against the peers' same method: the ratio of our mean error to the best peer's (FA,
    MD, e1; <= 1 is at least as accurate) and our 2-thread rate over the fastest peer's."""
    print("\n### Goal check: our mean error / best peer's, our rate / fastest peer's\n")
    print("| condition | method | FA | MD | e1 | speed |\n|---|---|---|---|---|---|")
    for name, summary in GOALS:
        for method, peers_ in SAME.items():
            have = [summary[p] for p in peers_ if p in summary]
            if not have:
                continue
            ours_e, ours_rate = summary["ours " + method]
            ratio = []
            for k, floor in ((0, 1e-9), (2, 1e-9), (4, 1e-6)):  # rounding level: FA, MD, deg
                best = min(h[0][k] for h in have)
                ratio.append("%.3f" % (ours_e[k] / best) if max(best, ours_e[k]) > floor else
                             "both < %g" % floor)
            print("| %s | %s | %s | %s | %s | %.2fx |" % ((name, method) + tuple(ratio) + (
                ours_rate / max(h[1] for h in have),)))


def plot(table, out):
    """Log-log plot of e1 error (mean, degrees) against voxels/s (2 threads for ours) from
    the Markdown this script printed (so the plot can be redrawn from the table in docs/)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    conditions, current = {}, None
    for line in open(table):
        if line.startswith("### b ="):
            current = line[4:].strip()
            conditions[current] = []
        elif current and line.startswith("| ") and "failed:" not in line:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            try:
                conditions[current].append((cells[0], float(cells[5]), float(cells[7])))
            except (ValueError, IndexError):
                pass
    noisy = [c for c in conditions if "SNR 20," in c] or [c for c in conditions if "inf" not in c]
    fig, axes = plt.subplots(1, len(noisy[:4]), figsize=(4.2 * len(noisy[:4]), 4), squeeze=False)
    for ax, name in zip(axes[0], noisy[:4]):
        for method, e1, rate in conditions[name]:
            ours = method.startswith("ours")
            ax.loglog(rate, e1, "o" if ours else "s", mfc=None if ours else "none",
                      color="C%d" % (["OLS", "WLS", "IWLS", "NLLS"].index(method.split()[-1])))
            ax.annotate(method, (rate, e1), fontsize=6, xytext=(3, 2), textcoords="offset points")
        ax.set_title(name.split(",")[0] + "," + name.split(",")[1] + "," + name.split(",")[2],
                     fontsize=8)
        ax.set_xlabel("voxels / s")
        ax.set_ylabel("e1 error, mean (degrees)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--plot", nargs=2, metavar=("TABLE_MD", "OUT_PNG"),
                   help="only draw the error/rate plot from a table this script printed")
    p.add_argument("--build", default="build")
    p.add_argument("--voxels", type=int, default=20000)
    p.add_argument("--full", action="store_true", help="100000 voxels per condition")
    p.add_argument("--work", default="/tmp/tensor-fit-bench")
    p.add_argument("--only", default="", help="comma list like b1000-30-snr20")
    p.add_argument("--repeats", type=int, default=3,
                   help="the peers' OLS and WLS runs: the best of this many (ours: of 5 fits)")
    args = p.parse_args()
    if args.plot:
        return plot(*args.plot)
    if args.full:
        args.voxels = 100000
    args.voxels = max(2000, args.voxels // 2000 * 2000)
    os.makedirs(args.work, exist_ok=True)
    only = [x for x in args.only.split(",") if x]
    rng = np.random.default_rng(17)
    print("tensor_fit.py: %d voxels per condition, best of %d runs, %s" % (
        args.voxels, args.repeats, time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())))
    for b in (1000, 3000):
        for ndir in (30, 64):
            for snr in (np.inf, 40, 20, 10):
                key = "b%d-%d-snr%s" % (b, ndir, "inf" if not np.isfinite(snr) else "%d" % snr)
                if not only or key in only:
                    condition(args, b, ndir, snr, rng)
    goal_table()


if __name__ == "__main__":
    main()
