#!/usr/bin/python3
"""Regenerates the seeds of FuzzTck and FuzzTrk (Testing/Fuzz/corpus/tck, .../trk): small
files as nibabel and MRtrix3 lay them out, both byte orders, zero-vertex streamlines, a .tck with
its .tsf (joined by "\\0TSF\\0", see FuzzTck.cxx), .trk with scalars and properties, LPS and
version 1 headers."""
import os

import nibabel as nib
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
rng = np.random.default_rng(3)


def out(kind, name, data):
    folder = os.path.join(here, "corpus", kind)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def tck(triplets, order="<f4", magic="mrtrix tracks", keys="count: 3\n"):
    text = "%s\n%sdatatype: Float32%s\nfile: . 80\nEND\n" % (
        magic, keys, "LE" if order == "<f4" else "BE")
    return text.encode().ljust(80, b"\0") + np.asarray(triplets, order).tobytes()


nan, inf = [np.nan] * 3, [np.inf] * 3
body = [[1, 2, 3], [4, 5, 6], nan, nan, [7.5, -8, 9], nan, inf]
out("tck", "seed-le.tck", tck(body))
out("tck", "seed-be.tck", tck(body, ">f4"))
out("tck", "seed-repeated-keys.tck", tck(body, keys="roi: a\nroi: b\nstep_size: 0.5\n"))
tsf = "mrtrix track scalars\ndatatype: Float32LE\nfile: . 64\nEND\n".encode().ljust(64, b"\0")
tsf += np.asarray([0.5, 0.25, np.nan, np.nan, 1, np.nan], "<f4").tobytes()
out("tck", "seed-with-tsf", tck(body) + b"\0TSF\0" + tsf)

lines = [rng.random((n, 3), np.float32) * 20 for n in (3, 1, 4)]
hdr = {nib.streamlines.Field.DIMENSIONS: np.array((10, 12, 14), np.int16),
       nib.streamlines.Field.VOXEL_SIZES: np.array((2, 2, 2), np.float32),
       nib.streamlines.Field.VOXEL_TO_RASMM: np.array(
           [[2, 0, 0, -10], [0, 2, 0, -12], [0, 0, 2, -14], [0, 0, 0, 1]], np.float32)}
tmp = os.path.join(here, "corpus", "trk", "tmp.trk")
for order in ("RAS", "LPS"):
    hdr[nib.streamlines.Field.VOXEL_ORDER] = order
    t = nib.streamlines.Tractogram(
        lines, affine_to_rasmm=np.eye(4),
        data_per_point={"fa": [rng.random((len(s), 1), np.float32) for s in lines],
                        "rgb": [rng.random((len(s), 3), np.float32) for s in lines]},
        data_per_streamline={"len": rng.random((3, 2), np.float32)})
    out("trk", "tmp.trk", b"")
    nib.streamlines.save(t, tmp, header=hdr)
    data = open(tmp, "rb").read()
    out("trk", "seed-%s.trk" % order.lower(), data)
    if order == "LPS":
        from nibabel.streamlines.trk import header_2_dtype
        h = np.frombuffer(data[:1000], header_2_dtype).astype(header_2_dtype.newbyteorder(">"))
        b = np.frombuffer(data[1000:], "<u4").astype(">u4")
        out("trk", "seed-lps-big-endian.trk", h.tobytes() + b.tobytes())
        v1 = bytearray(data)
        v1[992:996] = np.int32(1).tobytes()
        v1[948:952] = b"\0\0\0\0"
        out("trk", "seed-version1-no-order.trk", bytes(v1))
os.remove(tmp)
