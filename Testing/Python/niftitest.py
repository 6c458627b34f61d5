"""Helpers of the NIfTI reader tests (TestNifti*.py): tensor files written for real by MRtrix3
(dwi2tensor, mrconvert) and from DIPY 1.6 fits (in DIPY's, FSL's and dtifit's layouts), the
DTI Nifti Reader's output as numpy arrays, and world coordinates through the direction matrix.

FSL itself is not packaged in Debian: the FSL-layout files (dtifit --save_tensor's upper
triangle, the _V1/_V2/_V3/_L1/_L2/_L3 set) are written here from DIPY's fit, which is made with
the FSL-convention bvecs that MRtrix3 exports (mrconvert -export_grad_fsl), so its tensors are in
FSL's frame (voxel axes, x negated when det > 0) exactly as dtifit's would be."""
import os
import shutil
import subprocess

import numpy as np
import nibabel as nib

import dtitest
from dtitest import CapturedErrors
from vtkmodules.util.numpy_support import vtk_to_numpy

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "mrtrix")
MSMT_DWI = os.path.join(DATA, "dwi-msmt-15x15x11.mif")
MSMT_MASK = os.path.join(DATA, "mask-msmt-15x15x11.mif")
DIPY_FILES = "/usr/lib/python3/dist-packages/dipy/data/files"
SMALL_101D = os.path.join(DIPY_FILES, "small_101D")


def run(*command, cwd=None):
    result = subprocess.run([str(c) for c in command], cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError("%s failed: %s" % (" ".join(map(str, command)), result.stderr))
    return result.stdout


def mrtrix(name, *arguments):
    """Runs an MRtrix3 command (Debian's mrtrix3 package), quietly, overwriting outputs."""
    path = shutil.which(name)
    if path is None:
        raise AssertionError("%s not found: install Debian's mrtrix3" % name)
    return run(path, "-quiet", "-force", *arguments)


def temp_dir(name):
    root = os.path.join(os.path.abspath(dtitest.args().output_dir), name)
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    return root


def save(data, affine, path, intent=None, description=None, qform_only=False):
    """Writes float32 `data` with `affine` (sform and qform code 1, as mrconvert does)."""
    image = nib.Nifti1Image(np.asarray(data, dtype=np.float32), affine)
    header = image.header
    if intent is not None:
        header.set_intent(intent)
    if description is not None:
        header["descrip"] = description
    header.set_qform(affine, code=1)
    header.set_sform(None if qform_only else affine, code=0 if qform_only else 1)
    nib.save(image, path)
    return path


def lower(d):
    """(..., 3, 3) -> (..., 6) in DIPY's / NIfTI's lower-triangle order xx xy yy xz yz zz."""
    return np.stack([d[..., 0, 0], d[..., 0, 1], d[..., 1, 1], d[..., 0, 2], d[..., 1, 2],
                     d[..., 2, 2]], axis=-1)


def upper(d):
    """(..., 3, 3) -> (..., 6) in FSL dtifit's order xx xy xz yy yz zz."""
    return np.stack([d[..., 0, 0], d[..., 0, 1], d[..., 0, 2], d[..., 1, 1], d[..., 1, 2],
                     d[..., 2, 2]], axis=-1)


def dipy_fit(dwi_path, bvals, bvecs, mask=None):
    """DIPY 1.6 TensorModel (OLS, as dwi2tensor -ols) on `dwi_path` with the given table;
    returns the fit (quadratic_form, evals, evecs in the table's frame) and the affine."""
    from dipy.core.gradients import gradient_table
    from dipy.io.gradients import read_bvals_bvecs
    from dipy.reconst.dti import TensorModel
    image = nib.load(dwi_path)
    b, v = read_bvals_bvecs(bvals, bvecs)
    table = gradient_table(b, v)
    fit = TensorModel(table, fit_method="OLS").fit(np.asarray(image.dataobj, dtype=float), mask)
    return fit, image.affine


def fsl_flip(affine):
    """FSL's handedness rule: F = diag(-1, 1, 1) when det of the 3x3 is positive."""
    return np.diag([-1.0, 1.0, 1.0]) if np.linalg.det(affine[:3, :3]) > 0 else np.eye(3)


def polar(a):
    u, _, vt = np.linalg.svd(a)
    return u @ vt


def to_world(d_fsl, affine):
    """The test's own conversion of FSL-frame tensors to world: Q D Q^T, Q = polar(A) F."""
    q = polar(affine[:3, :3]) @ fsl_flip(affine)
    return np.einsum("ij,...jk,lk->...il", q, d_fsl, q)


def read(path, **properties):
    """Runs the DTI Nifti Reader; returns (image, errors and warnings text)."""
    simple = dtitest.load_plugin() if not hasattr(read, "simple") else read.simple
    read.simple = simple
    with CapturedErrors() as log:
        reader = simple.DTINiftiReader(FileName=path, **properties)
        image = dtitest.fetch(reader)
        reader.UpdatePipelineInformation()  # as the GUI does after Apply
        information = reader.GetProperty("LayoutInformation").GetElement(0)
    simple.Delete(reader)
    read.information = information
    return image, log.text


def tensors_ijk(image):
    """(nx, ny, nz, 3, 3) tensors of the reader's output, indexed like the NIfTI array."""
    nx, ny, nz = image.GetDimensions()
    t = vtk_to_numpy(image.GetPointData().GetArray("Tensors")).astype(float)
    return t.reshape(nz, ny, nx, 3, 3).transpose(2, 1, 0, 3, 4)


def array_ijk(image, name):
    nx, ny, nz = image.GetDimensions()
    a = vtk_to_numpy(image.GetPointData().GetArray(name)).astype(float)
    return a.reshape((nz, ny, nx) + a.shape[1:]).transpose((2, 1, 0) + tuple(range(3, a.ndim + 2)))


def index_to_world(image):
    """The 4x4 that the image's origin, spacing and direction matrix make."""
    m = image.GetDirectionMatrix()
    d = np.array([[m.GetElement(r, c) for c in range(3)] for r in range(3)])
    out = np.eye(4)
    out[:3, :3] = d * np.array(image.GetSpacing())
    out[:3, 3] = image.GetOrigin()
    return out


def field(image, name):
    a = image.GetFieldData().GetAbstractArray(name)
    if a is None:
        raise AssertionError("no field data array %r" % name)
    if a.IsNumeric():
        return vtk_to_numpy(a).astype(float)
    return [a.GetValue(i) for i in range(a.GetNumberOfValues())]


def fa(d):
    """Fractional anisotropy of (..., 3, 3) tensors (the test's own formula)."""
    ev = np.linalg.eigvalsh(d)
    mean = ev.mean(axis=-1, keepdims=True)
    num = np.sqrt(((ev - mean) ** 2).sum(-1))
    den = np.sqrt((ev ** 2).sum(-1))
    return np.where(den > 0, np.sqrt(1.5) * num / np.where(den > 0, den, 1), 0.0)
