"""DTI Nifti Reader: the same physical tensors written by MRtrix3 and from DIPY 1.6 in every
layout and frame give the same world tensors, the same FA and the same fibers.

Data, made for real here from one in-vivo DWI with an oblique transform (MRtrix3 test data,
dwi-msmt-15x15x11.mif, det of the voxel-to-world 3x3 > 0, so FSL's x flip applies):
- MRtrix3: dwi2tensor -ols -iter 0 (tensors in scanner axes, its order xx yy zz xy xz yz)
  exported with mrconvert (4-D, 6 volumes, description "MRtrix version: ...");
- DIPY 1.6 TensorModel (OLS) fitted on mrconvert's NIfTI of the DWI with the FSL-convention
  bvecs of mrconvert -export_grad_fsl, so in FSL's frame, saved as DIPY's 5-D intent-1005 lower
  triangle, as a 4-D lower triangle without intent (forced), as FSL's 4-D upper triangle, as a
  dtifit _V1/_V2/_V3/_L1/_L2/_L3 set (and one without _V3), and with a qform only;
- the same DWI written by mrconvert with x reversed (-stride -1,2,3: det < 0, no flip), fitted
  and saved the same way; and DIPY's own small_101D (det < 0, uint16), fitted by DIPY with its
  bval/bvec and by dwi2tensor -fslgrad (MRtrix3's reading of FSL bvecs as the oracle).
Both fits are plain OLS on the log signal, so they agree to float32 rounding (4e-7 relative at
the median) except where a DWI sample is <= 0 (the two clip the logarithm differently): those
voxels are left out of the comparisons, and so are voxels outside the MRtrix3 mask.
Coordinates are reconciled through the files' own affines (nibabel) against the reader's
origin, spacing and direction matrix; x-reversed files are compared voxel to voxel after
reversing their first index back, and fibers in world millimetres."""
import os

import numpy as np
import nibabel as nib

import dtitest
import niftitest as nt
from dtitest import check, check_close
from vtkmodules.util.numpy_support import vtk_to_numpy

simple = dtitest.load_plugin()
work = nt.temp_dir("NiftiTensors")


def path(name):
    return os.path.join(work, name)


# --- the peers' files -------------------------------------------------------------------------
nt.mrtrix("mrconvert", nt.MSMT_DWI, path("dwi.nii.gz"), "-export_grad_fsl", path("bvecs"),
          path("bvals"), "-export_grad_mrtrix", path("grad.b"))
nt.mrtrix("mrconvert", nt.MSMT_DWI, path("dwi-flip.nii.gz"), "-stride", "-1,2,3",
          "-export_grad_fsl", path("bvecs-flip"), path("bvals-flip"))
nt.mrtrix("mrconvert", nt.MSMT_MASK, path("mask.nii"))
nt.mrtrix("dwi2tensor", "-ols", "-iter", "0", nt.MSMT_DWI, path("dt.mif"))
nt.mrtrix("mrconvert", path("dt.mif"), path("mrtrix-dt.nii"))
nt.mrtrix("mrconvert", path("dt.mif"), "-stride", "-1,2,3", path("mrtrix-dt-flip.nii"))
nt.mrtrix("tensor2metric", "-fa", path("fa.mif"), path("dt.mif"))
nt.mrtrix("mrconvert", path("fa.mif"), path("fa.nii"))

dwi = nib.load(path("dwi.nii.gz"))
affine = dwi.affine
flip_affine = nib.load(path("dwi-flip.nii.gz")).affine
check(np.linalg.det(affine[:3, :3]) > 0 and np.linalg.det(flip_affine[:3, :3]) < 0,
      "the DWI's voxel-to-world det is > 0 (FSL flips x), the x-reversed copy's < 0")
mask = np.asarray(nib.load(path("mask.nii")).dataobj) > 0
good = mask & (np.asarray(dwi.dataobj) > 0).all(axis=-1)
check(good.sum() > 1500, "%d of %d masked voxels have only positive DWI samples"
      % (good.sum(), mask.sum()))

fit, _ = nt.dipy_fit(path("dwi.nii.gz"), path("bvals"), path("bvecs"))
d_fsl = fit.quadratic_form
nt.save(nt.lower(d_fsl)[:, :, :, None, :], affine, path("dipy-symmat.nii.gz"),
        intent="symmetric matrix")
nt.save(nt.lower(d_fsl), affine, path("dipy-lower4d.nii"))
nt.save(nt.upper(d_fsl), affine, path("fsl_tensor.nii.gz"))
nt.save(nt.upper(d_fsl), affine, path("fsl-qform.nii.gz"), qform_only=True)
for prefix, vectors in (("dtifit", 3), ("dtifit2", 2), ("dtifit3", 1)):
    for i in range(vectors):
        nt.save(fit.evecs[..., :, i], affine, path("%s_V%d.nii.gz" % (prefix, i + 1)))
    for i in range(3 if vectors > 1 else 1):
        nt.save(fit.evals[..., i], affine, path("%s_L%d.nii.gz" % (prefix, i + 1)))
flip_fit, _ = nt.dipy_fit(path("dwi-flip.nii.gz"), path("bvals-flip"), path("bvecs-flip"))
nt.save(nt.upper(flip_fit.quadratic_form), flip_affine, path("fsl-flip.nii.gz"))

# References, computed by the test itself: MRtrix3's tensors as nibabel reads them, and DIPY's
# fit with MRtrix3's scanner-axes gradient table (world tensors with no frame rule applied).
mr = np.asarray(nib.load(path("mrtrix-dt.nii")).dataobj, dtype=float)
reference = np.zeros(mr.shape[:3] + (3, 3))
for c, (i, j) in enumerate([(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]):
    reference[..., i, j] = reference[..., j, i] = mr[..., c]
grad = np.loadtxt(path("grad.b"))
np.savetxt(path("bvals-world"), grad[:, 3][None])
np.savetxt(path("bvecs-world"), grad[:, :3].T)
dipy_world = nt.dipy_fit(path("dwi.nii.gz"), path("bvals-world"), path("bvecs-world"))[0]
dipy_world = dipy_world.quadratic_form
check_close("test's own FSL-frame rule = DIPY fitted with world gradients",
            nt.to_world(d_fsl, affine)[good], dipy_world[good], 1e-10)


def relative(a, b):
    """Per voxel max |a - b| / max |b| over the good voxels."""
    scale = np.abs(b).max(axis=(-1, -2))
    return (np.abs(a - b).max(axis=(-1, -2)) / scale)[good]


fit_gap = relative(dipy_world, reference)
print("    DIPY (world gradients) vs MRtrix3: relative difference median %.2g, max %.2g"
      % (np.median(fit_gap), fit_gap.max()))
TOLERANCE = 2e-6  # float32 storage (6e-8) of both fits plus their measured difference
check(fit_gap.max() < TOLERANCE, "the two fits agree to %.1e relative (max %.2g)"
      % (TOLERANCE, fit_gap.max()))

# --- every file through DTI Nifti Reader ------------------------------------------------------
CASES = [  # file, reader properties, expected layout, expected frame, expected matrix source
    ("mrtrix-dt.nii", {}, "Diagonal First (MRtrix3)", "World", "sform"),
    ("mrtrix-dt-flip.nii", {}, "Diagonal First (MRtrix3)", "World", "sform"),
    ("dipy-symmat.nii.gz", {}, "Lower Triangle (NIfTI, DIPY)", "FSL Voxel", "sform"),
    ("dipy-lower4d.nii", {"TensorLayout": 1}, "Lower Triangle (NIfTI, DIPY)", "FSL Voxel",
     "sform"),
    ("fsl_tensor.nii.gz", {}, "Upper Triangle (FSL)", "FSL Voxel", "sform"),
    ("fsl-qform.nii.gz", {}, "Upper Triangle (FSL)", "FSL Voxel", "qform"),
    ("fsl-flip.nii.gz", {}, "Upper Triangle (FSL)", "FSL Voxel", "sform"),
    ("dtifit_V1.nii.gz", {}, "DTIFit Eigen Set (_V1 _L1 ...)", "FSL Voxel", "sform"),
    ("dtifit2_V1.nii.gz", {}, "DTIFit Eigen Set (_V1 _L1 ...)", "FSL Voxel", "sform"),
]
images = {}
for name, properties, layout, frame, source in CASES:
    image, log = nt.read(path(name), **properties)
    images[name] = image
    check("ERR" not in log and image.GetNumberOfPoints() == mr[..., 0].size,
          "%s: read without error, %d points" % (name, image.GetNumberOfPoints()))
    check(nt.field(image, "TensorLayout") == [layout] and nt.field(image, "TensorFrame") == [frame]
          and nt.field(image, "MatrixSource") == [source],
          "%s: %s, frame %s, matrix from the %s" % (name, layout, frame, source))
    flipped = "flip" in name
    expected = flip_affine if flipped else affine
    check_close("%s: origin, spacing, direction = the file's affine" % name,
                nt.index_to_world(image), expected, 2e-5)
    check_close("%s: field data VoxelToWorld" % name,
                nt.field(image, "VoxelToWorld").reshape(4, 4), expected, 2e-5)
    tensors = nt.tensors_ijk(image)
    if flipped:
        tensors = tensors[::-1]  # x reversed on disk: back to the reference's voxel order
    error = relative(tensors, reference).max()
    check(error < TOLERANCE, "%s: world tensors = MRtrix3's (max relative %.2g < %.0e)"
          % (name, error, TOLERANCE))
    check(nt.array_ijk(image, "Mask").min() == 1, "%s: Mask 1 everywhere (no all-zero tensor)"
          % name)
    if name.startswith(("dipy", "fsl", "dtifit")):
        dipy_error = relative(tensors, dipy_world).max()
        check(dipy_error < 1e-6, "%s: world tensors = DIPY's world fit (max relative %.2g)"
              % (name, dipy_error))

# Auto's guesses are said; the wrong frame or layout would be caught by the same comparison.
_, log = nt.read(path("fsl_tensor.nii.gz"))
check("assumed FSL dtifit's upper triangle" in log
      and nt.read.information.startswith("Guess: Upper Triangle (FSL)"),
      "a 4-D 6-volume file without intent: one warning and Layout Information say the guess")
_, log = nt.read(path("mrtrix-dt.nii"))
check("assumed MRtrix3's order" in log, "an MRtrix3 file: the guess from its description is said")
wrong_frame = nt.tensors_ijk(nt.read(path("fsl_tensor.nii.gz"), TensorFrame=1)[0])
wrong_layout = nt.tensors_ijk(nt.read(path("dipy-lower4d.nii"), TensorLayout=2)[0])
check(relative(wrong_frame, reference).max() > 0.05 and
      relative(wrong_layout, reference).max() > 0.05,
      "sensitivity: the FSL file read in World axes (%.2g) and the 4-D lower triangle read as "
      "an upper triangle (%.2g) are far from MRtrix3's"
      % (relative(wrong_frame, reference).max(), relative(wrong_layout, reference).max()))
# Auto on a 4-D lower triangle without intent: the header suggests FSL's order, the values
# (diagonal entries > 0) say lower triangle, and the reader follows the values.
image, log = nt.read(path("dipy-lower4d.nii"))
error = relative(nt.tensors_ijk(image), reference).max()
check("the values say Lower Triangle" in log and nt.read.information.startswith(
      "Guess: Lower Triangle") and error < TOLERANCE,
      "Auto on a 4-D lower triangle: the values overrule the header's guess (max relative %.2g)"
      % error)
nt.save(mr, affine, path("mrtrix-nodescrip.nii"))
image, log = nt.read(path("mrtrix-nodescrip.nii"))
error = relative(nt.tensors_ijk(image), reference).max()
check("the values say Diagonal First" in log and error < TOLERANCE,
      "Auto on MRtrix3's order without its description: found from the values, World frame "
      "(max relative %.2g)" % error)
_, log = nt.read(path("fsl_tensor.nii.gz"))
check("upper triangle 100.0%" in log, "the FSL file: its own order has every diagonal > 0")
image, log = nt.read(path("dtifit3_V1.nii.gz"))
check(image.GetNumberOfPoints() == 0 and "dtifit3_V2.nii[.gz] (or _V3)" in log and
      "dtifit3_L2" in log, "a _V1 with only _L1 beside it: an error naming the missing files")

# Other byte orders and datatypes of the same FSL file, against nibabel's own reading of them
# (its scaled values, rotated by the test's own rule): big-endian float32, int16 with scl_slope.
upper_fsl = nt.upper(d_fsl).astype(np.float32)
big = nib.Nifti1Image(upper_fsl, affine, nib.Nifti1Header().as_byteswapped(">"))
big.header.set_qform(affine, code=1)
big.header.set_sform(affine, code=1)
nib.save(big, path("fsl-bigendian.nii"))
scaled = nib.Nifti1Image(upper_fsl, affine)
scaled.set_data_dtype(np.int16)  # nibabel picks scl_slope / scl_inter for the range
scaled.header.set_qform(affine, code=1)
scaled.header.set_sform(affine, code=1)
nib.save(scaled, path("fsl-int16.nii.gz"))
for name in ("fsl-bigendian.nii", "fsl-int16.nii.gz"):
    loaded = nib.load(path(name))
    six = loaded.get_fdata()
    mine = np.zeros(six.shape[:3] + (3, 3))
    for c, (i, j) in enumerate([(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]):
        mine[..., i, j] = mine[..., j, i] = six[..., c]
    expected = nt.to_world(mine, affine)
    image, log = nt.read(path(name))
    error = relative(nt.tensors_ijk(image), expected).max()
    slope = loaded.dataobj.slope
    check("ERR" not in log and error < 1e-6 and (slope != 1) == (name == "fsl-int16.nii.gz"),
          "%s (%s, scl_slope %.3g): world tensors = nibabel's values rotated (max relative %.2g)"
          % (name, loaded.get_data_dtype(), slope, error))

# Permuted and mirrored voxel axes (mrconvert -stride 3,-1,2: a sagittal-like storage, det < 0):
# FSL's bvecs follow the stored axes, so the fit is in another frame; MRtrix3's tensors stay in
# world. Voxels are matched through the two affines (index -> world -> the reference's index).
nt.mrtrix("mrconvert", nt.MSMT_DWI, path("dwi-perm.nii.gz"), "-stride", "3,-1,2",
          "-export_grad_fsl", path("bvecs-perm"), path("bvals-perm"))
nt.mrtrix("mrconvert", path("dt.mif"), "-stride", "3,-1,2", path("mrtrix-perm.nii"))
perm_fit, perm_affine = nt.dipy_fit(path("dwi-perm.nii.gz"), path("bvals-perm"),
                                    path("bvecs-perm"))
nt.save(nt.upper(perm_fit.quadratic_form), perm_affine, path("fsl-perm.nii.gz"))
check(np.linalg.det(perm_affine[:3, :3]) < 0 and not np.allclose(
      np.abs(perm_affine[:3, :3]).argmax(axis=0), np.abs(affine[:3, :3]).argmax(axis=0)),
      "the permuted copy: other voxel axes, det < 0")
for name in ("fsl-perm.nii.gz", "mrtrix-perm.nii"):
    image, log = nt.read(path(name))
    tensors = nt.tensors_ijk(image)
    check_close("%s: origin, spacing, direction = the file's affine" % name,
                nt.index_to_world(image), perm_affine, 2e-5)
    ijk = np.argwhere(np.ones(tensors.shape[:3], dtype=bool))
    world = ijk @ perm_affine[:3, :3].T + perm_affine[:3, 3]
    back = np.rint((world - affine[:3, 3]) @ np.linalg.inv(affine[:3, :3]).T).astype(int)
    keep = good[back[:, 0], back[:, 1], back[:, 2]]
    a = tensors[ijk[keep, 0], ijk[keep, 1], ijk[keep, 2]]
    b = reference[back[keep, 0], back[keep, 1], back[keep, 2]]
    error = (np.abs(a - b).max(axis=(-1, -2)) / np.abs(b).max(axis=(-1, -2))).max()
    check(keep.sum() == good.sum() and error < TOLERANCE,
          "%s: world tensors = MRtrix3's at the same world points (%d voxels, max relative %.2g)"
          % (name, keep.sum(), error))

# Zeros outside the brain (DIPY and dtifit write them where their mask is 0): Mask 0 there.
masked_fit, _ = nt.dipy_fit(path("dwi.nii.gz"), path("bvals"), path("bvecs"), mask=mask)
nt.save(nt.upper(masked_fit.quadratic_form), affine, path("fsl-masked.nii.gz"))
image, _ = nt.read(path("fsl-masked.nii.gz"))
zero = ~(masked_fit.quadratic_form != 0).any(axis=(-1, -2))
check(zero.sum() > 100 and np.array_equal(nt.array_ijk(image, "Mask") == 0, zero)
      and np.array_equal(zero, ~mask),
      "a fit with a mask: Mask is 0 on exactly the %d all-zero (outside the mask) voxels"
      % zero.sum())

# Voxel Space: the grid at the origin with the voxel size, tensors in the voxel axes R^T D R.
image, _ = nt.read(path("fsl_tensor.nii.gz"), OutputSpace=1)
grid = np.diag(list(np.linalg.norm(affine[:3, :3], axis=0)) + [1.0])
check_close("Voxel Space: origin 0, spacing = voxel size, axes x y z",
            nt.index_to_world(image), grid, 1e-5)
r = nt.polar(affine[:3, :3])
voxel_axes = np.einsum("ji,...jk,kl->...il", r, reference, r)
error = relative(nt.tensors_ijk(image), voxel_axes).max()
check(error < TOLERANCE, "Voxel Space: tensors = R^T D_world R (max relative %.2g)" % error)

# --- DIPY's own data: small_101D (uint16, det < 0), FSL bvecs read by DIPY and by MRtrix3 -----
small = nt.SMALL_101D
nt.mrtrix("dwi2tensor", "-ols", "-iter", "0", "-fslgrad", small + ".bvec", small + ".bval",
          small + ".nii.gz", path("small-dt.nii"))
small_fit, small_affine = nt.dipy_fit(small + ".nii.gz", small + ".bval", small + ".bvec")
check(np.linalg.det(small_affine[:3, :3]) < 0, "small_101D: det < 0 (no x flip)")
nt.save(nt.upper(small_fit.quadratic_form), small_affine, path("small-fsl.nii.gz"))
small_data = np.asarray(nib.load(small + ".nii.gz").dataobj)
small_good = (small_data > 0).all(axis=-1)
a = nt.tensors_ijk(nt.read(path("small-dt.nii"))[0])
b = nt.tensors_ijk(nt.read(path("small-fsl.nii.gz"))[0])
scale = np.abs(a).max(axis=(-1, -2))[small_good]
small_error = (np.abs(a - b).max(axis=(-1, -2))[small_good] / scale).max()
check(small_good.sum() > 500 and small_error < TOLERANCE,
      "small_101D: DIPY's fit (FSL frame) = dwi2tensor -fslgrad's (world) on %d voxels, max "
      "relative %.2g" % (small_good.sum(), small_error))

# --- FA against tensor2metric -----------------------------------------------------------------
mrtrix_fa = np.asarray(nib.load(path("fa.nii")).dataobj, dtype=float)
for name in ("mrtrix-dt.nii", "fsl_tensor.nii.gz", "dtifit2_V1.nii.gz"):
    reader = simple.DTINiftiReader(FileName=path(name))
    measures = simple.DTITensorMeasures(Input=reader)
    out = dtitest.fetch(measures)
    ours = nt.array_ijk(out, "FA")
    check_close("%s: FA = tensor2metric -fa" % name, ours[good], mrtrix_fa[good], 2e-5)
    simple.Delete(measures)
    simple.Delete(reader)

# --- fibers from the same seeds ---------------------------------------------------------------
# Interior voxel centres only: a seed on the grid's outer face (i = 0 or nx - 1) is inside or
# outside the volume by the rounding of the index-to-world inverse, which differs between the
# x-reversed file and the original (36 of 452 seeds there on this data).
interior = np.zeros_like(good)
interior[1:-1, 1:-1, 1:-1] = True
seed_ijk = np.argwhere(good & interior & (mrtrix_fa > 0.25))
seeds = (seed_ijk @ affine[:3, :3].T) + affine[:3, 3]


def track(name):
    """{seed id: fiber points (world mm)} from the file's tensors and the shared seeds."""
    reader = simple.DTINiftiReader(FileName=path(name), **dict(CASES_BY_NAME[name]))
    tracking = simple.DTIFiberTracking(Input=reader, SeedSource=dtitest.seed_source(seeds),
                                       MaskArray="Mask", OutputPrecision=1)
    out = dtitest.fetch(tracking)
    pts = vtk_to_numpy(out.GetPoints().GetData()) if out.GetNumberOfPoints() else None
    ids = vtk_to_numpy(out.GetCellData().GetArray("SeedId")) if out.GetNumberOfCells() else []
    offsets = vtk_to_numpy(out.GetLines().GetOffsetsArray())
    conn = vtk_to_numpy(out.GetLines().GetConnectivityArray())
    fibers = {int(ids[c]): pts[conn[offsets[c]:offsets[c + 1]]] for c in range(len(ids))}
    simple.Delete(tracking)
    simple.Delete(reader)
    return fibers


CASES_BY_NAME = {name: properties for name, properties, *_ in CASES}
fibers = {name: track(name) for name in CASES_BY_NAME}
base = fibers["mrtrix-dt.nii"]
check(len(base) > 50, "MRtrix3's tensors: %d fibers from %d seeds" % (len(base), len(seeds)))
for name, other in fibers.items():
    if name == "mrtrix-dt.nii":
        continue
    common = [s for s in base if s in other]
    same_shape = [s for s in common if base[s].shape == other[s].shape]
    worst = max(np.abs(base[s] - other[s]).max() for s in same_shape) if same_shape else np.inf
    lengths = [abs(len(base[s]) - len(other[s])) for s in common]
    missing = sorted(set(base) - set(other))
    if missing:
        print("    missing seeds (ijk):", [tuple(seed_ijk[m]) for m in missing[:10]])
    check(len(common) >= 0.98 * len(base) and len(other) <= 1.02 * len(base)
          and len(same_shape) >= 0.95 * len(common) and worst < 0.05,
          "%s: fibers like MRtrix3's: %d of %d seeds in both, %d with the same points (max "
          "%.2g mm apart), largest length difference %d points"
          % (name, len(common), len(base), len(same_shape), worst, max(lengths)))

# Resample With Dataset (the path for curls on loaded fibers) honours the oblique grid:
# ParaView's probe on the reader's output gives the tracker's own interpolated tensors.
reader = simple.DTINiftiReader(FileName=path("fsl_tensor.nii.gz"))
tracked = simple.DTIFiberTracking(Input=reader, SeedingMode="Slice", SeedSliceAxis=2,
                                  SeedSliceIndex=5, ComputeTensors=1, OutputPrecision=1)
resampled = simple.ResampleWithDataset(SourceDataArrays=reader, DestinationMesh=tracked)
own = dtitest.tensors33(vtk_to_numpy(dtitest.fetch(tracked).GetPointData().GetArray("Tensors")))
probe = dtitest.fetch(resampled)
probed = vtk_to_numpy(probe.GetPointData().GetArray("Tensors")).astype(float).reshape(-1, 3, 3)
valid = vtk_to_numpy(probe.GetPointData().GetArray("vtkValidPointMask")) == 1
check(len(own) > 100 and valid.all(), "Resample With Dataset: all %d fiber points inside the "
      "oblique grid" % len(own))
check_close("Resample With Dataset = the tracker's tensors (relative to max |D|)",
            probed / np.abs(probed).max(), own / np.abs(probed).max(), 1e-6)
for proxy in (resampled, tracked, reader):
    simple.Delete(proxy)

# --- geometry against DTI Nrrd Reader: the MRtrix3 tensors as a NRRD with the same affine -----
mrconv = "mrconvert cannot write .nrrd in 3.0.3: the NRRD is written here from nibabel's numbers"
print("    " + mrconv)
nrrd = path("mrtrix-dt.nhdr")
raw = path("mrtrix-dt.raw")
upper6 = np.stack([reference[..., 0, 0], reference[..., 0, 1], reference[..., 0, 2],
                   reference[..., 1, 1], reference[..., 1, 2], reference[..., 2, 2]], axis=0)
upper6.transpose(3, 2, 1, 0).astype("<f4").tofile(raw)  # fastest: component, i, j, k
with open(nrrd, "w") as f:
    directions = " ".join("(%.9g,%.9g,%.9g)" % tuple(affine[:3, c]) for c in range(3))
    f.write("NRRD0004\ntype: float\ndimension: 4\nspace: right-anterior-superior\n"
            "sizes: 6 %d %d %d\nspace directions: none %s\nkinds: 3D-symmetric-matrix space "
            "space space\nendian: little\nencoding: raw\nspace origin: (%.9g,%.9g,%.9g)\n"
            "data file: mrtrix-dt.raw\n" % (mr.shape[0], mr.shape[1], mr.shape[2], directions,
                                            affine[0, 3], affine[1, 3], affine[2, 3]))
nrrd_reader = simple.DTINrrdReader(FileName=nrrd)
nrrd_image = dtitest.fetch(nrrd_reader)
check_close("DTI Nrrd Reader and DTI Nifti Reader: the same index-to-world matrix",
            nt.index_to_world(nrrd_image), nt.index_to_world(images["mrtrix-dt.nii"]), 1e-5)
check_close("DTI Nrrd Reader and DTI Nifti Reader: the same tensors",
            nt.tensors_ijk(nrrd_image), nt.tensors_ijk(images["mrtrix-dt.nii"]), 0)
simple.Delete(nrrd_reader)

# --- non-tensor volumes overlay: FA and the DWI series as ImageScalars ------------------------
for name, expected in (("fa.nii", mrtrix_fa[..., None]), ("dwi.nii.gz", np.asarray(dwi.dataobj))):
    image, log = nt.read(path(name))
    values = nt.array_ijk(image, "ImageScalars")
    values = values.reshape(expected.shape)
    check(nt.field(image, "TensorLayout") == ["Not A Tensor"] and "ERR" not in log,
          "%s: read as ImageScalars (%d components)" % (name, expected.shape[-1]))
    check_close("%s: values = nibabel's" % name, values, expected, 0)
    check_close("%s: the tensors' geometry" % name, nt.index_to_world(image), affine, 2e-5)

# Progress (inflating a .nii.gz is reported in 8 MiB steps up to 0.2, the conversion after it
# in blocks of 200000 voxels) and abort (an empty output, then the full one again), on the VTK
# algorithm itself; the large file: 100 x 100 x 60 x 6 float32 (14.4 MB inflated).
large = np.zeros((100, 100, 60, 6), dtype=np.float32)
large[..., 0] = large[..., 3] = large[..., 5] = 1e-3
nt.save(large, affine, path("large.nii.gz"))
for name in ("large.nii.gz", "fsl_tensor.nii.gz"):
    reader = simple.DTINiftiReader(FileName=path(name))
    reader.UpdatePipeline()
    algorithm = reader.GetClientSideObject()
    points = algorithm.GetOutputDataObject(0).GetNumberOfPoints()
    values = []
    tag = algorithm.AddObserver("ProgressEvent", lambda o, e: values.append(o.GetProgress()))
    algorithm.Modified()
    algorithm.Update()
    algorithm.RemoveObserver(tag)
    inner = [v for v in values if 0.0 < v < 1.0]
    steps = len(set(inner)) >= 4 and min(inner) < 0.2 if name == "large.nii.gz" else inner
    check(inner == sorted(inner) and steps and values[-1] == 1.0,
          "%s: progress through increasing values (%s)"
          % (name, ", ".join("%.3f" % v for v in inner[:6])))

    def abort(o, e):
        if 0.0 < o.GetProgress() < 1.0:
            o.SetAbortExecute(1)
    tag = algorithm.AddObserver("ProgressEvent", abort)
    algorithm.Modified()
    algorithm.Update()
    algorithm.RemoveObserver(tag)
    aborted = algorithm.GetOutputDataObject(0).GetNumberOfPoints()
    algorithm.SetAbortExecute(0)
    algorithm.Modified()
    algorithm.Update()
    check(aborted == 0 and algorithm.GetOutputDataObject(0).GetNumberOfPoints() == points,
          "%s: aborted: an empty output; the next run: all %d points" % (name, points))
    simple.Delete(reader)

opened = simple.OpenDataFile(path("fsl_tensor.nii.gz"))
check(opened.GetXMLName() == "DTINiftiReader",
      "OpenDataFile picks DTINiftiReader for .nii.gz (before ParaView's NIfTIReader)")
can_read = simple.servermanager.vtkSMReaderFactory.CanReadFile
check(can_read(path("fsl_tensor.nii.gz"), opened.SMProxy) and can_read(path("dt.mif"),
      opened.SMProxy) == 0, "CanReadFile: yes for NIfTI (by its header), no for a .mif")

# A state file round trip keeps the properties.
opened.TensorLayout = "Lower Triangle (NIfTI, DIPY)"
opened.TensorFrame = "World"
opened.OutputSpace = "Voxel Space"
opened.NonFiniteSamples = "Replace With Zero"
state = os.path.join(work, "NiftiTensors.pvsm")
simple.SaveState(state)
simple.ResetSession()
simple = dtitest.load_plugin()
simple.LoadState(state)
restored = [p for p in simple.GetSources().values() if p.GetXMLName() == "DTINiftiReader"][0]
check(restored.TensorLayout == "Lower Triangle (NIfTI, DIPY)" and restored.TensorFrame == "World"
      and restored.OutputSpace == "Voxel Space" and restored.NonFiniteSamples ==
      "Replace With Zero" and os.path.samefile(restored.FileName, path("fsl_tensor.nii.gz")),
      "state file round trip")
dtitest.finish()
