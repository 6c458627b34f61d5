#!/usr/bin/python3
"""Seeds of FuzzNifti (Testing/Fuzz/corpus/nifti): small NIfTI-1 files written by nibabel, each
prefixed with the harness's options byte (bit 0: gzip; the rest: TensorLayout, TensorFrame).

    /usr/bin/python3 Testing/Fuzz/make_nifti_corpus.py
"""
import io
import os

import numpy as np
import nibabel as nib

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "nifti")
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(7)
oblique = np.array([[1.9, 0.2, 0.1, -9], [-0.2, 1.9, -0.3, 12], [-0.1, 0.3, 2.0, -7], [0, 0, 0, 1]])


def tensors(shape):
    d = np.zeros(shape + (6,), dtype=np.float32)
    d[..., 0], d[..., 3], d[..., 5] = 1.5e-3, 0.6e-3, 0.4e-3
    d[..., [1, 2, 4]] = 1e-4 * rng.standard_normal(shape + (3,))
    return d


def nifti_bytes(data, affine, big=False, intent=None, descrip=None, qform_only=False,
                slope=None):
    image = nib.Nifti1Image(data, affine)
    header = image.header
    if big:
        header = header.as_byteswapped(">")
        image = nib.Nifti1Image(data, affine, header)
        header = image.header
    if intent:
        header.set_intent(intent)
    if descrip:
        header["descrip"] = descrip
    header.set_qform(affine, code=1)
    header.set_sform(None if qform_only else affine, code=0 if qform_only else 1)
    if slope:
        header.set_slope_inter(*slope)
    buffer = io.BytesIO()
    file_map = nib.Nifti1Image.make_file_map({"image": buffer, "header": buffer})
    image.to_file_map(file_map)
    return buffer.getvalue()


seeds = {
    "fsl-4d": (0, nifti_bytes(tensors((3, 2, 2)), oblique)),
    "fsl-4d-gz": (1, nifti_bytes(tensors((3, 2, 2)), oblique)),
    "symmat-5d-be": (0, nifti_bytes(tensors((2, 2, 2))[:, :, :, None, :], oblique, big=True,
                                    intent="symmetric matrix")),
    "mrtrix-qform": (2 * 3, nifti_bytes(tensors((2, 3, 1)), oblique, descrip="MRtrix version: 3",
                                        qform_only=True)),
    "full-9": (2 * 4, nifti_bytes(rng.random((2, 2, 2, 9)).astype(np.float32), np.eye(4))),
    "int16-scaled": (0, nifti_bytes((rng.random((3, 3, 2, 6)) * 1000).astype(np.int16), oblique,
                                    slope=(1e-6, 0.0))),
    "scalars-uint8": (2 * 6, nifti_bytes((rng.random((4, 3, 2)) * 255).astype(np.uint8), oblique)),
    "dwi-float64": (1, nifti_bytes(rng.random((2, 2, 2, 5)), np.diag([-2.0, 2, 2, 1]))),
}
for name, (options, data) in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes([options]) + data)
print("wrote %d seeds to %s" % (len(seeds), out))
