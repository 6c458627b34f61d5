"""Bad NRRD input gets exactly one clear error and an empty output (no points, no arrays), never
a crash, a hang or NaN: truncated, too long or missing data, wrong sizes, zero-sized axes,
unknown kinds, 5 components for a tensor kind, 2-D tensors, absurd or degenerate spacing, a
frame that is no rotation, NaN/Inf samples (and their replacement when asked for), garbage."""
import gzip
import os

import numpy as np

import dtitest
import nrrdtest
from dtitest import check
from nrrdtest import unu

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("NrrdReaderBadInput")


def path(name):
    return os.path.join(work, name)


unu("save", "-i", nrrdtest.HELIX, "-f", "nrrd", "-e", "raw", "-o", path("good.nhdr"))
good_header = open(path("good.nhdr")).read()
raw = open(path("good.raw"), "rb").read()


def variant(name, replacements=(), data=None, encoding_gzip=False):
    """A copy of the helix with header lines replaced and/or other data bytes."""
    header = good_header.replace("data file: good.raw", "data file: %s.raw" % name)
    for old, new in replacements:
        if old.endswith(":"):  # drop the whole line of that field
            header = "".join(l for l in header.splitlines(True) if not l.startswith(old))
            continue
        check(old in header, "%s: the header has %r to replace" % (name, old))
        header = header.replace(old, new, 1)
    if encoding_gzip:
        header = header.replace("encoding: raw", "encoding: gzip")
    open(path(name + ".nhdr"), "w").write(header)
    if data is not None:
        open(path(name + ".raw"), "wb").write(data)
    return path(name + ".nhdr")


floats = np.frombuffer(raw, dtype="<f4")
with_nan = floats.copy()
with_nan[7 * 1000 + 3] = np.nan  # one tensor component of voxel 1000
with_nan[7 * 2000] = np.inf      # the confidence of voxel 2000
huge = floats.copy()
# Finite floats (xx xy xz yy yz zz) that leave the float range once rotated: M D M^T reaches
# 2.2 x FLT_MAX with the helix's frame.
huge[7 * 3000 + 1: 7 * 3000 + 7] = np.array([1, -1, 1, 1, -1, 1]) * 3e38
cases = [
    ("truncated raw", variant("truncated", data=raw[: len(raw) // 2]), "458752 bytes"),
    ("raw longer than the sizes", variant("long", data=raw + bytes(64)), "917568 bytes"),
    ("missing data file", variant("missing"), "couldn't open"),
    ("truncated gzip", variant("gztrunc", data=gzip.compress(raw)[:30000], encoding_gzip=True),
     "truncated or the sizes are wrong"),
    ("gzip longer than the sizes",
     variant("gzlong", data=gzip.compress(raw + bytes(100)), encoding_gzip=True),
     "truncated or the sizes are wrong"),
    ("zero-sized axis", variant("zero", [("sizes: 7 64 32 16", "sizes: 7 64 0 16")], raw),
     "size is zero"),
    ("5 components for a masked tensor kind",
     variant("five", [("sizes: 7 64 32 16", "sizes: 5 64 32 16")], raw[: 5 * 32768 * 4]),
     "requires size 7"),
    ("unknown kind", variant("kind", [("kinds: 3D-masked-symmetric-matrix", "kinds: banana")],
                             raw), "banana"),
    ("2-D tensors", variant("twod", [("sizes: 7 64 32 16", "sizes: 3 64 32 16"),
                                     ("3D-masked-symmetric-matrix", "2D-symmetric-matrix")],
                            raw[: 3 * 32768 * 4]), "2-D tensors"),
    ("4 axes, no kinds, no space: no way to tell the components",
     variant("domains", [("space:", ""), ("space directions:", ""), ("space origin:", ""),
                         ("measurement frame:", ""), ("kinds:", "")], raw), "4 spatial axes"),
    ("absurd spacing", variant("spacing", [("(3.125,0,0)", "(1e300,0,0)")], raw), "spacing"),
    ("zero spacing", variant("spacing0", [("(3.125,0,0)", "(0,0,0)")], raw), "spacing of 0"),
    ("parallel directions", variant("parallel", [("(0,6.25,0)", "(6.25,0,0)")], raw),
     "parallel"),
    ("NaN origin", variant("origin", [("(-98.4375,-96.875,-93.75)", "(-98.4375,nan,-93.75)")],
                           raw), "origin"),
    ("frame that scales", variant("frame", [("measurement frame: (0.42857099999999998,",
                                             "measurement frame: (2,")], raw), "orthonormal"),
    ("NaN and Inf samples", variant("nan", data=with_nan.tobytes()), "in 2 of 32768 voxels"),
    ("values that overflow the float range once rotated (found by fuzzing)",
     variant("huge", data=huge.tobytes()), "beyond the float range once rotated) in 1 of"),
    ("wrong dimension", variant("dimension", [("dimension: 4", "dimension: 3")], raw), "sizes"),
    ("unknown type", variant("type", [("type: float", "type: quaternion")], raw), "quaternion"),
]
open(path("garbage.nrrd"), "wb").write(bytes(range(256)) * 3)
open(path("empty.nrrd"), "wb").write(b"")
open(path("magic.nrrd"), "w").write("NRRD0004\n")
cases += [("garbage", path("garbage.nrrd"), "magic"), ("empty file", path("empty.nrrd"), "EOF"),
          ("magic only", path("magic.nrrd"), "data file"),
          ("no such file", path("nothing-here.nrrd"), "nothing-here.nrrd")]

for label, name, expected in cases:
    image, errors = nrrdtest.read(name)
    pd = image.GetPointData()
    check(errors.count("ERROR") == 1, "%s: exactly one error" % label)
    check(expected in errors, "%s: the error says %r" % (label, expected))
    check(image.GetNumberOfPoints() == 0 and pd.GetNumberOfArrays() == 0,
          "%s: empty output" % label)

# No file name at all.
with dtitest.CapturedErrors() as log:
    reader = simple.DTINrrdReader()
    out = dtitest.fetch(reader)
check(log.text.count("ERROR") == 1 and "No file name" in log.text and out.GetNumberOfPoints() == 0,
      "no file name: one error, empty output")

# After a bad file, a good one loads again in the same reader (nothing stale, nothing stuck).
with dtitest.CapturedErrors() as log:  # setting FileName already reads the header
    reader.FileName = path("truncated.nhdr")
    out = dtitest.fetch(reader)
check(out.GetNumberOfPoints() == 0 and log.text.count("ERROR") == 1, "bad file: one error, empty")
with dtitest.CapturedErrors() as log:  # setting FileName already reads the header
    reader.FileName = path("good.nhdr")
    out = dtitest.fetch(reader)
check(out.GetNumberOfPoints() == 32768 and "ERROR" not in log.text, "then a good file loads")
with dtitest.CapturedErrors() as log:  # setting FileName already reads the header
    reader.FileName = path("nan.nhdr")
    out = dtitest.fetch(reader)
check(out.GetNumberOfPoints() == 0 and out.GetPointData().GetNumberOfArrays() == 0,
      "then a NaN file: empty again, nothing of the good file is left")

# NaN/Inf replaced on request: zero tensors, zero mask, flagged, one warning, no NaN out.
image, errors = nrrdtest.read(path("nan.nhdr"), NonFiniteSamples="Replace With Zero")
check("ERROR" not in errors and "2 of 32768 voxels" in errors and "Warning" in errors,
      "replace mode: a warning counts the voxels, no error")
flags = nrrdtest.array(image, "NonFiniteSample")
check(list(np.nonzero(flags)[0]) == [1000, 2000], "replace mode: NonFiniteSample marks them")
tensors = nrrdtest.array(image, "Tensors").reshape(-1, 9)
mask = nrrdtest.array(image, "Mask")
check(np.all(np.isfinite(tensors)) and np.all(np.isfinite(mask)), "replace mode: no NaN or Inf")
check(np.all(tensors[[1000, 2000]] == 0) and np.all(mask[[1000, 2000]] == 0),
      "replace mode: those voxels are 0, their Mask too")
good, _ = nrrdtest.read(path("good.nhdr"))
others = np.ones(32768, bool)
others[[1000, 2000]] = False
check(np.array_equal(tensors[others], nrrdtest.array(good, "Tensors").reshape(-1, 9)[others]),
      "replace mode: every other voxel is untouched")
check(good.GetPointData().GetArray("NonFiniteSample") is None,
      "a clean file gets no NonFiniteSample array")

dtitest.finish()
