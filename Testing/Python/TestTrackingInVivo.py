"""DTI Fiber Tracking on real in-vivo tensors: identical physics gives
identical fibers.

The b = 3000 crop of MRtrix3's test data (Testing/Data/invivo/dwi-6x8x9.mif, 6x8x9 voxels of
2.5 mm, oblique; noisy: some voxels fit non-positive-definite) is fitted with MRtrix3
`dwi2tensor` at test time and written as four physically identical NRRD files (double samples):
oblique RAS; LPS with a measurement frame (the voxel axes: tensors stored as M^T S D S M); the
voxel axes permuted (k, i, j) with i mirrored; permuted and mirrored again in LPS with a
permuted frame. The DTI Nrrd Reader brings each back to RAS. Seeded at the 432 voxel centres
(world points, the same for every file), every variant must keep the same seeds and give the
same fibers to 1e-5 mm (seen: 4e-14 mm), and moving every seed by 1e-9 mm must keep the same
seeds and fibers (seen: 2.3e-9 mm). The rounding-dependent rule of the issue (which 8 voxels
floor() picked were tested) changed 42 -> 33 rejected seeds and 56 -> 62 fibers with such a
move. MRtrix's transform is printed to 4-6 digits, so its rotation is orthonormalised first
(otherwise the frame M is not orthogonal and the variants differ by 1e-6 relative)."""
import os

import nibabel
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import dtitest
import nrrdtest
from dtitest import check

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("TrackingInVivo")
mif = os.path.join(nrrdtest.DATA, "invivo", "dwi-6x8x9.mif")
tensor_mif, tensor_nii = os.path.join(work, "dt.mif"), os.path.join(work, "dt.nii")
nrrdtest.run(nrrdtest.tool("dwi2tensor"), "-quiet", "-force", mif, tensor_mif)
nrrdtest.run(nrrdtest.tool("mrconvert"), "-quiet", "-force", "-datatype", "float64le",
             "-strides", "1,2,3,4", tensor_mif, tensor_nii)
T = np.array(nrrdtest.run(nrrdtest.tool("mrinfo"), "-transform", mif).split(),
             dtype=float).reshape(4, 4)
spacing = float(nrrdtest.run(nrrdtest.tool("mrinfo"), "-spacing", mif).split()[0])
U, _, Vt = np.linalg.svd(T[:3, :3])
R, t = U @ Vt, T[:3, 3]
check(not np.allclose(R, np.eye(3), atol=1e-3), "the crop is oblique")
# MRtrix tensors: Dxx Dyy Dzz Dxy Dxz Dyz in scanner (RAS) coordinates, index i j k c.
xx, yy, zz, xy, xz, yz = np.moveaxis(np.asarray(nibabel.load(tensor_nii).get_fdata()), 3, 0)
D = np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], -1).reshape(xx.shape + (3, 3))
nx, ny, nz = xx.shape
negative = int(np.sum(np.linalg.eigvalsh(D.reshape(-1, 3, 3))[:, 0] < 0))
check(negative > 0, "%d of %d fitted voxels are non-positive-definite" % (negative, D[..., 0, 0].size))


def fmt(v):
    return "(%s)" % ",".join("%.17g" % x for x in v)


def write(path, space, S, M, perm, flip):
    """The tensors as NRRD: file axis a is voxel axis perm[a], mirrored when flip[a]; world
    space S (RAS -> file space); tensors measured in the frame M (columns)."""
    A = S @ R * spacing
    corner = np.zeros(3)
    directions = []
    data = np.transpose(D, list(perm) + [3, 4])
    for a in range(3):
        column = A[:, perm[a]]
        if flip[a]:
            corner[perm[a]] = D.shape[perm[a]] - 1
            column = -column
            data = np.flip(data, a)
        directions.append(column)
    F = np.einsum("ji,abcjk,kl->abcil", M, np.einsum("ij,abcjk,kl->abcil", S, data, S), M)
    values = np.stack([np.ones(F.shape[:3]), F[..., 0, 0], F[..., 0, 1], F[..., 0, 2],
                       F[..., 1, 1], F[..., 1, 2], F[..., 2, 2]], -1)
    header = ["NRRD0005", "type: double", "dimension: 4", "space: " + space,
              "sizes: 7 %d %d %d" % data.shape[:3],
              "space directions: none " + " ".join(fmt(d) for d in directions),
              "kinds: 3D-masked-symmetric-matrix space space space", "endian: little",
              "encoding: raw", "space origin: " + fmt(S @ (t + R @ (corner * spacing))),
              "measurement frame: " + " ".join(fmt(M[:, c]) for c in range(3))]
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n\n").encode())
        f.write(np.ascontiguousarray(np.transpose(values, (2, 1, 0, 3))).astype("<f8").tobytes())


I, L = np.eye(3), np.diag([-1.0, -1.0, 1.0])
VARIANTS = {
    "oblique RAS": ("right-anterior-superior", I, I, (0, 1, 2), (0, 0, 0)),
    "LPS, measurement frame": ("left-posterior-superior", L, L @ R, (0, 1, 2), (0, 0, 0)),
    "permuted (k, i, j), i mirrored": ("right-anterior-superior", I, I, (2, 0, 1), (0, 1, 0)),
    "permuted (j, k, i), LPS, frame": ("left-posterior-superior", L, (L @ R)[:, [1, 2, 0]],
                                       (1, 2, 0), (1, 0, 1)),
}
k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
seeds = t + (np.stack([i.ravel(), j.ravel(), k.ravel()], 1) * spacing) @ R.T


def track(path, points, **properties):
    """{seed id: fiber points}, {rejection reason: seeds} for the NRRD file and seeds."""
    reader = simple.DTINrrdReader(FileName=path)
    tracking = simple.DTIFiberTracking(Input=reader, SeedSource=dtitest.seed_source(points),
                                       **properties)
    if "OutputPrecision" in tracking.ListProperties():  # builds before 1fc0777: always double
        tracking.OutputPrecision = 1
    out = dtitest.fetch(tracking)
    fibers = {}
    if out.GetNumberOfCells():
        pts = vtk_to_numpy(out.GetPoints().GetData())
        ids = vtk_to_numpy(out.GetCellData().GetArray("SeedId"))
        offsets = vtk_to_numpy(out.GetLines().GetOffsetsArray())
        conn = vtk_to_numpy(out.GetLines().GetConnectivityArray())
        for c in range(out.GetNumberOfCells()):
            fibers[int(ids[c])] = pts[conn[offsets[c]:offsets[c + 1]]]
    r = out.GetFieldData().GetArray("RejectedSeeds")
    rejected = {r.GetComponentName(q): int(r.GetComponent(0, q))
                for q in range(r.GetNumberOfComponents()) if r.GetComponent(0, q)}
    simple.Delete(tracking)
    simple.Delete(reader)
    return fibers, rejected


def same(label, a, b, tolerance):
    check(sorted(a) == sorted(b), "%s: the same %d seeds give fibers (%d)" % (label, len(a), len(b)))
    shapes = all(a[s].shape == b[s].shape for s in a if s in b)
    check(shapes, "%s: every fiber has the same number of points" % label)
    if shapes and a:
        worst = max(np.abs(a[s] - b[s]).max() for s in a if s in b)
        check(np.isfinite(worst) and worst <= tolerance,
              "%s: the same fibers (max %.2g mm, tolerance %g mm)" % (label, worst, tolerance))


results = {}
for name, variant in VARIANTS.items():
    path = os.path.join(work, name.split()[0].strip(",") + "-%d.nrrd" % len(results))
    write(path, *variant)
    results[name] = track(path, seeds)
    print("    %s: %d fibers, rejected %s" % (name, len(results[name][0]), results[name][1]))
reference, rejected = results["oblique RAS"]
check(len(reference) > 50 and rejected.get("InvalidTensor", 0) > 0,
      "oblique RAS: %d fibers from %d seeds, %s" % (len(reference), len(seeds), rejected))
for name in list(VARIANTS)[1:]:
    same(name, reference, results[name][0], 1e-5)
    check(results[name][1] == rejected, "%s: the same rejected seeds by reason" % name)
ras = os.path.join(work, "oblique-0.nrrd")
for direction in (np.ones(3), -np.ones(3), np.array([1.0, -1.0, 0.5])):
    move = 1e-9 * direction / np.linalg.norm(direction)
    moved, moved_rejected = track(ras, seeds + move)
    same("seeds moved by 1e-9 mm along %s" % np.round(direction, 2), reference, moved, 1e-5)
    check(moved_rejected == rejected, "seeds moved by 1e-9 mm: the same rejected seeds")
dtitest.finish()
