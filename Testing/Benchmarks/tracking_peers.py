"""MRtrix3 (tckgen Tensor_Det, Tensor_Det -rk4, FACT) and DIPY 1.6 (EuDX deterministic tracking)
on the field, seeds and steps of tracking_benchmark.py. Imported by it; not run on its own.

A field is (n, origin, spacing, d): n = (nx, ny, nz) voxels, d[k, j, i] = 3x3 tensor (mm^2/s) of
voxel (i, j, k), whose centre is at world origin + spacing * (i, j, k) (node-centred, as in
vtkImageData). Every file written here says that through its affine; world = RAS = scanner space.

How each peer gets the SAME seeds (1000 arbitrary world points):
- MRtrix3 3.0.3 has no seed list. Each seed is a mask image with one voxel set, whose centre is
  the seed, given as `-seed_grid_per_voxel seedN.nii 1`: a 1x1x1 grid per voxel puts the seed
  exactly at that centre (to float32: NIfTI stores the affine in single precision, ~1e-6 mm),
  deterministic, once per seed (1000 options on one command line). `-output_seeds` says which
  seed each streamline came from (the output is not in seed order with 2 threads). Timing
  uses another seed set (see mrtrix()).
- DIPY: the world points with the field's affine (LocalTracking maps them to voxel
  coordinates, voxel centres at integers, and its output back to world).
"""
import os
import statistics
import time

import numpy as np

B_VALUE = 1000.0  # s/mm^2
S0 = 1000.0


def affine_of(origin, spacing):
    a = np.eye(4)
    a[:3, :3] = np.diag(spacing)
    a[:3, 3] = origin
    return a


def gradient_directions(count=60):
    """`count` unit vectors spread over a hemisphere (Fibonacci spiral), deterministic."""
    i = np.arange(count) + 0.5
    z = 1.0 - i / count  # (0, 1]: a hemisphere suffices (the signal is even in g)
    phi = np.pi * (3.0 - np.sqrt(5.0)) * i
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def eigen(d):
    """e1 and FA of every voxel (d in k, j, i order); e1 = 0 where FA = 0."""
    w, v = np.linalg.eigh(d)
    e1 = v[..., :, 2]
    md = w.mean(axis=-1, keepdims=True)
    fa = np.sqrt(1.5 * ((w - md) ** 2).sum(-1) / np.maximum((w ** 2).sum(-1), 1e-300))
    e1 = np.where(fa[..., None] > 1e-9, e1, 0.0)
    return e1, fa


def to_ijk(a):
    """(k, j, i, ...) array -> (i, j, k, ...) for NIfTI."""
    return np.ascontiguousarray(a.transpose((2, 1, 0) + tuple(range(3, a.ndim))))


def write_inputs(folder, field, seed_points):
    """DWI series (+ gradient table), FA-scaled e1 image, and the one-voxel seed masks."""
    import nibabel as nib
    n, origin, spacing, d = field
    affine = affine_of(origin, spacing)
    g = gradient_directions()
    # S = S0 exp(-b g^T D g); b0 first. The gradient table is in scanner (world) coordinates,
    # the frame of the tensors.
    adc = np.einsum("na,...ab,nb->...n", g, d, g)
    dwi = np.concatenate([np.full(d.shape[:3] + (1,), S0), S0 * np.exp(-B_VALUE * adc)], axis=-1)
    nib.save(nib.Nifti1Image(to_ijk(dwi).astype(np.float32), affine), os.path.join(folder, "dwi.nii"))
    with open(os.path.join(folder, "grad.b"), "w") as f:
        f.write("0 0 0 0\n")
        for v in g:
            f.write("%.17g %.17g %.17g %g\n" % (v[0], v[1], v[2], B_VALUE))
    e1, fa = eigen(d)
    nib.save(nib.Nifti1Image(to_ijk(e1 * fa[..., None]).astype(np.float32), affine),
             os.path.join(folder, "e1fa.nii"))
    seed_folder = os.path.join(folder, "seeds")
    os.makedirs(seed_folder, exist_ok=True)
    # 3x3x3 masks with the centre voxel set: tckgen 3.0.3 gives no seed for a 1x1x1 mask (and
    # none for the first voxel of a 2x1x1 one), found by trying.
    mask = np.zeros((3, 3, 3), np.uint8)
    mask[1, 1, 1] = 1
    for s, p in enumerate(seed_points):
        a = affine_of(np.asarray(p) - np.asarray(spacing), spacing)  # voxel (1, 1, 1) = the seed
        nib.save(nib.Nifti1Image(mask, a),
                 os.path.join(seed_folder, "s%04d.nii" % s))
    return e1, fa


def write_timing_mask(folder, inner, outer):
    """The timing workload of tckgen: one mask on its own 1 mm grid in the plane z = 0, every
    grid point with inner <= r <= outer set (the radii of the 1000 seeds, ~2450 seeds), seeded
    once per voxel at its centre. One image instead of 1000: no per-seed loading cost."""
    import nibabel as nib
    m = int(np.ceil(outer))
    x = np.arange(-m, m + 1, dtype=float)
    r = np.hypot(x[:, None], x[None, :])
    mask = np.zeros((len(x), len(x), 3), np.uint8)
    mask[:, :, 1] = (r >= inner) & (r <= outer)
    nib.save(nib.Nifti1Image(mask, affine_of((-m, -m, -1.0), (1.0, 1.0, 1.0))),
             os.path.join(folder, "annulus.nii"))
    return int(mask.sum())


def seed_options(folder, indices):
    out = []
    for s in indices:
        out += ["-seed_grid_per_voxel", os.path.join(folder, "seeds", "s%04d.nii" % s), "1"]
    return out


def read_output_seeds(path):
    """tckgen -output_seeds: streamline index -> seed position (scanner mm)."""
    seeds = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            parts = [p for p in line.replace(",", " ").split()]
            try:
                values = [float(p) for p in parts]
            except ValueError:
                continue  # the header line
            seeds[int(values[0])] = np.array(values[2:5])
    return seeds


def mrtrix(folder, algorithm, rk4, step, length, repeat, timed_run, threads=2, timed=True):
    """tckgen, `length` mm per half (-maxlength 2 x length: MRtrix3's limit is on the whole
    streamline). Accuracy: one run on the 1000 seeds. Returns those streamlines (world mm), the
    seed of each, and for the speed the wall and CPU seconds and the points they bought.
    timed_run(cmd, cwd) -> (wall, CPU).

    Speed: loading 1000 seed masks costs tckgen ~5 s, far more than tracking them, and neither
    a one-seed run nor a one-step run subtracts it reliably (the difference drowns in the
    noise). So the timed workload is the annulus mask of write_timing_mask (same field, step,
    length, radii; ~2450 seeds from one image), median of `repeat` runs, minus the median
    one-seed run (start-up, loading the DWI): rate = (points - one-seed points) / (time -
    one-seed time)."""
    import nibabel as nib
    count = len(os.listdir(os.path.join(folder, "seeds")))
    source = ["e1fa.nii"] if algorithm == "FACT" else ["dwi.nii", "-grad", "grad.b"]

    def run(seeding, out):
        cmd = (["tckgen", "-algorithm", algorithm] + source + [out, "-force", "-quiet",
               "-nthreads", str(threads), "-step", str(step), "-angle", "89", "-cutoff", "0.1",
               "-minlength", "0", "-maxlength", str(2 * length), "-output_seeds", out + ".seeds"] +
               (["-rk4"] if rk4 else []) + seeding)
        return timed_run(cmd, folder)

    def median(runs):
        runs = list(runs)
        return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)

    def points(out):
        return sum(len(l) for l in nib.streamlines.load(os.path.join(folder, out)).streamlines)

    run(seed_options(folder, range(count)), "all.tck")
    lines = list(nib.streamlines.load(os.path.join(folder, "all.tck")).streamlines)
    seeds = read_output_seeds(os.path.join(folder, "all.tck.seeds"))
    seeds = [seeds.get(i) for i in range(len(lines))]
    if not timed:
        return lines, seeds, float("nan"), float("nan"), 0
    annulus = ["-seed_grid_per_voxel", "annulus.nii", "1"]
    full, full_cpu = median(run(annulus, "timed.tck") for _ in range(repeat))
    one, one_cpu = median(run(seed_options(folder, [count // 2]), "one.tck")
                          for _ in range(repeat))
    return (lines, seeds, max(full - one, 1e-9), max(full_cpu - one_cpu, 1e-9),
            points("timed.tck") - points("one.tck"))


def dipy_eudx(field, seed_points, step, length, repeat):
    """DIPY 1.6 LocalTracking with the EuDX direction getter (PeaksAndMetrics) on one peak per
    voxel. The peak directions are the voxels' exact e1: EuDX picks peaks as vertices of a
    sphere, so the 'sphere' here is the set of all voxels' e1 (no discretisation); EuDX
    interpolates them trilinearly (sign-aligned). Stop: FA < 0.1 (ThresholdStoppingCriterion,
    trilinear FA). Fixed-step Euler, `length` mm per half. Time: the tracking only, in process."""
    from dipy.core.sphere import Sphere
    from dipy.direction.peaks import PeaksAndMetrics
    from dipy.tracking.local_tracking import LocalTracking
    from dipy.tracking.stopping_criterion import ThresholdStoppingCriterion
    from dipy.tracking.streamline import Streamlines

    n, origin, spacing, d = field
    e1, fa = eigen(d)
    e1, fa = to_ijk(e1), to_ijk(fa)
    flat = e1.reshape(-1, 3).copy()
    zero = np.linalg.norm(flat, axis=1) == 0
    flat[zero] = (1.0, 0.0, 0.0)  # unused: peak value 0 there
    pam = PeaksAndMetrics()
    pam.sphere = Sphere(xyz=flat)
    pam.peak_indices = np.where(zero, -1, np.arange(len(flat))).reshape(fa.shape + (1,)).astype(np.int32)
    pam.peak_values = fa[..., None].astype(np.float64)
    pam.peak_dirs = e1[..., None, :].astype(np.float64)
    pam.qa = pam.peak_values
    pam.ang_thr = 89.0
    pam.qa_thr = 0.1
    pam.total_weight = 0.5
    criterion = ThresholdStoppingCriterion(np.ascontiguousarray(fa, dtype=np.float64), 0.1)
    affine = affine_of(origin, spacing)

    def run():
        cpu, start = time.process_time(), time.perf_counter()
        lines = Streamlines(LocalTracking(pam, criterion, seed_points, affine, step_size=step,
                                          max_cross=1, maxlen=int(round(length / step)),
                                          fixedstep=True, return_all=True))
        return time.perf_counter() - start, time.process_time() - cpu, lines

    runs = [run() for _ in range(repeat)]
    seconds = statistics.median(r[0] for r in runs)
    cpu = statistics.median(r[1] for r in runs)
    lines = list(runs[0][2])
    return lines, list(seed_points), seconds, cpu


# --- Conventions check: a straight oblique bundle on anisotropic voxels, off-centre. ---------
# A circle around the z axis maps to itself under x -> -x, y -> -y (LPS <-> RAS) and under
# swapping x and y, so the circle errors detect a half-voxel offset but not a flip. This field
# does: its direction has three different non-zero components, the grid is off-centre and its
# voxels are 1 x 1 x 2 mm, so a flipped or swapped axis, a misread spacing or a shifted voxel
# centre moves the fibers off the exact line through their seed by millimetres.
OBLIQUE_DIRECTION = np.array([0.6, 0.7, 0.4]) / np.linalg.norm([0.6, 0.7, 0.4])


def oblique_field():
    n = (48, 40, 16)
    origin = np.array([5.0, -7.0, 3.0])
    spacing = (1.0, 1.0, 2.0)
    u = OBLIQUE_DIRECTION
    d = np.broadcast_to(0.3e-3 * np.eye(3) + 1.4e-3 * np.outer(u, u), (n[2], n[1], n[0], 3, 3))
    return n, origin, spacing, np.array(d)


def oblique_seeds(count=100):
    n, origin, spacing, _ = oblique_field()
    extent = np.asarray(spacing) * (np.asarray(n) - 1)
    rng = np.random.default_rng(4)
    return origin + extent * rng.uniform(0.3, 0.7, size=(count, 3))


def line_errors(lines, seeds):
    """Distance of every point to the line through its fiber's seed along the exact direction;
    also the fraction of fibers whose seed is one of their points (within 1e-4 mm)."""
    u = OBLIQUE_DIRECTION
    errors, through_seed = [], 0
    for line, seed in zip(lines, seeds):
        if seed is None:
            continue
        v = np.asarray(line) - seed
        errors.append(np.linalg.norm(v - np.outer(v @ u, u), axis=1))
        through_seed += np.linalg.norm(v, axis=1).min() < 1e-4
    errors = np.concatenate(errors)
    return errors.mean(), errors.max(), through_seed / max(len(lines), 1)
