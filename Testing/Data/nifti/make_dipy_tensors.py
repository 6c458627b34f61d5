#!/usr/bin/python3
"""Writes dipy-tensors.nii.gz, the GUI test's tensor volume: DIPY 1.6 TensorModel (OLS) fitted
to MRtrix3's in-vivo msmt DWI crop (../mrtrix/dwi-msmt-15x15x11.mif, converted by mrconvert with
the FSL-convention bvecs of -export_grad_fsl) inside its brain mask (zeros outside), saved as
DIPY's workflows save tensors: 5-D, intent 1005 (symmetric matrix), lower triangle, float32, in
FSL's frame. Voxels with a negative eigenvalue are zeroed too (so that DTI Tensor Measures has
nothing to warn about in the GUI test, whose Output Messages must stay empty).

    cd Testing/Data/nifti && /usr/bin/python3 make_dipy_tensors.py
"""
import os
import subprocess
import tempfile

import numpy as np
import nibabel as nib
from dipy.core.gradients import gradient_table
from dipy.io.gradients import read_bvals_bvecs
from dipy.reconst.dti import TensorModel, lower_triangular

here = os.path.dirname(os.path.abspath(__file__))
mrtrix = os.path.join(here, "..", "mrtrix")
with tempfile.TemporaryDirectory() as work:
    dwi, bvecs, bvals, mask = (os.path.join(work, n) for n in ("dwi.nii", "bvecs", "bvals", "mask.nii"))
    subprocess.run(["mrconvert", "-quiet", os.path.join(mrtrix, "dwi-msmt-15x15x11.mif"), dwi,
                    "-export_grad_fsl", bvecs, bvals], check=True)
    subprocess.run(["mrconvert", "-quiet", os.path.join(mrtrix, "mask-msmt-15x15x11.mif"), mask],
                   check=True)
    image = nib.load(dwi)
    table = gradient_table(*read_bvals_bvecs(bvals, bvecs))
    inside = np.asarray(nib.load(mask).dataobj) > 0
    fit = TensorModel(table, fit_method="OLS").fit(np.asarray(image.dataobj, dtype=float), inside)
    d = fit.quadratic_form.copy()
    d[np.linalg.eigvalsh(d).min(axis=-1) < 0] = 0
    out = nib.Nifti1Image(lower_triangular(d)[:, :, :, None, :].astype(np.float32), image.affine)
    out.header.set_intent("symmetric matrix")
    out.header.set_qform(image.affine, code=1)
    out.header.set_sform(image.affine, code=1)
    nib.save(out, os.path.join(here, "dipy-tensors.nii.gz"))
    print("zero voxels:", int((~(d != 0).any(axis=(-1, -2))).sum()), "of", inside.size)
