#!/usr/bin/python3
"""Regenerates Testing/Fuzz/corpus/trx: small .trx zips (Python zipfile + numpy, independent of
the plugin) covering what FuzzTrx.cxx should start from: float16/32/64 positions, uint32/uint64
offsets with N and N + 1 entries, dpv/dps with components, groups, dpg, a deflated zip, a zip
whose entries sit under one folder, and ZIP64 local headers."""
import json
import os
import zipfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "corpus", "trx")
os.makedirs(out, exist_ok=True)
for old in os.listdir(out):
    os.remove(os.path.join(out, old))

lengths = [3, 0, 2, 1]
nv = sum(lengths)
rng = np.random.default_rng(16)
base = rng.normal(scale=20.0, size=(nv, 3))


def header(n, v):
    return json.dumps({"VOXEL_TO_RASMM": [[2, 0, 0, -90], [0, 2, 0, -126], [0, 0, 2, -72],
                                          [0, 0, 0, 1]],
                       "DIMENSIONS": [91, 109, 91], "NB_VERTICES": v, "NB_STREAMLINES": n})


def seed(name, positions="float32", offsets="uint32", end=True, extra=True,
         compression=zipfile.ZIP_STORED, prefix="", zip64=False):
    starts = np.concatenate([[0], np.cumsum(lengths)])
    off = starts if end else starts[:-1]
    entries = {"header.json": header(len(lengths), nv).encode(),
               "positions.3." + positions: base.astype(positions).tobytes(),
               "offsets." + offsets: off.astype(offsets).tobytes()}
    if extra:
        entries["dpv/fa.float32"] = rng.random(nv).astype("float32").tobytes()
        entries["dpv/color.3.uint8"] = rng.integers(0, 255, (nv, 3)).astype("uint8").tobytes()
        entries["dps/algo.int16"] = np.arange(len(lengths), dtype="int16").tobytes()
        entries["dps/w.2.float64"] = rng.random((len(lengths), 2)).tobytes()
        entries["dps/keep.bit"] = np.array([1, 0, 1, 1], dtype="uint8").tobytes()
        entries["groups/CST.uint32"] = np.array([0, 3], dtype="uint32").tobytes()
        entries["dpg/CST/mean.float32"] = np.array([0.5], dtype="float32").tobytes()
    with zipfile.ZipFile(os.path.join(out, name), "w", compression=compression) as z:
        for key, data in entries.items():
            info = zipfile.ZipInfo(prefix + key)
            info.compress_type = compression  # open() takes the ZipInfo's, not the archive's
            with z.open(info, "w", force_zip64=zip64) as f:
                f.write(data)


seed("seed-f32-u32.trx")
seed("seed-f16-u64-n.trx", positions="float16", offsets="uint64", end=False)
seed("seed-f64-u32-n.trx", positions="float64", end=False)
seed("seed-minimal.trx", extra=False)
seed("seed-deflated.trx", compression=zipfile.ZIP_DEFLATED)
seed("seed-folder.trx", prefix="tract/")
seed("seed-zip64.trx", zip64=True)
