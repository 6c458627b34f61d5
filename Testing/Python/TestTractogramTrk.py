""".trk through DTI Tractogram Reader and Writer against nibabel 5.0 and DIPY 1.6, run for real.

Coordinates: a .trk stores voxmm (voxel index x voxel size from the voxel corner, axes in
voxel_order); RAS mm = vox_to_ras . reorient(voxel_order) . shift(-0.5) . diag(1/vs) . voxmm
(nibabel's get_affine_trackvis_to_rasmm). We compose and apply that 4x4 in double and round
once to float32; nibabel rounds the 4x4 to float32 and applies it in float32. Where every
entry of the 4x4 is a float32 number and each coordinate takes one product (axis-aligned
grids, power-of-two or unit voxels) both are one rounding of the same exact value: compared
bit for bit. Oblique grids: nibabel's float32 matrix and sums cost it a few ulps; ours is held
to 1 ulp of the double evaluation, and the distance to nibabel is reported and bounded."""
import os

import nibabel as nib
import numpy as np
from nibabel.orientations import aff2axcodes, axcodes2ornt, inv_ornt_aff, ornt_transform
from nibabel.streamlines.trk import header_2_dtype
from vtkmodules.util.numpy_support import vtk_to_numpy

import dtitest
import tractogramtest as tt
from dtitest import check

work = tt.temp_dir("TractogramTrk")
rng = np.random.default_rng(1016)


def path(name):
    return os.path.join(work, name)


def header(dims, sizes, affine, order):
    return {nib.streamlines.Field.DIMENSIONS: np.array(dims, np.int16),
            nib.streamlines.Field.VOXEL_SIZES: np.array(sizes, np.float32),
            nib.streamlines.Field.VOXEL_TO_RASMM: np.array(affine, np.float32),
            nib.streamlines.Field.VOXEL_ORDER: order}


def save_nibabel(name, streamlines, hdr, lengths):
    """nibabel writes the RAS streamlines into the .trk of `hdr` (its voxmm arithmetic)."""
    n = sum(lengths)
    tractogram = nib.streamlines.Tractogram(
        streamlines, affine_to_rasmm=np.eye(4),
        data_per_point={"fa": [rng.random((k, 1), np.float32) for k in lengths],
                        "rgb": [rng.random((k, 3), np.float32) for k in lengths]},
        data_per_streamline={"len": rng.random((len(lengths), 1), np.float32),
                             "ab": rng.random((len(lengths), 2), np.float32)})
    nib.streamlines.save(tractogram, path(name), header=hdr)
    return nib.streamlines.load(path(name))


def affine64(hdr):
    """nibabel's voxmm -> RAS composition in double, without its float32 cast."""
    v2r = np.asarray(hdr["voxel_to_rasmm"], np.float64)
    scale = np.diag(list(1.0 / np.asarray(hdr["voxel_sizes"], np.float64)) + [1.0])
    shift = np.eye(4)
    shift[:3, 3] = -0.5
    order = hdr["voxel_order"]
    order = order.decode() if isinstance(order, bytes) else order
    ornt = ornt_transform(axcodes2ornt(order.upper()), axcodes2ornt(aff2axcodes(v2r)))
    return v2r @ inv_ornt_aff(ornt, hdr["dimensions"]) @ shift @ scale


def double_reference(hdr, voxmm):
    """RAS in double from the file's voxmm, rounded once to float32."""
    a = affine64(hdr)
    p = voxmm.astype(np.float64)
    return np.stack([a[r, 0] * p[:, 0] + a[r, 1] * p[:, 1] + a[r, 2] * p[:, 2] + a[r, 3]
                     for r in range(3)], axis=1).astype(np.float32)


def float32_bound(hdr, voxmm):
    """What nibabel's float32 evaluation may be off by, per coordinate: its 4x4 rounded to
    float32 (half an ulp an entry) and three float32 sums, 4 eps32 x (sum |a_j p_j| + |t|)."""
    a = np.abs(affine64(hdr))
    p = np.abs(voxmm.astype(np.float64))
    terms = np.stack([a[r, 0] * p[:, 0] + a[r, 1] * p[:, 1] + a[r, 2] * p[:, 2] + a[r, 3]
                      for r in range(3)], axis=1)
    return 4 * np.finfo(np.float32).eps * terms


def off_by(ours, theirs, bound):
    """The largest |ours - theirs| as a fraction of `bound` (<= 1: within it)."""
    return float(np.max(np.abs(ours.astype(np.float64) - theirs) / bound))


def voxmm_of(file_name, n_scalars):
    """The raw voxmm points of a little-endian .trk, parsed here with numpy (independently)."""
    raw = open(file_name, "rb").read()
    words, out, at = np.frombuffer(raw, "<f4", offset=1000), [], 0
    ints = np.frombuffer(raw, "<i4", offset=1000)
    n_props = int(np.frombuffer(raw[238:240], "<i2")[0])
    while at < len(words):
        n = int(ints[at])
        block = words[at + 1: at + 1 + n * (3 + n_scalars)].reshape(n, 3 + n_scalars)
        out.append(block[:, :3])
        at += 1 + n * (3 + n_scalars) + n_props
    return np.concatenate(out)


lengths = [5, 1, 30, 12]
# RAS mm streamlines inside a 20x30x40 grid of 2 mm voxels at (-20, -30, -40).
streamlines = [(rng.random((k, 3)) * [36, 56, 76] + [-19, -29, -39]).astype(np.float32)
               for k in lengths]
aligned = [[2, 0, 0, -20], [0, 2, 0, -30], [0, 0, 2, -40], [0, 0, 0, 1]]
c, s = np.cos(0.5), np.sin(0.5)
oblique = [[1.25 * c, -2.5 * s, 0, -12.3], [1.25 * s, 2.5 * c, 0, 7.1], [0, 0, 1.5, -33.3],
           [0, 0, 0, 1]]
cases = [("ras.trk", header((20, 30, 40), (2, 2, 2), aligned, "RAS"), True),
         ("lps.trk", header((20, 30, 40), (2, 2, 2), aligned, "LPS"), True),
         ("las_oblique.trk", header((20, 30, 40), (1.25, 2.5, 1.5), oblique, "LAS"), False)]
for name, hdr, exact in cases:
    theirs = save_nibabel(name, streamlines, hdr, lengths)
    expected = theirs.streamlines.get_data()
    data, log = tt.read(path(name))
    ours = tt.points(data)
    check("ERROR" not in log and np.array_equal(tt.offsets(data), np.cumsum([0] + lengths)),
          "%s (nibabel): read, %d streamlines" % (name, len(lengths)))
    reference = double_reference(theirs.header, voxmm_of(path(name), 4))
    check(tt.ulps(ours, reference) <= 1, "%s: ours within 1 ulp of the double evaluation "
          "(%.1f%% bit-equal)" % (name, 100 * np.mean(ours == reference)))
    if exact:
        check(tt.same_bits(ours, expected), "%s: our RAS points are nibabel's, bit for bit" % name)
    else:
        f = off_by(ours, expected, float32_bound(theirs.header, voxmm_of(path(name), 4)))
        check(f <= 1, "%s: oblique: ours and nibabel's float32 evaluation differ by %.2f of "
              "its rounding bound 4 eps32 (sum |a_j p_j| + |t|) (max %.2g mm, %d ulp)"
              % (name, f, np.abs(ours - expected).max(), tt.ulps(ours, expected)))
    fa = vtk_to_numpy(data.GetPointData().GetArray("fa"))
    rgb = vtk_to_numpy(data.GetPointData().GetArray("rgb"))
    ab = vtk_to_numpy(data.GetCellData().GetArray("ab"))
    check(tt.same_bits(fa, theirs.tractogram.data_per_point["fa"].get_data().ravel())
          and tt.same_bits(rgb, theirs.tractogram.data_per_point["rgb"].get_data())
          and tt.same_bits(ab, theirs.tractogram.data_per_streamline["ab"]),
          "%s: scalars fa, rgb (3 wide) and property ab (2 wide) are nibabel's" % name)
    fd = data.GetFieldData()
    check(fd.GetAbstractArray("ReferenceVoxelOrder").GetValue(0) == hdr["voxel_order"]
          and tuple(vtk_to_numpy(fd.GetArray("ReferenceDimensions"))[0]) == (20, 30, 40),
          "%s: the reference grid in field data" % name)

    # What we write, nibabel reads back: the same header and (aligned) the same bits.
    log = tt.write(data, path("ours_" + name))
    again = nib.streamlines.load(path("ours_" + name))
    check("ERROR" not in log and again.header["voxel_order"] == hdr["voxel_order"].encode()
          and np.array_equal(again.header["voxel_to_rasmm"], theirs.header["voxel_to_rasmm"])
          and np.array_equal(again.header["dimensions"], theirs.header["dimensions"]),
          "%s: written back with the read file's grid (field data)" % name)
    if exact:
        check(tt.same_bits(again.streamlines.get_data(), expected)
              and open(path("ours_" + name), "rb").read()[1000:]
              == open(path(name), "rb").read()[1000:],
              "%s: nibabel reads our .trk to the bit; its body is nibabel's, byte for byte"
              % name)
    else:
        # Our write rounds voxmm once, nibabel's read adds its own float32 rounding.
        bound = 2 * float32_bound(theirs.header, voxmm_of(path(name), 4))
        f = off_by(again.streamlines.get_data(), expected, bound)
        check(f <= 1, "%s: nibabel reads ours back within %.2f of twice that bound" % (name, f))
    check(tt.same_bits(again.tractogram.data_per_point["rgb"].get_data(), rgb)
          and tt.same_bits(again.tractogram.data_per_streamline["ab"], ab),
          "%s: scalars and properties written back to the bit" % name)

# Big-endian: the nibabel LPS file with every field and word swapped.
raw = open(path("lps.trk"), "rb").read()
hdr = np.frombuffer(raw[:1000], header_2_dtype).astype(header_2_dtype.newbyteorder(">"))
body = np.frombuffer(raw[1000:], "<u4").astype(">u4")
open(path("lps_be.trk"), "wb").write(hdr.tobytes() + body.tobytes())
data, log = tt.read(path("lps_be.trk"))
theirs = nib.streamlines.load(path("lps_be.trk"))
check(theirs.header["endianness"] == ">" and "ERROR" not in log
      and tt.same_bits(tt.points(data), theirs.streamlines.get_data())
      and data.GetFieldData().GetAbstractArray("endianness").GetValue(0) == "big",
      "big-endian .trk: nibabel says '>', our points are its bits")

# DIPY 1.6 save_tractogram into the oblique grid (it writes through nibabel).
from dipy.io.stateful_tractogram import Space, StatefulTractogram
from dipy.io.streamline import load_tractogram, save_tractogram
reference = nib.Nifti1Image(np.zeros((20, 30, 40), np.float32), np.array(oblique))
save_tractogram(StatefulTractogram(streamlines, reference, Space.RASMM), path("dipy.trk"),
                bbox_valid_check=False)
dipy_points = load_tractogram(path("dipy.trk"), "same", bbox_valid_check=False).streamlines
data, log = tt.read(path("dipy.trk"))
dipy_header = nib.streamlines.load(path("dipy.trk")).header
f = off_by(tt.points(data), dipy_points.get_data(),
           float32_bound(dipy_header, voxmm_of(path("dipy.trk"), 0)))
check("ERROR" not in log and f <= 1, "DIPY's .trk (voxel order %s): ours and DIPY's own load "
      "differ by %.2f of the float32 bound" % (dipy_header["voxel_order"].decode(), f))

# A .tck's fibers written as .trk with the grid from their bounds (1 mm, RAS, corner at the
# floor of the lowest point): voxmm = p - corner, exact where p >= corner >= 0; otherwise the
# subtraction rounds once (half an ulp of |p - corner|).
for label, offset in (("positive coordinates", [5, 10, 20]), ("mixed signs", [-40, -60, -30])):
    pts = [(rng.random((k, 3)) * 80 + offset).astype(np.float32) for k in lengths]
    nib.streamlines.save(nib.streamlines.Tractogram(pts, affine_to_rasmm=np.eye(4)),
                         path("bounds.tck"))
    data, _ = tt.read(path("bounds.tck"))
    log = tt.write(data, path("bounds.trk"))
    again = nib.streamlines.load(path("bounds.trk"))
    flat = np.concatenate(pts)
    corner = np.floor(flat.min(axis=0))
    check("ERROR" not in log and again.header["voxel_order"] == b"RAS"
          and np.array_equal(again.header["voxel_to_rasmm"][:3, 3], corner + 0.5)
          and np.all(again.header["dimensions"] >= np.ceil(flat.max(axis=0) - corner)),
          "%s: the grid covers the fibers at 1 mm, corner at the floor of the lowest point"
          % label)
    back = again.streamlines.get_data()
    if offset[0] > 0:
        check(tt.same_bits(back, flat), "%s: nibabel reads the .trk back to the bit" % label)
    else:
        bound = np.spacing(np.abs(flat - corner).astype(np.float32)) / 2 + np.spacing(np.abs(flat)) / 2
        check(np.all(np.abs(back - flat) <= bound), "%s: within half an ulp of |p - corner| "
              "(max %.2g mm)" % (label, np.abs(back - flat).max()))
dtitest.finish()
