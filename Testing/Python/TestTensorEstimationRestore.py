"""DTI Tensor Estimation's RESTORE (Chang, Jones and Pierpaoli 2005) against DIPY 1.6's
TensorModel(fit_method="RESTORE", sigma=...) on the same signals: 800 voxels of prolate tensors
(random orientations), 2 b = 0 and 30 directions at b = 1000, S0 1000, Rician noise sigma 20
(SNR 50), and in every voxel two weighted volumes at 30% of their signal (dropouts). OLS, WLS,
Iterated WLS and NLLS are pulled away by them; RESTORE, given Noise Sigma 20, comes within 30%
of NLLS on the clean signals and is at least as accurate as DIPY's RESTORE (more: see below why);
on the clean signals it is DIPY's NLLS voxel by voxel.
"""
import warnings

import numpy as np
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.util.numpy_support import numpy_to_vtk

import dtitest
import niftitest
from dtitest import CapturedErrors, check

simple = dtitest.load_plugin()
SIGMA, SHAPE = 20.0, (20, 20, 2)
rng = np.random.default_rng(5)
golden = np.pi * (3 - np.sqrt(5))
z = 1 - (np.arange(30) + 0.5) / 30
g = np.c_[np.sqrt(1 - z * z) * np.cos(golden * np.arange(30)),
          np.sqrt(1 - z * z) * np.sin(golden * np.arange(30)), z]
bvals = np.r_[0, 0, np.full(30, 1000.0)]
bvecs = np.r_[[[1, 0, 0], [1, 0, 0]], g]
n = int(np.prod(SHAPE))
axes = rng.standard_normal((n, 3))
axes /= np.linalg.norm(axes, axis=1)[:, None]
truth = (1.7e-3 - 0.3e-3) * axes[:, :, None] * axes[:, None, :] + 0.3e-3 * np.eye(3)
clean = 1000 * np.exp(-bvals * np.einsum("vi,nij,vj->nv", bvecs, truth, bvecs))
clean = np.hypot(clean + rng.normal(0, SIGMA, clean.shape), rng.normal(0, SIGMA, clean.shape))
corrupted = clean.copy()
for v in range(n):
    corrupted[v, 2 + rng.choice(30, 2, replace=False)] *= 0.3


def source(signals):
    image = vtkImageData()
    image.SetDimensions(*SHAPE)
    a = numpy_to_vtk(np.ascontiguousarray(signals), deep=1)
    a.SetName("DWI")
    image.GetPointData().SetScalars(a)
    b = vtkDoubleArray()
    b.SetName("DWIBValues")
    for x in bvals:
        b.InsertNextValue(x)
    image.GetFieldData().AddArray(b)
    gr = vtkDoubleArray()
    gr.SetName("DWIGradients")
    gr.SetNumberOfComponents(3)
    for x in bvecs:
        gr.InsertNextTuple3(*x)
    image.GetFieldData().AddArray(gr)
    producer = simple.TrivialProducer()
    producer.GetClientSideObject().SetOutput(image)
    return producer


def fit(producer, method, **properties):
    with CapturedErrors() as log:
        f = simple.DTITensorEstimation(Input=producer, FitMethod=method, **properties)
        image = dtitest.fetch(f)
    text = log.text
    d = dtitest.tensors33(dtitest.point_array(image, "Tensors")) if "ERROR" not in text else None
    simple.Delete(f)
    return d, text


def errors(d):
    """Mean |FA - FA_true| and mean e1 angle (degrees) against the truth."""
    e1 = np.linalg.eigh(d)[1][:, :, 2]
    angle = np.degrees(np.arccos(np.clip(np.abs((e1 * axes).sum(axis=1)), 0, 1)))
    return np.abs(niftitest.fa(d) - niftitest.fa(truth)).mean(), angle.mean()


noisy, dirty = source(clean), source(corrupted)
reference = errors(fit(noisy, "NLLS")[0])
ours, text = fit(dirty, "RESTORE", NoiseSigma=SIGMA)
check(ours is not None, "RESTORE with Noise Sigma %g runs without error" % SIGMA)
restore = errors(ours)
from dipy.core.gradients import gradient_table
from dipy.reconst.dti import TensorModel
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    model = TensorModel(gradient_table(bvals, bvecs, b0_threshold=10), fit_method="RESTORE",
                        sigma=SIGMA)
    dipy = np.asarray(model.fit(corrupted).quadratic_form)
dipy_errors = errors(dipy)
print("mean FA error, e1 degrees: NLLS clean %.4f %.3f; RESTORE ours %.4f %.3f, DIPY %.4f %.3f"
      % (reference + restore + dipy_errors))
check(restore[0] < 1.3 * reference[0] and restore[1] < 1.3 * reference[1],
      "RESTORE on the corrupted signals within 30% of NLLS on the clean ones")
check(restore[0] <= 1.02 * dipy_errors[0] and restore[1] <= 1.02 * dipy_errors[1],
      "RESTORE at least as accurate as DIPY's (to 2%)")
# Voxel by voxel ours and DIPY's differ, even on the clean signals, where both should be NLLS
# but where noise alone crosses 3 sigma (0.27% of the volumes): DIPY's RESTORE stops short of
# the least-squares minimum that its own NLLS reaches. The likely reason: with a weighting, its
# residual function (dti.py, _nlls_err_func) returns sqrt(w r^2) = |r|, while the Jacobian it
# gives scipy's leastsq (_nlls_jacobian_func) is that of r. Our RESTORE equals DIPY's NLLS on
# the clean signals; DIPY's RESTORE does not.
ours_clean, _ = fit(noisy, "RESTORE", NoiseSigma=SIGMA)
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    dipy_clean = np.asarray(model.fit(clean).quadratic_form)
    dipy_nlls = np.asarray(TensorModel(model.gtab, fit_method="NLLS").fit(clean).quadratic_form)
ours_gap = np.abs(niftitest.fa(ours_clean) - niftitest.fa(dipy_nlls))
dipy_gap = np.abs(niftitest.fa(dipy_clean) - niftitest.fa(dipy_nlls))
print("clean signals, |FA - DIPY NLLS's|: ours RESTORE median %.1e (%.1f%% < 1e-3), DIPY RESTORE"
      " median %.1e (%.1f%% < 1e-3)" % (np.median(ours_gap), 100 * np.mean(ours_gap < 1e-3),
                                        np.median(dipy_gap), 100 * np.mean(dipy_gap < 1e-3)))
check(np.mean(ours_gap < 1e-3) > 0.85, "clean signals: our RESTORE's FA = DIPY NLLS's within "
      "1e-3 in %.1f%% of the voxels" % (100 * np.mean(ours_gap < 1e-3)))
for method in ("OLS", "WLS", "Iterated WLS", "NLLS"):
    pulled = errors(fit(dirty, method)[0])
    check(pulled[0] > 2 * restore[0] and pulled[1] > 1.5 * restore[1],
          "%s on the corrupted signals: FA error %.4f, e1 %.2f degrees (RESTORE %.4f, %.2f)"
          % ((method,) + pulled + restore))
_, text = fit(dirty, "RESTORE")
check("RESTORE's noise sigma is 0" in text, "RESTORE without Noise Sigma: an error that says so")
dtitest.finish()
