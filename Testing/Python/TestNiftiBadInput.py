"""DTI Nifti Reader on bad input: truncated .nii and .nii.gz, singular and NaN affines, forced
layouts that do not fit, a dim that overflows, wrong vox_offset, unsupported datatypes, not
NIfTI at all, NaN values, out-of-range enumerations, a gzip stream that claims 4 GB. Each gives
one clear error naming the file (or a warning where the file is usable), an empty output, no
crash, and no allocation beyond what the file holds (peak RSS checked)."""
import gzip
import os
import resource
import struct

import numpy as np
import nibabel as nib

import dtitest
import niftitest as nt
from dtitest import check

simple = dtitest.load_plugin()
work = nt.temp_dir("NiftiBadInput")
rng = np.random.default_rng(16)


def path(name):
    return os.path.join(work, name)


def good_tensors(name, shape=(3, 4, 5)):
    """A valid FSL-layout tensor file: positive definite tensors, an oblique affine."""
    d = np.zeros(shape + (6,), dtype=np.float32)
    d[..., 0], d[..., 3], d[..., 5] = 1.7e-3, 0.4e-3, 0.3e-3
    d[..., 1] = 1e-4 * rng.standard_normal(shape)
    affine = np.array([[2.0, 0.1, 0, -10], [-0.1, 2.0, 0, 5], [0, 0, 2.5, 3], [0, 0, 0, 1]])
    return nt.save(d, affine, path(name))


def patch(name, source, offset, fmt, *values):
    """A copy of the uncompressed `source` with struct-packed values at `offset`."""
    data = bytearray(open(source, "rb").read())
    data[offset:offset + struct.calcsize(fmt)] = struct.pack(fmt, *values)
    open(path(name), "wb").write(bytes(data))
    return path(name)


def expect_error(label, file, words, **properties):
    image, log = nt.read(file, **properties)
    missing = [w for w in words if w not in log]
    check(image.GetNumberOfPoints() == 0 and "ERR" in log and os.path.basename(file) in log
          and not missing, "%s: an error naming the file and %s, empty output" % (label, words))
    first = [line for line in log.splitlines() if "vtkDTINiftiReader (" in line]
    print("      " + (first[0].split("): ", 1)[-1][:240] if first else ""))


base = good_tensors("good.nii")
image, log = nt.read(base)
check(image.GetNumberOfPoints() == 60 and "ERR" not in log, "control: the valid file reads")

raw = open(base, "rb").read()
open(path("truncated.nii"), "wb").write(raw[:-100])
expect_error("truncated .nii", path("truncated.nii"), ["truncated", "vox_offset"])
gz = gzip.compress(raw)
open(path("truncated.nii.gz"), "wb").write(gz[:len(gz) // 2])
expect_error("truncated .nii.gz", path("truncated.nii.gz"), ["truncated"])
open(path("garbage.nii.gz"), "wb").write(gz[:20] + bytes(rng.integers(0, 256, 200, dtype=np.uint8)))
expect_error("corrupt gzip stream", path("garbage.nii.gz"), ["NIfTI"])

# srow_x at 280, srow_y at 296, srow_z at 312 (sform_code 1 from nibabel).
expect_error("singular sform", patch("singular.nii", base, 280, "<4f", 0, 0, 0, -10),
             ["sform", "singular"])
expect_error("NaN sform", patch("nan.nii", base, 296, "<4f", 0, np.nan, 0, 5), ["NaN"])
no_sform = patch("qform_nan.nii", base, 254, "<h", 0)
expect_error("NaN qform (sform_code 0)", patch("qform_nan2.nii", no_sform, 268, "<f", np.nan),
             ["qform", "NaN"])

expect_error("6 volumes forced to Full 3x3", base, ["needs 9 values a voxel", "has 6"],
             TensorLayout=4)
expect_error("6 volumes forced to an unknown layout (9)", base, ["TensorLayout is 9"],
             TensorLayout=9)
expect_error("TensorFrame 3", base, ["TensorFrame is 3"], TensorFrame=3)
expect_error("OutputSpace 2", base, ["OutputSpace is 2"], OutputSpace=2)
expect_error("NonFiniteSamples -1", base, ["NonFiniteSamples is -1"], NonFiniteSamples=-1)
vectors = nt.save(np.ones((3, 4, 5, 3)), np.eye(4), path("vectors.nii"))
expect_error("eigen set forced on a 3-volume file not named _V1", vectors, ["_V1.nii"],
             TensorLayout=5)

# dim at 40 (int16 x 8), datatype 70, bitpix 72, vox_offset 108, sizeof_hdr 0, magic 344.
expect_error("dim that overflows (7 x 32767)",
             patch("overflow.nii", base, 40, "<8h", 7, *([32767] * 7)), ["2^59"])
expect_error("dim[0] = 9", patch("dim0.nii", base, 40, "<h", 9), ["dim[0] is 9"])
expect_error("negative dim", patch("negdim.nii", base, 42, "<h", -3), ["dim[1] is -3"])
expect_error("vox_offset inside the header", patch("voxoff.nii", base, 108, "<f", 100.0),
             ["vox_offset", "352"])
expect_error("vox_offset past the end", patch("voxend.nii", base, 108, "<f", 4096.0),
             ["truncated", "vox_offset"])
expect_error("vox_offset not whole", patch("voxfrac.nii", base, 108, "<f", 352.5),
             ["vox_offset"])
expect_error("datatype complex64", patch("complex.nii", base, 70, "<hh", 32, 64),
             ["complex64"])
expect_error("datatype rgb24", patch("rgb.nii", base, 70, "<hh", 128, 24), ["rgb24"])
expect_error("bitpix disagrees", patch("bitpix.nii", base, 72, "<h", 64), ["bitpix"])
expect_error("NIfTI-2 header", patch("nifti2.nii", base, 0, "<i", 540), ["NIfTI-2"])
expect_error(".hdr/.img magic", patch("ni1.nii", base, 344, "4s", b"ni1\0"), [".hdr/.img"])
open(path("text.nii"), "w").write("not a NIfTI file at all\n" * 40)
expect_error("a text file", path("text.nii"), ["expected 348"])
expect_error("missing file", path("absent.nii"), ["does not exist"])
os.makedirs(path("folder.nii"), exist_ok=True)
expect_error("a directory", path("folder.nii"), ["directory"])

# NaN values: rejected by default, replaced with 0 and flagged on request.
d = np.asarray(nib.load(base).dataobj).copy()
d[1, 2, 3, 4] = np.nan
nan_file = nt.save(d, nib.load(base).affine, path("nanvalue.nii"))
expect_error("a NaN tensor value", nan_file, ["NaN or Inf", "1 of 60"])
image, log = nt.read(nan_file, NonFiniteSamples=1)
flags = nt.array_ijk(image, "NonFiniteSample")
check(image.GetNumberOfPoints() == 60 and "1 of 60 voxels" in log and flags.sum() == 1
      and flags[1, 2, 3] == 1 and nt.array_ijk(image, "Mask")[1, 2, 3] == 0
      and np.all(nt.tensors_ijk(image)[1, 2, 3] == 0),
      "Replace With Zero: the voxel is 0, Mask 0, NonFiniteSample 1, one warning")

# A gzip stream whose header claims 1000^3 x 6 float32 (24 GB) with 352 bytes behind it: an
# error, and the peak memory of this process grows by far less than the claim.
claim = bytearray(raw[:352])
claim[40:56] = struct.pack("<8h", 4, 1000, 1000, 1000, 6, 1, 1, 1)
open(path("bomb.nii.gz"), "wb").write(gzip.compress(bytes(claim)))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
image, log = nt.read(path("bomb.nii.gz"))
grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024.0
check(image.GetNumberOfPoints() == 0 and "bomb.nii.gz" in log and grown < 64,
      "a .nii.gz claiming 24 GB with 352 bytes: an error, peak RSS grew %.1f MB" % grown)
claim[40:56] = struct.pack("<8h", 3, 1000, 1000, 1000, 1, 1, 1, 1)  # 4 GB of scalars
open(path("bomb3.nii.gz"), "wb").write(gzip.compress(bytes(claim)))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
image, log = nt.read(path("bomb3.nii.gz"))
grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024.0
check(image.GetNumberOfPoints() == 0 and ("truncated" in log or "memory" in log) and grown < 64,
      "a .nii.gz claiming 4 GB of scalars: an error, peak RSS grew %.1f MB" % grown)
# The memory budget (vtkDTIMemoryBudget.h, DTIFIBERS_MEMORY_LIMIT_MB): a 64 x 64 x 64 tensor
# .nii.gz needs 16 MiB (10.5 MB of output, 6.3 MB inflated); under a 4 MB limit it is refused
# saying why; without the limit it reads.
big = good_tensors("budget.nii.gz", shape=(64, 64, 64))
os.environ["DTIFIBERS_MEMORY_LIMIT_MB"] = "4"
try:
    expect_error("over the memory budget", big, ["memory", "budget.nii.gz"])
finally:
    del os.environ["DTIFIBERS_MEMORY_LIMIT_MB"]
image, log = nt.read(big)
check(image.GetNumberOfPoints() == 64 ** 3 and "ERR" not in log,
      "the same file without the limit: read")
dtitest.finish()
