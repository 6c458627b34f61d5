"""DTI Tensor Estimation against the peers, on the same data, peers run for real:
1. Slicer's helix DWI (helix-DWI.nhdr) against the tensors Slicer fitted from it (helix-DTI.nhdr),
   both read by the DTI Nrrd Reader (measurement frame applied, RAS): same points, same tensors.
   Slicer wrote float32 tensors of |D| <= 5e-3 mm^2/s: a float's rounding is 3e-10, and the six
   directions and one b = 0 of the scheme determine the tensor exactly (7 unknowns, 7 values), so
   every method must give Slicer's tensor to 1e-9 mm^2/s inside Slicer's mask in the frame of the
   header (in RAS to the 6 digits the header gives the frame with, see below). Teem's
   `tend estim` on the same file gives the same FA.
2. MRtrix3's in-vivo crop exported with `mrconvert -export_grad_fsl` (NIfTI + bval/bvec, FSL
   frame), read by the DTI Nifti Reader with BValuesFile / BVectorsFile, fitted with b <= 1500
   (MaximumB; DTI is meant for b <= ~1500, the crop has shells 700, 1200, 2800), against
   `dwi2tensor -ols -iter 0` (OLS) and `dwi2tensor` (its default, iterated WLS) on the
   b <= 1500 volumes (dwiextract -shells, b = 0.5 written as 0), inside the crop's brain mask:
   FA within 1e-5 (the issue asks 1e-3), and the tensors themselves in world RAS (MRtrix3 writes scanner-axes tensors; the reader rotated FSL's bvecs out of the voxel
   frame, so a wrong rotation fails here). Teem `tend estim -est lls` on the same volumes (a
   NRRD written here with FSL's voxel-frame gradients: FA does not depend on the frame): FA.
3. UKF's single-tensor phantom (LPS, a measurement frame flipping x and y): fibers tracked from
   our tensors run along the phantom's bundle (along x), and stay in it.
"""
import os
import subprocess

import numpy as np
import nibabel as nib

import dtitest
import niftitest
import nrrdtest
from dtitest import CapturedErrors, check, check_close

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("TensorEstimation")
HELIX_DWI = os.path.join(nrrdtest.DATA, "nrrd", "helix-DWI.nhdr")
METHODS = ["OLS", "WLS", "Iterated WLS", "NLLS"]


def estimate(source, **properties):
    with CapturedErrors() as log:
        fit = simple.DTITensorEstimation(Input=source, **properties)
        image = dtitest.fetch(fit)
    check("ERROR" not in log.text, "DTI Tensor Estimation %s runs without error" % properties)
    return fit, image


def tensors(image):
    return dtitest.tensors33(dtitest.point_array(image, "Tensors"))


def teem_fa(dwi_nrrd, name):
    """FA of Teem's `tend estim -est lls` fit (B0 estimated with the tensor, as ours)."""
    dt = os.path.join(work, name + "-dt.nrrd")
    fa = os.path.join(work, name + "-fa.nrrd")
    nrrdtest.run(nrrdtest.tool("teem-tend"), "estim", "-est", "lls", "-B", "kvp", "-knownB0",
                 "false", "-t", "-1", "-i", dwi_nrrd, "-o", dt)
    nrrdtest.run(nrrdtest.tool("teem-tend"), "anvol", "-a", "fa", "-t", "-1", "-i", dt, "-o", fa)
    return nrrdtest.teem_values(fa).ravel()  # x fastest: VTK's point order


# 1. Slicer's helix ---------------------------------------------------------------------------
# Compared twice: in the measurement frame M (ApplyMeasurementFrame off for both files: Slicer's
# own numbers, float rounding only), and in RAS (M applied to the gradients and to Slicer's
# tensors). The header gives M to 6 digits, so it is orthogonal only to |M M^T - I| ~ 1e-6:
# rotating g by M and D by M D M^T then agree only to that relative error, which sets the RAS
# tolerance.
fields = nrrdtest.header_fields(HELIX_DWI)
M = np.stack(nrrdtest.vectors(fields["measurement frame"]), axis=1)
orthogonality = np.abs(M @ M.T - np.eye(3)).max()
check(1e-8 < orthogonality < 1e-5, "the helix frame is orthogonal to %.1e" % orthogonality)
slicer_frame, _ = nrrdtest.read(nrrdtest.HELIX, ApplyMeasurementFrame=0)
slicer_image, errors = nrrdtest.read(nrrdtest.HELIX)
check("ERROR" not in errors, "helix-DTI.nhdr loads")
slicer = tensors(slicer_image)
inside = dtitest.point_array(slicer_image, "Mask") > 0.5
check(inside.sum() == 546, "Slicer's mask has its 546 voxels")
ras_tolerance = 4 * orthogonality * np.abs(slicer[inside]).max()
dwi_frame = simple.DTINrrdReader(FileName=HELIX_DWI, ApplyMeasurementFrame=0)
fit, image = estimate(dwi_frame, FitMethod="OLS")
check_close("helix OLS, measurement frame: tensors = Slicer's (mm^2/s)",
            tensors(image)[inside], tensors(slicer_frame)[inside], 1e-9)
simple.Delete(fit)
dwi = simple.DTINrrdReader(FileName=HELIX_DWI)
signals = nrrdtest.array(dtitest.fetch(dwi), "DWI")
for method in METHODS:
    fit, image = estimate(dwi, FitMethod=method, ComputeMD=1)
    check_close("helix %s: the DWI's points" % method, nrrdtest.world_points(image),
                nrrdtest.world_points(slicer_image), 1e-9)
    check_close("helix %s: tensors (RAS) = Slicer's in its mask (mm^2/s)" % method,
                tensors(image)[inside], slicer[inside], ras_tolerance)
    status = dtitest.point_array(image, "FitStatus")
    check(np.all(status[inside] <= 1), "helix %s: every voxel of the mask fitted" % method)
    check_close("helix %s: S0 = the b = 0 signal (saturated scheme)" % method,
                dtitest.point_array(image, "S0")[inside] / signals[inside, 0], 1.0, 1e-5)
    check_close("helix %s: FA = the test's FA of our tensors" % method,
                dtitest.point_array(image, "FA")[inside], niftitest.fa(tensors(image)[inside]),
                1e-9)
    check_close("helix %s: MD = trace / 3" % method,
                dtitest.point_array(image, "MeanDiffusivity")[inside],
                np.trace(tensors(image)[inside], axis1=1, axis2=2) / 3, 1e-15)
    check(np.all(status[signals.max(axis=1) <= 0] == 3), "helix %s: all-zero voxels: status "
          "3 (failed)" % method)
    simple.Delete(fit)
fit, image = estimate(dwi, FitMethod="OLS")
fa_teem = teem_fa(HELIX_DWI, "helix")
check_close("helix: FA = Teem tend estim's FA in Slicer's mask",
            dtitest.point_array(image, "FA")[inside], fa_teem[inside], 1e-5)
simple.Delete(fit)

# 2. MRtrix3's in-vivo crop through NIfTI + FSL bval/bvec -------------------------------------
nii = os.path.join(work, "dwi.nii")
bval, bvec = os.path.join(work, "dwi.bval"), os.path.join(work, "dwi.bvec")
niftitest.mrtrix("mrconvert", niftitest.MSMT_DWI, nii, "-export_grad_fsl", bvec, bval)
# The peers get the b <= 1500 volumes with the b = 0.5 volumes written as b = 0, as our B0
# Threshold (10) takes them (dwi2tensor would fit them at b = 0.5: FA 1.6e-4 off for OLS).
bval0 = os.path.join(work, "dwi-b0.bval")
b_file = np.loadtxt(bval).ravel()
np.savetxt(bval0, np.where(b_file <= 10, 0, b_file)[None], fmt="%g")
low = os.path.join(work, "dwi-b1500.mif")
niftitest.mrtrix("dwiextract", nii, "-fslgrad", bvec, bval0, "-shells", "0,700,1200", low)
mask_nii = os.path.join(work, "mask.nii")
niftitest.mrtrix("mrconvert", niftitest.MSMT_MASK, mask_nii)
brain = np.asarray(nib.load(mask_nii).dataobj).ravel(order="F") > 0  # x fastest, as VTK
peers = {}
# dwi2tensor -ols alone is OLS then 2 reweightings: "-iter 0" makes it the plain OLS fit.
# Its default (a WLS weighted by the measured S^2, then 2 reweightings by the predicted signal)
# is our Iterated WLS with Iterations 2.
for label, options in (("OLS", ["-ols", "-iter", "0"]), ("Iterated WLS", [])):
    out = os.path.join(work, "dt-%s.nii" % label.replace(" ", ""))
    niftitest.mrtrix("dwi2tensor", *options, low, out)
    values = np.asarray(nib.load(out).dataobj, dtype=float).reshape(-1, 6, order="F")
    xx, yy, zz, xy, xz, yz = values.T  # MRtrix3's order
    peers[label] = np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], 1).reshape(-1, 3, 3)
reader = simple.DTINiftiReader(FileName=nii, BValuesFile=bval, BVectorsFile=bvec)
# Where a signal is <= 1 (3 voxels of the mask have negative values), dwi2tensor takes another
# log than ours (it clamps the signal): those voxels are left out of the comparison.
b_all = np.loadtxt(bval).ravel()
samples = np.asarray(nib.load(nii).dataobj, dtype=float).reshape(-1, len(b_all), order="F")
compared = brain & np.all(samples[:, b_all <= 1500] > 1, axis=1)
check(compared.sum() >= brain.sum() - 5, "%d of the %d brain voxels have every signal > 1"
      % (compared.sum(), brain.sum()))
# The reader's rotation of FSL's voxel-frame bvecs into world RAS against MRtrix3's own world
# gradients (mrconvert -export_grad_mrtrix: scanner axes, the frame of its tensors).
grad_b = os.path.join(work, "dwi.b")
niftitest.mrtrix("mrconvert", niftitest.MSMT_DWI, os.path.join(work, "copy.mif"),
                 "-export_grad_mrtrix", grad_b)
scheme = np.loadtxt(grad_b)
read_dwi = dtitest.fetch(reader)
weighted = scheme[:, 3] > 10
check_close("DWIGradients = MRtrix3's world gradients", niftitest.field(read_dwi, "DWIGradients")
            [weighted], scheme[weighted, :3], 1e-6)
check_close("DWIBValues = MRtrix3's b", niftitest.field(read_dwi, "DWIBValues"), scheme[:, 3], 0)
for label, d_mrtrix in peers.items():
    fit, image = estimate(reader, FitMethod=label, MaximumB=1500)
    ours = tensors(image)
    fa_ours = dtitest.point_array(image, "FA")
    # The issue asks 1e-3; the same method on the same numbers gives float32 rounding (MRtrix3
    # writes float32), so 1e-5 here.
    check_close("in vivo %s: FA = dwi2tensor's in the brain mask" % label, fa_ours[compared],
                niftitest.fa(d_mrtrix)[compared], 1e-5)
    if label == "OLS":
        # The frame check (FA is blind to it).
        scale = np.abs(d_mrtrix[compared]).max()
        check_close("in vivo OLS: tensors (world RAS) = dwi2tensor's, relative to max |D|",
                    ours[compared] / scale, d_mrtrix[compared] / scale, 1e-5)
    simple.Delete(fit)

# The reader's other gradient paths: bvecs written one row per volume (the same scheme), Voxel
# Space output (gradients, hence tensors, in the voxel axes: D_voxel = R^T D_world R, R the
# polar rotation of the NIfTI matrix), and its errors.
rows = os.path.join(work, "dwi-rows.bvec")
np.savetxt(rows, np.loadtxt(bvec).reshape(3, -1).T, fmt="%.17g")
transposed = dtitest.fetch(simple.DTINiftiReader(FileName=nii, BValuesFile=bval,
                                                 BVectorsFile=rows))
check_close("bvecs one row per volume: the same DWIGradients",
            niftitest.field(transposed, "DWIGradients"), niftitest.field(read_dwi,
                                                                        "DWIGradients"), 0)
voxel_reader = simple.DTINiftiReader(FileName=nii, BValuesFile=bval, BVectorsFile=bvec,
                                     OutputSpace="Voxel Space")
fit, image = estimate(voxel_reader, FitMethod="OLS", MaximumB=1500)
R = niftitest.polar(nib.load(nii).affine[:3, :3])
fit_world, image_world = estimate(reader, FitMethod="OLS", MaximumB=1500)
check_close("Voxel Space: tensors = R^T D_world R (mm^2/s)", tensors(image)[compared],
            np.einsum("ji,njk,kl->nil", R, tensors(image_world)[compared], R), 1e-15)
simple.Delete(fit)
simple.Delete(fit_world)
for label, values, vectors, words in (
        ("only a .bval", bval, "", "only BValuesFile is set"),
        ("a .bvec of 101 volumes", bval, rows + "-short", "expected 102 b-values and 3 rows"),
        ("a word in the .bval", bval + "-word", bvec, "expected finite numbers")):
    np.savetxt(rows + "-short", np.loadtxt(rows)[:-1], fmt="%.9g")
    open(bval + "-word", "w").write(open(bval).read().replace("0", "zero", 1))
    image, errors = niftitest.read(nii, BValuesFile=values, BVectorsFile=vectors)
    check(words in errors and image.GetNumberOfPoints() == 0,
          "DTI Nifti Reader, %s: the error says '%s', empty output" % (label, words))

# Teem on the same b <= 1500 volumes: a NRRD of the NIfTI's values, gradients in FSL's frame
# scaled by sqrt(b / b_max) (the NA-MIC convention), b <= 10 written as b = 0.
b = np.loadtxt(bval).ravel()
g = np.loadtxt(bvec).reshape(3, -1).T
keep = np.flatnonzero(b <= 1500)
data = np.asarray(nib.load(nii).dataobj, dtype=np.float32)[..., keep]
raw = os.path.join(work, "dwi-b1500.raw")
data.transpose(2, 1, 0, 3).astype("<f4").tofile(raw)  # volumes fastest, then x, y, z
bmax = b[keep].max()
lines = ["NRRD0004", "type: float", "dimension: 4",
         "sizes: %d %d %d %d" % ((len(keep),) + data.shape[:3]),
         "kinds: list space space space", "endian: little", "encoding: raw",
         "data file: dwi-b1500.raw", "modality:=DWMRI", "DWMRI_b-value:=%g" % bmax]
for n, v in enumerate(keep):
    scaled = g[v] * np.sqrt(b[v] / bmax) if b[v] > 10 else np.zeros(3)
    lines.append("DWMRI_gradient_%04d:=%.9g %.9g %.9g" % ((n,) + tuple(scaled)))
teem_nrrd = os.path.join(work, "dwi-b1500.nhdr")
open(teem_nrrd, "w").write("\n".join(lines) + "\n")
fit, image = estimate(reader, FitMethod="OLS", MaximumB=1500)
check_close("in vivo OLS: FA = Teem tend estim -est lls's in the brain mask",
            dtitest.point_array(image, "FA")[compared], teem_fa(teem_nrrd, "invivo")[compared],
            1e-5)
simple.Delete(fit)

# 3. UKF's single-tensor phantom: fibers along the bundle ---------------------------------------
ukf = simple.DTINrrdReader(FileName=nrrdtest.UKF)
fit, image = estimate(ukf, FitMethod="Iterated WLS", S0MaskThreshold=0)
fa = dtitest.point_array(image, "FA")
check(fa.max() > 0.5, "the phantom's bundle is anisotropic (max FA %.2f)" % fa.max())
with CapturedErrors() as log:
    tracking = simple.DTIFiberTracking(Input=fit)
    fibers = dtitest.fetch(tracking)
check("ERROR" not in log.text, "DTI Fiber Tracking runs on the estimated tensors")
from vtkmodules.util.numpy_support import vtk_to_numpy
points = vtk_to_numpy(fibers.GetPoints().GetData()).astype(float)
lines = fibers.GetLines()
check(lines.GetNumberOfCells() > 10, "fibers tracked (%d)" % lines.GetNumberOfCells())
offsets = vtk_to_numpy(lines.GetOffsetsArray())
connectivity = vtk_to_numpy(lines.GetConnectivityArray())
e1 = nrrdtest.e1(tensors(image)[fa > 0.5])
axis = np.argmax(np.abs(e1).mean(axis=0))
check(axis == 0, "the bundle's e1 runs along x (mean |e1| %s)" % np.abs(e1).mean(axis=0))
alongs = []
for c in range(len(offsets) - 1):
    p = points[connectivity[offsets[c]:offsets[c + 1]]]
    if len(p) >= 2 and np.ptp(p[:, 0]) > 40:  # fibers longer than 40 mm along x
        steps = np.diff(p, axis=0)
        alongs.append(np.abs(steps[:, 0]).sum() / np.linalg.norm(steps, axis=1).sum())
check(len(alongs) >= 5, "%d fibers run more than 40 mm along the bundle" % len(alongs))
check(min(alongs) > 0.9, "each of them runs along x (at least %.3f of its length)" % min(alongs))
dtitest.finish()
