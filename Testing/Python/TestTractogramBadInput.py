"""Bad tractograms get exactly one clear error naming the file and what is wrong, and an empty
output (no points, no cells), never a crash, a hang or NaN: truncated .tck and .trk files, a NaN
in the middle of a .trk, absurd counts, garbage, empty and missing files, a directory, a .tsf of
other streamlines, a file larger than the memory budget; the writer's bad cases too. After a bad
file a good one loads in the same reader."""
import os

import nibabel as nib
import numpy as np

import dtitest
import tractogramtest as tt
from dtitest import check

simple = tt.simple
work = tt.temp_dir("TractogramBadInput")


def path(name):
    return os.path.join(work, name)


def tck_bytes(triplets, keys=""):
    head = "mrtrix tracks\n%sdatatype: Float32LE\nfile: . 128\nEND\n" % keys
    return head.encode().ljust(128, b"\0") + np.asarray(triplets, "<f4").tobytes()


def put(name, data):
    open(path(name), "wb").write(data)
    return path(name)


nan3, inf3 = [np.nan] * 3, [np.inf] * 3
good_tck = tck_bytes([[1, 2, 3], [4, 5, 6], nan3, [7, 8, 9], nan3, inf3])
put("good.tck", good_tck)
rng = np.random.default_rng(7)
lines = [rng.random((n, 3), np.float32) * 10 for n in (3, 4, 5)]
nib.streamlines.save(nib.streamlines.Tractogram(lines, affine_to_rasmm=np.eye(4)), path("good.trk"))
trk = open(path("good.trk"), "rb").read()
nan_body = bytearray(trk)  # point 1's x of streamline 0 becomes NaN
nan_body[1000 + 4 + 12 + 4: 1000 + 4 + 12 + 8] = np.float32(np.nan).tobytes()
count_body = bytearray(trk)
count_body[988:992] = np.int32(10 ** 9).tobytes()
claims_body = bytearray(trk)
claims_body[1000:1004] = np.int32(2 ** 31 - 1).tobytes()
hdr_body = bytearray(trk)
hdr_body[996:1000] = np.int32(1234).tobytes()
os.makedirs(path("folder.tck"), exist_ok=True)

cases = [
    ("truncated .tck body", put("cut.tck", good_tck[:-20]), "without the Inf triplet"),
    ("truncated .tck header", put("head.tck", good_tck[:40]), "no END line"),
    ("a .tck triplet mixing NaN and numbers",
     put("mixed.tck", tck_bytes([[1, 2, 3], [np.nan, 1, 2], inf3])), "mixes finite, NaN"),
    ("a .tck of Float64", put("f64.tck", good_tck.replace(b"Float32LE", b"Float64LE")),
     "expected Float32LE or Float32BE"),
    ("a .tck data offset past the end",
     put("offset.tck", good_tck.replace(b"file: . 128", b"file: . 999")), "past the end"),
    ("an empty .tck", put("empty.tck", b""), "empty file"),
    ("garbage .tck", put("garbage.tck", bytes(range(256)) * 4), "not an MRtrix3 .tck"),
    ("truncated .trk header", put("head.trk", trk[:500]), "shorter than the 1000-byte"),
    ("truncated .trk body", put("cut.trk", trk[:-6]), "past the end of the file"),
    ("a NaN in the middle of a .trk", put("nan.trk", bytes(nan_body)), "NaN or Inf coordinate"),
    ("a .trk n_count of 10^9", put("count.trk", bytes(count_body)),
     "n_count claims 1000000000 streamlines"),
    ("a .trk streamline of 2^31-1 points", put("claims.trk", bytes(claims_body)),
     "claims 2147483647 points"),
    ("a .trk hdr_size in neither byte order", put("hdr.trk", bytes(hdr_body)), "hdr_size"),
    ("garbage .trk", put("garbage.trk", b"TRACK" + bytes(2000)), "hdr_size is 0"),
    ("no such file", path("nothing-here.tck"), "nothing-here.tck"),
    ("a directory named .tck", path("folder.tck"), "is a directory"),
    ("not a tractogram name", put("fibers.xyz", good_tck), "does not end in .tck, .trk or .trx"),
]
for label, name, expected in cases:
    data, log = tt.read(name)
    check(log.count("ERROR") == 1, "%s: exactly one error" % label)
    check(expected in log and os.path.basename(name) in log,
          "%s: the error names the file and says %r" % (label, expected))
    check(data.GetNumberOfPoints() == 0 and data.GetNumberOfCells() == 0
          and data.GetCellData().GetNumberOfArrays() == 0, "%s: empty output" % label)

# Counts that only inform (.tck count: 10^12) reserve nothing: a warning, the real streamlines.
data, log = tt.read(put("claim.tck", tck_bytes([[1, 2, 3], nan3, inf3], "count: 1000000000000\n")))
check("ERROR" not in log and "Warning" in log and "1000000000000" in log
      and data.GetNumberOfCells() == 1, ".tck count of 10^12: one warning, the 1 streamline read")

# A .tsf of other streamlines, and a truncated one.
tsf = "mrtrix track scalars\ndatatype: Float32LE\nfile: . 64\nEND\n".encode().ljust(64, b"\0")
for label, values, expected in (
        ("a .tsf with other lengths", [1, 2, 3, np.nan, 4, np.nan], "more values than the 2 vertices of streamline 0"),
        ("a truncated .tsf", [1, 2, np.nan, 4], "end after 1 of the 2 streamlines")):
    name = put("bad.tsf", tsf + np.asarray(values, "<f4").tobytes())
    data, log = tt.read(path("good.tck"), ScalarFileName=name)
    check(log.count("ERROR") == 1 and expected in log and "bad.tsf" in log
          and data.GetNumberOfPoints() == 0, "%s: one error saying %r, empty output"
          % (label, expected))

# No file name; then a bad file and a good one in the same reader.
with dtitest.CapturedErrors() as log:
    reader = simple.DTITractogramReader()
    out = dtitest.fetch(reader)
check(log.text.count("ERROR") == 1 and "No file name" in log.text
      and out.GetNumberOfPoints() == 0, "no file name: one error, empty output")
for name, points in (("cut.trk", 0), ("good.trk", 12), ("nan.trk", 0), ("good.tck", 3)):
    with dtitest.CapturedErrors() as log:
        reader.FileName = path(name)
        out = dtitest.fetch(reader)
    check(out.GetNumberOfPoints() == points and (points == 0) == ("ERROR" in log.text),
          "same reader, %s: %d points%s" % (name, points, " and an error" if not points else ""))

# A file whose output does not fit the memory budget (DTIFIBERS_MEMORY_LIMIT_MB=64): refused
# before it is read.
big = np.zeros((6 * 1024 * 1024, 3), "<f4")
big[-1] = np.inf
put("big.tck", tck_bytes([]) + big.tobytes())
os.environ["DTIFIBERS_MEMORY_LIMIT_MB"] = "64"
data, log = tt.read(path("big.tck"))
del os.environ["DTIFIBERS_MEMORY_LIMIT_MB"]
check(log.count("ERROR") == 1 and "big.tck" in log and "needs" in log
      and data.GetNumberOfPoints() == 0, "beyond the memory budget: one error, empty output")
os.remove(path("big.tck"))

# The writer: an unwritable path, polydata without lines, cells that are not lines.
fibers = tt.polydata(lines)
log = tt.write(fibers, "/nonexistent-folder/x.tck")
check(log.count("ERROR") == 1 and "/nonexistent-folder/x.tck" in log,
      "writing into a missing folder: one error naming the file")
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
empty = vtkPolyData()
for ext in ("tck", "trk"):
    log = tt.write(empty, path("empty_out." + ext))
    back = nib.streamlines.load(path("empty_out." + ext))
    check("ERROR" not in log and len(back.streamlines) == 0,
          "polydata without lines: an empty .%s that nibabel reads (0 streamlines)" % ext)
check(tt.run("tckinfo", "-count", path("empty_out.tck")).split()[-1] == "0",
      "tckinfo counts 0 streamlines in it")
verts = vtkCellArray()
verts.InsertNextCell(1)
verts.InsertCellPoint(0)
fibers.SetVerts(verts)
log = tt.write(fibers, path("with_verts.tck"))
back = nib.streamlines.load(path("with_verts.tck"))
check("ERROR" not in log and log.count("Warning") == 1 and "not lines" in log
      and len(back.streamlines) == 3, "a vertex cell among the lines: one warning, 3 streamlines")
long_name = tt.polydata(lines, point_arrays={"a point array name of 30 bytes": np.ones(12, "f4")})
log = tt.write(long_name, path("long.trk"))
check("ERROR" not in log and "written as 'a point array name o'" in log
      and "a point array name o" in nib.streamlines.load(path("long.trk")).tractogram.data_per_point,
      ".trk name over 20 bytes: shortened with a warning")
dtitest.finish()
