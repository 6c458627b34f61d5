"""DTI Nrrd Reader on hostile input: each case gets a clear error
(or a defined result), never a crash:

- a file whose samples and output arrays cannot fit the memory budget (vtkDTIMemoryBudget.h:
  free memory, address-space limit, DTIFIBERS_MEMORY_LIMIT_MB) is refused before anything is
  allocated; an allocation that fails anyway is reported, not an abort;
- a directory, a missing file or a data file that is a directory is named as such;
- ApplyMeasurementFrame off reads a file whose measurement frame is singular;
- tiny spacings are printed as numbers ("1e-120"), never as "-0.000000".
"""
import os
import resource
import struct

import dtitest
import nrrdtest
from dtitest import CapturedErrors, check

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("ReliabilityReader")

TENSOR_HEADER = ("NRRD0004\ntype: {type}\ndimension: 4\nspace: right-anterior-superior\n"
                 "sizes: 6 {n} {n} {n}\nspace directions: none ({s},0,0) (0,{s},0) (0,0,{s})\n"
                 "kinds: 3D-symmetric-matrix domain domain domain\nendian: little\n"
                 "encoding: raw\nspace origin: (0,0,0)\n{extra}")


def path(name):
    return os.path.join(work, name)


def detached(name, n, sample_type="float", size=4, spacing="1"):
    """A detached-header tensor volume of n^3 voxels with a sparse (all-zero) data file."""
    with open(path(name + ".raw"), "wb") as f:
        f.truncate(6 * n ** 3 * size)
    open(path(name + ".nhdr"), "w").write(TENSOR_HEADER.format(
        type=sample_type, n=n, s=spacing, extra="data file: %s.raw\n" % name))
    return path(name + ".nhdr")


def read(file_name, **properties):
    """(points, error log) of a fresh reader on `file_name`."""
    with CapturedErrors() as log:
        reader = simple.DTINrrdReader(FileName=file_name, **properties)
        reader.UpdatePipeline()
        points = reader.GetDataInformation().GetNumberOfPoints()
    simple.Delete(reader)
    return points, log.text


# --- item 7: directories and missing files are named as such -----------------------------------
os.makedirs(path("dir.nrrd"), exist_ok=True)
points, text = read(path("dir.nrrd"))
check(points == 0 and "is a directory" in text and "hit EOF" not in text,
      "FileName a directory: 'is a directory' (got %r)" % text[:300])
points, text = read(path("no-such-file.nrrd"))
check(points == 0 and "does not exist" in text, "FileName missing: 'does not exist'")
open(path("datafile_is_dir.nhdr"), "w").write(
    "NRRD0004\ntype: float\ndimension: 4\nsizes: 6 4 4 4\n"
    "kinds: 3D-symmetric-matrix domain domain domain\nendian: little\nencoding: raw\n"
    "data file: %s\n" % path("dir.nrrd"))
points, text = read(path("datafile_is_dir.nhdr"))
check(points == 0 and "data file" in text and "is a directory" in text and "fread" not in text,
      "a data file that is a directory: named as such (got %r)" % text[:300])
if os.geteuid() != 0:  # root reads every file
    unreadable = detached("unreadable", 4)
    os.chmod(unreadable, 0)
    points, text = read(unreadable)
    check(points == 0 and "not readable" in text, "an unreadable file: 'not readable'")

# --- item 7: small values are printed as numbers -------------------------------------------------
points, text = read(detached("tiny_spacing", 4, spacing="1e-120"))
check(points == 0 and "1e-120" in text and "0.000000" not in text,
      "spacing 1e-120: printed as 1e-120 (got %r)" % text[:300])
open(path("tiny_step.nhdr"), "w").write(
    "NRRD0004\ntype: float\ndimension: 4\nsizes: 6 4 4 4\nspacings: NaN -1e-120 1 1\n"
    "kinds: 3D-symmetric-matrix domain domain domain\nendian: little\nencoding: raw\n"
    "data file: tiny_spacing.raw\n")
points, text = read(path("tiny_step.nhdr"))
check(points == 0 and "-1e-120" in text and "-0.000000" not in text,
      "per-axis spacing -1e-120: printed as -1e-120 (got %r)" % text[:300])

# --- item 6: ApplyMeasurementFrame off accepts a singular frame ---------------------------------
header = TENSOR_HEADER.format(type="float", n=4, s=1,
                              extra="measurement frame: (0,0,0) (0,0,0) (0,0,0)\n\n")
open(path("zero_frame.nrrd"), "wb").write(
    header.encode() + struct.pack("<384f", *([1.7e-3, 0, 0, 0.3e-3, 0, 0.3e-3] * 64)))
points, text = read(path("zero_frame.nrrd"))
check(points == 0 and "not orthonormal" in text,
      "a singular frame, applied: refused (orthonormal)")
with CapturedErrors():  # (a reader without a file name says so)
    reader = simple.DTINrrdReader()
reader.ApplyMeasurementFrame = 0
with CapturedErrors() as log:
    reader.FileName = path("zero_frame.nrrd")
    data = dtitest.fetch(reader)
check(data.GetNumberOfPoints() == 64 and "ERROR" not in log.text,
      "a singular frame, ApplyMeasurementFrame off: 64 points, no error (log %r)" % log.text[:300])
tensors = dtitest.point_array(data, "Tensors")
check(abs(tensors[0, 0] - 1.7e-3) < 1e-9 and abs(tensors[0, 4] - 0.3e-3) < 1e-9,
      "ApplyMeasurementFrame off: the tensors as they are in the file")
applied = data.GetFieldData().GetArray("MeasurementFrameApplied")
check(applied is not None and applied.GetValue(0) == 0, "MeasurementFrameApplied = 0")

# --- item 4: the memory budget ------------------------------------------------------------------
# The override: 1 MiB for a 64^3 float file (6 MiB of samples, 9 MiB of output) is refused with
# what was needed, what is available and how to change it; without it the file reads.
small = detached("budget64", 64)
os.environ["DTIFIBERS_MEMORY_LIMIT_MB"] = "1"
points, text = read(small)
del os.environ["DTIFIBERS_MEMORY_LIMIT_MB"]
check(points == 0 and "needs about" in text and "DTIFIBERS_MEMORY_LIMIT_MB" in text,
      "over the budget (DTIFIBERS_MEMORY_LIMIT_MB=1): refused, saying why (got %r)" % text[:400])
points, text = read(small)
check(points == 64 ** 3 and "ERROR" not in text, "within the budget: the same file reads")


def vm_size():
    for line in open("/proc/self/status"):
        if line.startswith("VmSize:"):
            return int(line.split()[1]) * 1024
    raise AssertionError("no VmSize")


soft, hard = resource.getrlimit(resource.RLIMIT_AS)
try:
    # The reproducer: a 512^3 float tensor file (3 GiB of samples, 4.5 GiB of output) that
    # passes every size check, under an address-space limit 4 GiB above what is in use.
    big = detached("big512", 512)
    resource.setrlimit(resource.RLIMIT_AS, (vm_size() + 4 * 1024 ** 3, hard))
    points, text = read(big)
    check(points == 0 and "needs about" in text and "Unable to allocate" not in text,
          "512^3 under an address-space limit: refused before allocating (got %r)" % text[:400])

    # An allocation that fails although the budget said yes (budget forced high): a signed-char
    # file of 256^3 voxels (96 MiB) whose float tensors need 576 MiB, under a limit 300 MiB above
    # what is in use, ends in an error, not in an abort.
    chars = detached("chars256", 256, sample_type="signed char", size=1)
    os.environ["DTIFIBERS_MEMORY_LIMIT_MB"] = "1000000"
    resource.setrlimit(resource.RLIMIT_AS, (vm_size() + 300 * 1024 ** 2, hard))
    points, text = read(chars)
    check(points == 0 and "Not enough memory" in text,
          "an allocation that fails: a clear error (got %r)" % text[-400:])
finally:
    resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
    os.environ.pop("DTIFIBERS_MEMORY_LIMIT_MB", None)
    for name in ("big512", "chars256"):
        if os.path.exists(path(name + ".raw")):
            os.remove(path(name + ".raw"))
points, text = read(small)
check(points == 64 ** 3, "after the limits are lifted, files read again")

dtitest.finish()
