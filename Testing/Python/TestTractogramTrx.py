"""DTI Tractogram Reader / Writer on .trx (tee-ar-ex) files, against an independent .trx
implementation written here with Python's zipfile, numpy and json (trx-python is not packaged
in Debian 12; this follows its trx_file_memmap.py layout: header.json, positions.3.<dtype>,
offsets.<dtype>, dpv/NAME[.N].<dtype>, dps/..., groups/NAME.uint32, little-endian, C order).

- Files written here (zip and directory forms; float16/32/64 positions; uint32/uint64 offsets
  with N and N + 1 entries; dpv/dps with components in several types; groups; a deflated zip;
  ZIP64 local headers) are read through DTITractogramReader and checked to the bit: points,
  polylines, FiberId, arrays (values and VTK types), group_NAME membership arrays.
- What the plugin writes (SaveData and the writer proxy with Offsets64) is read back here and
  checked as trx-python would load it: stored entries only, N + 1 offsets ending at
  NB_VERTICES, the four header keys, file names that split into NAME[.N].dtype, the sizes;
  and its values to the bit, including the reference (VOXEL_TO_RASMM, DIMENSIONS) carried from
  the file that was read.
- .tck written by nibabel -> DTITractogramReader -> .trx -> DTITractogramReader -> .tck,
  loaded by nibabel again: the same float32 bits. Coordinates need no reconciling: .tck and
  .trx both hold RAS mm, and nibabel's TckFile loads them as they are (affine identity).
- Bad files (truncated, NB_VERTICES disagreeing with positions, offsets past the end): one error
  naming the file, and an empty output.
"""
import json
import os
import zipfile

import numpy as np
import nibabel as nib
from vtkmodules.util.numpy_support import vtk_to_numpy

import dtitest

simple = dtitest.load_plugin()
out_dir = os.path.join(dtitest.args().output_dir, "TractogramTrx")
os.makedirs(out_dir, exist_ok=True)
rng = np.random.default_rng(2026)

AFFINE = [[-1.25, 0.0, 0.0, 90.5], [0.0, 1.25, 0.0, -126.0], [0.0, 0.0, 2.5, -72.25],
          [0.0, 0.0, 0.0, 1.0]]
DIMENSIONS = [145, 174, 58]


def make_tractogram(lengths):
    """Streamlines (lengths may be 0) and their arrays, in the types .trx allows."""
    nv, n = int(sum(lengths)), len(lengths)
    return {
        "lengths": np.asarray(lengths, dtype=np.int64),
        "positions": rng.normal(scale=30.0, size=(nv, 3)),
        "dpv": {"fa": rng.random(nv).astype("float32"),
                "color": rng.integers(0, 256, (nv, 3)).astype("uint8"),
                "curv": rng.normal(size=(nv, 2)).astype("float64"),
                "label": rng.integers(-2**40, 2**40, nv).astype("int64")},
        "dps": {"algo": rng.integers(-300, 300, n).astype("int16"),
                "weights": rng.random((n, 2)).astype("float32"),
                "count": rng.integers(0, 2**31, n).astype("uint32")},
        "groups": {"CST": np.array([0, 2], dtype="uint32"),
                   "AF": np.array([1, n - 1], dtype="uint32")},
    }


def trx_entries(t, positions="float32", offsets="uint32", with_end=True):
    """{name: bytes} of a .trx holding `t` (independent of the plugin)."""
    starts = np.concatenate([[0], np.cumsum(t["lengths"])])
    offs = starts if with_end else starts[:-1]
    entries = {
        "header.json": json.dumps({"DIMENSIONS": DIMENSIONS, "VOXEL_TO_RASMM": AFFINE,
                                   "NB_VERTICES": int(starts[-1]),
                                   "NB_STREAMLINES": len(t["lengths"])}).encode(),
        "positions.3." + positions:
            t["positions"].astype(np.dtype(positions).newbyteorder("<")).tobytes(),
        "offsets." + offsets: offs.astype("<u4" if offsets == "uint32" else "<u8").tobytes(),
    }
    for folder in ("dpv", "dps"):
        for name, values in t[folder].items():
            dim = values.shape[1] if values.ndim == 2 else 1
            suffix = ".%d" % dim if dim > 1 else ""
            entries["%s/%s%s.%s" % (folder, name, suffix, values.dtype.name)] = \
                values.astype(values.dtype.newbyteorder("<")).tobytes()
    for name, members in t["groups"].items():
        entries["groups/%s.uint32" % name] = members.astype("<u4").tobytes()
    entries["dpg/CST/mean_fa.float32"] = np.array([0.5], dtype="<f4").tobytes()
    return entries


def write_zip(path, entries, compression=zipfile.ZIP_STORED, zip64=False):
    with zipfile.ZipFile(path, "w") as z:
        for name, data in entries.items():
            info = zipfile.ZipInfo(name)
            info.compress_type = compression
            with z.open(info, "w", force_zip64=zip64) as f:
                f.write(data)


def write_dir(path, entries):
    for name, data in entries.items():
        os.makedirs(os.path.dirname(os.path.join(path, name)), exist_ok=True)
        with open(os.path.join(path, name), "wb") as f:
            f.write(data)


def read(path):
    reader = simple.DTITractogramReader(FileName=path)
    return reader, dtitest.fetch(reader)


def same_bits(name, actual, expected):
    actual, expected = np.ascontiguousarray(actual), np.ascontiguousarray(expected)
    dtitest.check(actual.dtype == expected.dtype and actual.shape == expected.shape and
                  actual.tobytes() == expected.tobytes(),
                  "%s: the same %s values, bit for bit (%s)" % (name, expected.dtype,
                                                                expected.shape))


def lines_of(fibers):
    """The polylines as (start, length) pairs, each a run of consecutive point ids."""
    lines = fibers.GetLines()
    offsets = vtk_to_numpy(lines.GetOffsetsArray())
    connectivity = vtk_to_numpy(lines.GetConnectivityArray())
    return offsets, connectivity


def check_read(label, fibers, t, positions_dtype):
    n, nv = len(t["lengths"]), int(sum(t["lengths"]))
    expected = t["positions"].astype(positions_dtype)
    if positions_dtype == "float16":
        expected = expected.astype("float32")  # widened exactly
    points = vtk_to_numpy(fibers.GetPoints().GetData())
    same_bits(label + " points", points, expected)
    offsets, connectivity = lines_of(fibers)
    dtitest.check(fibers.GetNumberOfLines() == n and
                  np.array_equal(np.diff(offsets), t["lengths"]) and
                  np.array_equal(connectivity, np.arange(nv)),
                  "%s: %d polylines of the file's lengths (zero-vertex ones kept)" % (label, n))
    same_bits(label + " FiberId",
              vtk_to_numpy(fibers.GetCellData().GetArray("FiberId")).astype(np.int64),
              np.arange(n, dtype=np.int64))
    for name, values in t["dpv"].items():
        same_bits("%s dpv %s" % (label, name),
                  vtk_to_numpy(fibers.GetPointData().GetArray(name)).reshape(values.shape), values)
    for name, values in t["dps"].items():
        same_bits("%s dps %s" % (label, name),
                  vtk_to_numpy(fibers.GetCellData().GetArray(name)).reshape(values.shape), values)
    for name, members in t["groups"].items():
        membership = vtk_to_numpy(fibers.GetCellData().GetArray("group_" + name))
        want = np.zeros(n, dtype=membership.dtype)
        want[members] = 1
        same_bits("%s group %s" % (label, name), membership, want)


# 1. Files written here, read through DTITractogramReader.
t = make_tractogram([5, 0, 3, 7, 1, 0, 12])
cases = [
    ("zip float32 uint32 N+1", "float32", "uint32", True, "zip", zipfile.ZIP_STORED, False),
    ("zip float16 uint64 N", "float16", "uint64", False, "zip", zipfile.ZIP_STORED, False),
    ("zip float64 uint32 N", "float64", "uint32", False, "zip", zipfile.ZIP_STORED, False),
    ("dir float32 uint64 N+1", "float32", "uint64", True, "dir", None, False),
    ("dir float16 uint32 N", "float16", "uint32", False, "dir", None, False),
    ("deflated zip float32 uint64 N+1", "float32", "uint64", True, "zip", zipfile.ZIP_DEFLATED,
     False),
    ("zip64 headers float64 uint64 N+1", "float64", "uint64", True, "zip", zipfile.ZIP_STORED,
     True),
]
for i, (label, pos, off, end, form, compression, zip64) in enumerate(cases):
    path = os.path.join(out_dir, "in%d.trx" % i)
    entries = trx_entries(t, pos, off, end)
    if form == "zip":
        write_zip(path, entries, compression, zip64)
    else:
        write_dir(path, entries)
    with dtitest.CapturedErrors() as log:
        reader, fibers = read(path)
    dtitest.check("ERROR" not in log.text, "%s: read without an error" % label)
    check_read(label, fibers, t, pos)
    if pos == "float64":
        dtitest.check(fibers.GetPoints().GetDataType() == 11, label + ": float64 points kept")
    simple.Delete(reader)

# 2. What the plugin writes, read back here as trx-python would.
source = os.path.join(out_dir, "in0.trx")
reader, fibers = read(source)


def load_independently(path, offsets_type):
    with zipfile.ZipFile(path) as z:
        infos = {i.filename: i for i in z.infolist()}
        dtitest.check(all(i.compress_type == zipfile.ZIP_STORED for i in infos.values()),
                      "%s: every entry stored (memory-mappable), %d entries" % (path, len(infos)))
        header = json.loads(z.read("header.json"))
        dtitest.check(set(header) == {"DIMENSIONS", "VOXEL_TO_RASMM", "NB_VERTICES",
                                      "NB_STREAMLINES"}, "header.json has the four keys")
        for name in infos:
            parts = os.path.basename(name).split(".")
            dtitest.check(len(parts) in (2, 3), "%s splits into NAME[.N].dtype" % name)
        nv, n = header["NB_VERTICES"], header["NB_STREAMLINES"]
        positions = np.frombuffer(z.read("positions.3.float32"), "<f4").reshape(nv, 3)
        offsets = np.frombuffer(z.read("offsets." + offsets_type),
                                "<u4" if offsets_type == "uint32" else "<u8")
        dtitest.check(len(offsets) == n + 1 and offsets[0] == 0 and offsets[-1] == nv and
                      np.all(np.diff(offsets.astype(np.int64)) >= 0),
                      "offsets.%s: N + 1 = %d entries from 0 to NB_VERTICES" % (offsets_type,
                                                                                 n + 1))
        arrays = {}
        for name, info in infos.items():
            folder = os.path.dirname(name)
            if folder in ("dpv", "dps", "groups"):
                parts = os.path.basename(name).split(".")
                dim = int(parts[1]) if len(parts) == 3 else 1
                values = np.frombuffer(z.read(name), np.dtype(parts[-1]).newbyteorder("<"))
                count = nv if folder == "dpv" else n
                if folder != "groups":
                    dtitest.check(values.size == count * dim, "%s: %d x %d values" % (name,
                                                                                      count, dim))
                arrays[(folder, parts[0])] = values.reshape(-1, dim) if dim > 1 else values
        return header, positions, offsets, arrays


for label, kwargs, offsets_type in [("SaveData", {}, "uint32"),
                                    ("writer Offsets64", {"Offsets64": 1}, "uint64")]:
    path = os.path.join(out_dir, "out-%s.trx" % offsets_type)
    with dtitest.CapturedErrors() as log:
        simple.SaveData(path, proxy=reader, **kwargs)
    dtitest.check("ERROR" not in log.text and os.path.exists(path), label + " wrote " + path)
    header, positions, offsets, arrays = load_independently(path, offsets_type)
    same_bits(label + " positions", positions, t["positions"].astype("<f4"))
    same_bits(label + " offsets", offsets.astype(np.int64),
              np.concatenate([[0], np.cumsum(t["lengths"])]).astype(np.int64))
    dtitest.check(header["VOXEL_TO_RASMM"] == AFFINE and header["DIMENSIONS"] == DIMENSIONS,
                  label + ": the reference grid of the file read, VOXEL_TO_RASMM and DIMENSIONS")
    for folder in ("dpv", "dps"):
        for name, values in t[folder].items():
            same_bits("%s %s/%s" % (label, folder, name), arrays[(folder, name)],
                      values.astype(values.dtype.newbyteorder("<")))
    dtitest.check(("dps", "FiberId") not in arrays and
                  not any(k[1].startswith("group_") for k in arrays),
                  label + ": FiberId and group_ arrays are not written as dps")
    for name, members in t["groups"].items():
        same_bits("%s groups/%s" % (label, name), arrays[("groups", name)], members)
simple.Delete(reader)

# 3. .tck (nibabel) -> .trx -> .tck (nibabel), bit for bit.
streamlines = [rng.normal(scale=40, size=(k, 3)).astype("float32") for k in (4, 9, 2, 30)]
tck_in = os.path.join(out_dir, "nib.tck")
nib.streamlines.save(nib.streamlines.Tractogram(streamlines, affine_to_rasmm=np.eye(4)), tck_in)
reader = simple.DTITractogramReader(FileName=tck_in)
trx_mid = os.path.join(out_dir, "from-tck.trx")
simple.SaveData(trx_mid, proxy=reader)
reader2 = simple.DTITractogramReader(FileName=trx_mid)
tck_out = os.path.join(out_dir, "back.tck")
simple.SaveData(tck_out, proxy=reader2)
back = nib.streamlines.load(tck_out).streamlines
dtitest.check(len(back) == len(streamlines), ".tck -> .trx -> .tck: %d streamlines" % len(back))
for k, (a, b) in enumerate(zip(back, streamlines)):
    same_bits(".tck -> .trx -> .tck streamline %d" % k, np.asarray(a, dtype="float32"), b)
_, positions, _, _ = load_independently(trx_mid, "uint32")
same_bits(".tck -> .trx positions", positions, np.concatenate(streamlines))
simple.Delete(reader2)
simple.Delete(reader)

# 4. Bad files: one error naming the file, an empty output.
good = trx_entries(t)
full = os.path.join(out_dir, "in0.trx")
data = open(full, "rb").read()
bad_cases = {"truncated.trx": (data[: len(data) // 2], "truncated"),
             "nb-vertices.trx": (None, "NB_VERTICES"),
             "offsets-past-end.trx": (None, "past the end")}
for name, (content, words) in bad_cases.items():
    path = os.path.join(out_dir, name)
    if content is not None:
        open(path, "wb").write(content)
    elif name == "nb-vertices.trx":
        entries = dict(good)
        header = json.loads(entries["header.json"])
        header["NB_VERTICES"] += 1
        entries["header.json"] = json.dumps(header).encode()
        write_zip(path, entries)
    else:
        entries = dict(good)
        offs = np.frombuffer(entries["offsets.uint32"], "<u4").copy()
        offs[3] = offs[-1] + 5
        entries["offsets.uint32"] = offs.tobytes()
        write_zip(path, entries)
    with dtitest.CapturedErrors() as log:
        reader, fibers = read(path)
    dtitest.check(log.text.count("ERROR") == 1 and path in log.text and words in log.text,
                  "%s: one error naming the file and saying '%s'" % (name, words))
    dtitest.check(fibers.GetNumberOfPoints() == 0 and fibers.GetNumberOfCells() == 0,
                  name + ": empty output")
    simple.Delete(reader)

dtitest.finish()
