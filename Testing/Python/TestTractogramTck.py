""".tck / .tsf through DTI Tractogram Reader and Writer against the peers, run for real on the
same files: MRtrix3 (tckgen on the oblique in-vivo crop, tckconvert both ways, tckedit,
tckinfo, tcksample, tsfvalidate), nibabel's .tck and DIPY 1.6's save_tractogram. .tck stores
RAS mm as float32: no coordinates are reconciled, every comparison is of the float32 bits
(except tckconvert's ASCII .vtk, which prints 6 significant digits: held to that rounding)."""
import os

import nibabel as nib
import numpy as np

import dtitest
import tractogramtest as tt
from dtitest import check
from vtkmodules.util.numpy_support import vtk_to_numpy

work = tt.temp_dir("TractogramTck")
DWI = os.path.join(tt.MRTRIX_DATA, "dwi-msmt-15x15x11.mif")
MASK = os.path.join(tt.MRTRIX_DATA, "mask-msmt-15x15x11.mif")


def path(name):
    return os.path.join(work, name)


def body(file_name):
    """The bytes after a .tck's header (its 'file: . OFFSET')."""
    raw = open(file_name, "rb").read()
    head = raw[: raw.index(b"\nEND\n")].decode()
    offset = int([l for l in head.splitlines() if l.startswith("file:")][0].split()[2])
    return raw[offset:]


def nib_points(file_name):
    s = nib.streamlines.load(file_name).streamlines
    return s.get_data(), np.concatenate([[0], np.cumsum(s._lengths)])


# 1. tckgen: our points are nibabel's, bit for bit, and MRtrix3's own ASCII export to 6 digits.
tckgen = path("tckgen.tck")
tt.run("tckgen", "-quiet", "-force", "-algorithm", "Tensor_Det", DWI, "-seed_image", MASK,
       "-mask", MASK, "-select", "300", "-minlength", "5", "-step", "0.5", tckgen)
data, log = tt.read(tckgen)
check("ERROR" not in log and "Warning" not in log, "tckgen .tck: read without errors")
check(data.GetNumberOfCells() == 300, "tckgen .tck: 300 polylines")
ref_points, ref_offsets = nib_points(tckgen)
check(tt.same_bits(tt.points(data), ref_points), "tckgen .tck: %d points are nibabel's, "
      "bit for bit" % len(ref_points))
check(np.array_equal(tt.offsets(data), ref_offsets), "tckgen .tck: the streamline offsets too")
check(np.array_equal(tt.connectivity(data), np.arange(len(ref_points))),
      "tckgen .tck: each polyline's points in file order")
check(data.GetPoints().GetData().GetDataType() == 10, "tckgen .tck: float32 points stay float32")
fiber_id = vtk_to_numpy(data.GetCellData().GetArray("FiberId"))
check(np.array_equal(fiber_id, np.arange(300)), "FiberId is the streamline's index")
fd = data.GetFieldData()
check(fd.GetArray("count").GetValue(0) == 300 and fd.GetArray("step_size").GetValue(0) == 0.5,
      "header as field data: count 300 and step_size 0.5 as numbers")
check(fd.GetAbstractArray("method").GetValue(0) == "TensorDet"
      and fd.GetAbstractArray("roi").GetNumberOfValues() == 2
      and fd.GetAbstractArray("TractogramFormat").GetValue(0) == "tck",
      "header as field data: method as text, the repeated key roi with both values")

tt.run("tckconvert", "-quiet", "-force", tckgen, path("tckgen.vtk"))
ascii_points = tt.points(tt.read_vtk(path("tckgen.vtk")))
relative = np.max(np.abs(ascii_points - tt.points(data)) / np.maximum(np.abs(ascii_points), 1))
check(ascii_points.shape == ref_points.shape and relative < 1e-5,
      "tckconvert's ASCII .vtk of the same file: ours to its 6 significant digits (relative "
      "%.1e; it prints -72.534 for -72.534053)" % relative)

# 2. What we write, MRtrix3 and nibabel read back to the bit.
ours = path("ours.tck")
log = tt.write(data, ours)
check("ERROR" not in log, "written as .tck without errors")
check(body(ours) == body(tckgen), "our .tck body is byte for byte tckgen's (points, NaN and "
      "Inf separators)")
check(tt.run("tckinfo", "-count", ours).count("300") >= 1, "tckinfo counts 300 streamlines")
info = tt.run("tckinfo", ours)
check("step_size" in info and "TensorDet" in info, "tckinfo: the header keys are kept")
tt.run("tckedit", "-quiet", "-force", ours, path("edited.tck"))
edited_points, edited_offsets = nib_points(path("edited.tck"))
check(tt.same_bits(edited_points, ref_points) and np.array_equal(edited_offsets, ref_offsets),
      "tckedit's copy of our file (MRtrix3 read it, wrote it) has the same bits")
back, _ = tt.read(ours)
check(tt.same_bits(tt.points(back), ref_points), "our own round trip: same bits")

# 3. nibabel's .tck: random float32 (negative zero, subnormal, large) read to the bit.
rng = np.random.default_rng(16)
streamlines = [(rng.standard_normal((n, 3)) * 80).astype(np.float32) for n in (1, 7, 40, 3)]
streamlines[1][2] = [-0.0, 1e-42, 3.0e7]
nib.streamlines.save(nib.streamlines.Tractogram(streamlines, affine_to_rasmm=np.eye(4)),
                     path("nibabel.tck"))
data, log = tt.read(path("nibabel.tck"))
check("ERROR" not in log and tt.same_bits(tt.points(data), np.concatenate(streamlines)),
      "nibabel's .tck: our points are its float32 bits (-0, subnormal included)")
check(np.array_equal(tt.offsets(data), [0, 1, 8, 48, 51]), "nibabel's .tck: the offsets")

# 4. tckconvert from a binary VTK file to .tck, and ours read to the bit.
tt.write_vtk_binary(tt.polydata(streamlines), path("in.vtk"))
tt.run("tckconvert", "-quiet", "-force", path("in.vtk"), path("tckconvert.tck"))
data, log = tt.read(path("tckconvert.tck"))
check(tt.same_bits(tt.points(data), nib_points(path("tckconvert.tck"))[0])
      and np.array_equal(tt.points(data), np.concatenate(streamlines)),
      "tckconvert .vtk -> .tck: our points are the .tck's bits (nibabel's read) and the VTK "
      "file's values (tckconvert itself writes the -0 as +0)")

# 5. Zero-vertex streamlines (legal since MRtrix3 PR 2159) are kept as empty cells.
triplets = [[1, 2, 3], [np.nan] * 3, [np.nan] * 3, [4, 5, 6], [7, 8, 9], [np.nan] * 3,
            [np.nan] * 3, [np.inf] * 3]
head = "mrtrix tracks\ncount: 4\ndatatype: Float32LE\nfile: . 64\nEND\n"
for name, order in (("zero.tck", "<f4"), ("zero_be.tck", ">f4")):
    text = head.replace("Float32LE", "Float32LE" if order == "<f4" else "Float32BE")
    with open(path(name), "wb") as f:
        f.write(text.encode().ljust(64, b"\0") + np.asarray(triplets, order).tobytes())
    data, log = tt.read(path(name))
    check("ERROR" not in log and np.array_equal(tt.offsets(data), [0, 1, 1, 3, 3]),
          "%s: 4 streamlines, two of them without vertices" % name)
check(tt.run("tckinfo", "-count", path("zero_be.tck")).split()[-1] == "4",
      "tckinfo reads the big-endian file too (4 streamlines)")
tt.write(data, path("zero_back.tck"))
check(tt.run("tckinfo", "-count", path("zero_back.tck")).split()[-1] == "4"
      and body(path("zero_back.tck")) == body(path("zero.tck")),
      "written back: MRtrix3 counts 4 and the body is the little-endian file's, byte for byte")

# 6. DIPY 1.6 save_tractogram (.tck, RASMM) of the streamlines above.
from dipy.io.stateful_tractogram import Space, StatefulTractogram
from dipy.io.streamline import save_tractogram
reference = nib.Nifti1Image(np.zeros((20, 30, 40), np.float32),
                            np.array([[2, 0, 0, -20], [0, 2, 0, -30], [0, 0, 2, -40], [0, 0, 0, 1.]]))
sft = StatefulTractogram(streamlines, reference, Space.RASMM)
save_tractogram(sft, path("dipy.tck"), bbox_valid_check=False)
data, log = tt.read(path("dipy.tck"))
check("ERROR" not in log and tt.same_bits(tt.points(data), np.concatenate(streamlines)),
      "DIPY's save_tractogram .tck: our points are its float32 bits")

# 7. .tsf: tcksample's values of FA along tckgen's streamlines, as a point array; written back
# with WritePointArraysAsTsf, MRtrix3's tsfvalidate accepts ours against our .tck.
tt.run("dwi2tensor", "-quiet", "-force", "-mask", MASK, DWI, path("dt.mif"))
tt.run("tensor2metric", "-quiet", "-force", "-fa", path("fa.mif"), path("dt.mif"))
tt.run("tcksample", "-quiet", "-force", tckgen, path("fa.mif"), path("fa.tsf"))
data, log = tt.read(tckgen, ScalarFileName=path("fa.tsf"))
check("ERROR" not in log, ".tck with its .tsf: no errors")
fa = vtk_to_numpy(data.GetPointData().GetArray("fa"))
values = np.frombuffer(body(path("fa.tsf")), "<f4")
if np.isinf(values).any():  # tcksample writes none: the file ends after the last NaN
    values = values[:np.argmax(np.isinf(values))]
expected = values[~np.isnan(values)]
check(tt.same_bits(fa, expected) and len(fa) == len(ref_points),
      "the .tsf's %d values become the point array 'fa', bit for bit" % len(fa))
log = tt.write(data, path("withfa.tck"), WritePointArraysAsTsf=1)
check(os.path.exists(path("withfa_fa.tsf")), "WritePointArraysAsTsf writes withfa_fa.tsf")
tt.run("tsfvalidate", path("withfa_fa.tsf"), path("withfa.tck"))
check(body(path("withfa_fa.tsf")) == body(path("fa.tsf")),
      "tsfvalidate accepts our .tsf, whose values are tcksample's, byte for byte")
data, log = tt.read(path("nibabel.tck"), ScalarFileName=path("fa.tsf"))
check("ERROR" in log and "a .tsf of another .tck?" in log and data.GetNumberOfPoints() == 0,
      "a .tsf of other streamlines: one clear error, empty output")
dtitest.finish()
