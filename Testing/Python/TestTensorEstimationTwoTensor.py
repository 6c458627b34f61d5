"""DTI Tensor Estimation on UKF's two-tensor phantom (two_tensor.nhdr: 70x20x5 voxels, 81
directions at b = 900 and one b = 0, LPS with a negative z step, a measurement frame flipping x
and y), against the peers run on the same samples:
- Teem `tend estim -est lls` reads the NRRD itself (its gradients in the measurement frame);
- MRtrix3 `dwi2tensor` gets the same samples as a NIfTI with an identity affine and `-grad`
  rows = the header's gradients (measurement-frame axes) and b: its tensors are in the
  measurement frame. FA does not depend on the frame; for the tensors themselves ours (world
  RAS) are compared with T D T^T, T = (LPS -> RAS) M = diag(-1, -1, 1) M (the identity here).
The phantom: a band (voxel rows y 5..14) along all of x, one bundle along x for voxel x >= 50,
two bundles crossing in the x-y plane for x < 50 (one tensor there is planar: e3 along z), free
water around. Its tensors have a small Dxz in the crossing (-2e-5 mm^2/s in RAS), whose sign the
measurement frame decides: a reader ignoring the frame gives +2e-5. The same file with another
frame M1 (M0 turned by 30 degrees about z) and gradients M1^T M0 g (the same world gradients)
must give the same tensors. Fibers tracked from our tensors run along the bundles: along x in
the single bundle, along the crossing's principal direction (y) in the crossing, in the band.
"""
import gzip
import os
import re
import shutil

import numpy as np
import nibabel as nib

import dtitest
import niftitest
import nrrdtest
from dtitest import CapturedErrors, check, check_close

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("TensorEstimationTwoTensor")
TWO = os.path.join(nrrdtest.DATA, "nrrd", "two_tensor.nhdr")
SIZE = (70, 20, 5)  # x, y, z voxels


def estimate(source, **properties):
    with CapturedErrors() as log:
        fit = simple.DTITensorEstimation(Input=source, **properties)
        image = dtitest.fetch(fit)
    check("ERROR" not in log.text, "DTI Tensor Estimation %s runs without error" % properties)
    return fit, image


def tensors(image):
    return dtitest.tensors33(dtitest.point_array(image, "Tensors"))


def mrtrix_tensors(path):
    values = np.asarray(nib.load(path).dataobj, dtype=float).reshape(-1, 6, order="F")
    xx, yy, zz, xy, xz, yz = values.T  # MRtrix3's order; x fastest, as VTK's points
    return np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], 1).reshape(-1, 3, 3)


text = open(TWO).read()
fields = nrrdtest.header_fields(TWO)
M0 = np.stack(nrrdtest.vectors(fields["measurement frame"]), axis=1)
check(np.allclose(M0, np.diag([-1, -1, 1])), "the header's frame flips x and y")
gradients = np.array([[float(v) for v in m.split()]
                      for m in re.findall(r"DWMRI_gradient_\d+:=(.*)", text)])
b_value = float(re.search(r"DWMRI_b-value:=(.*)", text).group(1))
b = np.where(np.linalg.norm(gradients, axis=1) > 0.5, b_value, 0.0)
samples = np.frombuffer(gzip.open(TWO.replace(".nhdr", ".raw.gz")).read(), dtype="<f4")
samples = samples.reshape(len(b), -1).T.astype(np.float64)  # (points, volumes), x fastest
check(samples.shape == (np.prod(SIZE), 82), "82 volumes of 70x20x5 samples")
ix = np.arange(samples.shape[0]) % SIZE[0]
iy = (np.arange(samples.shape[0]) // SIZE[0]) % SIZE[1]
band = (iy >= 5) & (iy <= 14)
single, crossing = band & (ix >= 50), band & (ix < 50)

# The peers ----------------------------------------------------------------------------------
dt = os.path.join(work, "teem-dt.nrrd")
# The phantom's signals are <= 1 (S0 = 1): Teem's minimum plausible value (-mv, default 1)
# would clamp every one of them to 1, so it is lowered below the smallest (0.006).
nrrdtest.run(nrrdtest.tool("teem-tend"), "estim", "-est", "lls", "-B", "kvp", "-knownB0",
             "false", "-t", "-1", "-mv", "1e-6", "-i", TWO, "-o", dt)
fa_nrrd = os.path.join(work, "teem-fa.nrrd")
nrrdtest.run(nrrdtest.tool("teem-tend"), "anvol", "-a", "fa", "-t", "-1", "-i", dt, "-o", fa_nrrd)
fa_teem = nrrdtest.teem_values(fa_nrrd).ravel()
nii = os.path.join(work, "two_tensor.nii")
niftitest.save(samples.reshape(SIZE[::-1] + (len(b),)).transpose(2, 1, 0, 3), np.eye(4), nii)
grad = os.path.join(work, "two_tensor.b")
np.savetxt(grad, np.c_[gradients, b], fmt="%.9g")
peers = {}
for label, options in (("OLS", ["-ols", "-iter", "0"]), ("Iterated WLS", [])):
    out = os.path.join(work, "mrtrix-%s.nii" % label.replace(" ", ""))
    niftitest.mrtrix("dwi2tensor", *options, "-grad", grad, nii, out)
    peers[label] = mrtrix_tensors(out)
T = np.diag([-1.0, -1.0, 1.0]) @ M0  # measurement frame -> LPS -> RAS (space axes: no turn)

# Ours against them ---------------------------------------------------------------------------
reader = simple.DTINrrdReader(FileName=TWO)
results = {}
for label, d_mrtrix in peers.items():
    fit, image = estimate(reader, FitMethod=label)
    ours, fa = tensors(image), dtitest.point_array(image, "FA")
    results[label] = (ours, fa, image, fit)
    check(np.all(dtitest.point_array(image, "FitStatus") == 0), "%s: every voxel fitted" % label)
    # The issue asks FA within 1e-3; the same method on the same float32 samples: 1e-5.
    check_close("two-tensor %s: FA = dwi2tensor's" % label, fa, niftitest.fa(d_mrtrix), 1e-5)
    # The header's gradients have norms 1 - 4e-7: we scale b by |g|^2 (MRtrix3's rule), which
    # dwi2tensor leaves out for norms that near 1, hence 1e-6 of max|D| (5.7e-3), not float32's
    # 3e-10.
    check_close("two-tensor %s: tensors (RAS) = T D_dwi2tensor T^T (mm^2/s)" % label, ours,
                np.einsum("ij,njk,lk->nil", T, d_mrtrix, T), 2e-8)
ours, fa, image, _ = results["OLS"]
check_close("two-tensor OLS: FA = Teem tend estim -est lls's", fa, fa_teem, 1e-5)

# The frame: the sign of Dxz in the crossing, and the same tensors through another frame ------
dxz = ours[crossing, 0, 2]
check(np.all(dxz < -1e-5) and np.all(dxz > -3e-5),
      "crossing: Dxz (RAS) = %.2e..%.2e mm^2/s, as the frame makes it"
      % (dxz.min(), dxz.max()))
fit, image_raw = estimate(simple.DTINrrdReader(FileName=TWO, ApplyMeasurementFrame=0),
                         FitMethod="OLS")
dxz_raw = tensors(image_raw)[crossing, 0, 2]
check(np.all(dxz_raw > 1e-5), "the frame ignored (ApplyMeasurementFrame 0): Dxz > 0 (min %.2e)"
      % dxz_raw.min())
simple.Delete(fit)
turn = np.array([[np.cos(np.pi / 6), -np.sin(np.pi / 6), 0], [np.sin(np.pi / 6), np.cos(np.pi / 6),
                 0], [0, 0, 1]])
M1 = turn @ M0
lines = re.sub(r"measurement frame: .*", "measurement frame: " + " ".join(
    "(%.17g,%.17g,%.17g)" % tuple(M1[:, c]) for c in range(3)), text)
for n, g in enumerate(gradients @ M0.T @ M1):  # rows: M1^T M0 g
    lines = re.sub(r"DWMRI_gradient_%04d:=.*" % n, "DWMRI_gradient_%04d:= %.17g %.17g %.17g"
                   % ((n,) + tuple(g)), lines)
turned = os.path.join(work, "two_tensor_turned.nhdr")
open(turned, "w").write(lines)
shutil.copy(TWO.replace(".nhdr", ".raw.gz"), work)
fit, image_turned = estimate(simple.DTINrrdReader(FileName=turned), FitMethod="OLS")
check_close("another frame, the same world gradients: the same tensors (mm^2/s)",
            tensors(image_turned), ours, 1e-12)
simple.Delete(fit)

# The bundles ---------------------------------------------------------------------------------
w, v = np.linalg.eigh(ours)
e1, e3 = v[:, :, 2], v[:, :, 0]
check(np.all(fa[single] > 0.7) and np.all(np.abs(e1[single, 0]) > 0.999),
      "single bundle: FA > 0.7 (min %.3f), e1 along x" % fa[single].min())
cp = 2 * (w[:, 1] - w[:, 0]) / w.sum(axis=1)
check(np.all(cp[crossing] > 0.3) and np.all(np.abs(e3[crossing, 2]) > 0.999),
      "crossing: planar (cp > 0.3, min %.3f), e3 along z: the two bundles' plane is x-y"
      % cp[crossing].min())
check(np.all(fa[~band] < 0.05), "free water around the band (FA < 0.05)")
with CapturedErrors() as log:
    tracking = simple.DTIFiberTracking(Input=results["Iterated WLS"][3])
    fibers = dtitest.fetch(tracking)
check("ERROR" not in log.text, "DTI Fiber Tracking runs on the estimated tensors")
from vtkmodules.util.numpy_support import vtk_to_numpy
points = vtk_to_numpy(fibers.GetPoints().GetData()).astype(float)
offsets = vtk_to_numpy(fibers.GetLines().GetOffsetsArray())
connectivity = vtk_to_numpy(fibers.GetLines().GetConnectivityArray())
world = nrrdtest.world_points(image)
x_of = world[:SIZE[0], 0]  # RAS x of the voxel columns (decreasing: LPS x flipped)
y_band = np.sort(world[band, 1])[[0, -1]]
x_split = (x_of[49] + x_of[50]) / 2
in_single = (lambda x: x < x_split) if x_of[50] < x_of[49] else (lambda x: x > x_split)
kinds, off_plane = {"single": [], "crossing": []}, []
for c in range(len(offsets) - 1):
    p = points[connectivity[offsets[c]:offsets[c + 1]]]
    steps = np.diff(p, axis=0)
    length = np.linalg.norm(steps, axis=1).sum()
    if length < 10:  # mm
        continue
    off_plane.append(np.abs(steps[:, 2]).sum() / length)
    part = in_single(p[:, 0])
    if part.all():
        kinds["single"].append(np.abs(steps[:, 0]).sum() / length)
    elif not part.any():
        kinds["crossing"].append(np.abs(steps[:, 1]).sum() / length)
check(np.all((points[:, 1] > y_band[0] - 1) & (points[:, 1] < y_band[1] + 1)),
      "every fiber point lies in the band (y in [%.1f, %.1f] mm)" % tuple(y_band))
check(len(off_plane) > 10 and max(off_plane) < 0.05,
      "%d fibers over 10 mm, each in an x-y plane (|dz| at most %.3f of the length)"
      % (len(off_plane), max(off_plane or [1])))
check(len(kinds["single"]) >= 5 and min(kinds["single"]) > 0.95,
      "%d fibers of the single bundle run along x (at least %.3f of their length)"
      % (len(kinds["single"]), min(kinds["single"] or [0])))
check(len(kinds["crossing"]) >= 5 and min(kinds["crossing"]) > 0.95,
      "%d fibers of the crossing run along its e1, y (at least %.3f of their length)"
      % (len(kinds["crossing"]), min(kinds["crossing"] or [0])))
dtitest.finish()
