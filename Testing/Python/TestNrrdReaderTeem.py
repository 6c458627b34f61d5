"""The DTI NRRD reader against Teem's own numbers, voxel by voxel, on files written at test time
by teem-tend (a helix with rotated space directions and a rotated measurement frame) and
teem-unu (every encoding, both endians, attached and detached data, a LIST and a pattern of
data files, every sample type, the same volume described in LPS and in RAS)."""
import os

import numpy as np

import dtitest
import nrrdtest
from dtitest import check, check_close
from nrrdtest import unu

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("NrrdReaderTeem")


def path(name):
    return os.path.join(work, name)


# A helix whose image axes are rotated (-ip) and whose measurement frame is rotated (-mp):
# sizes differ per axis to expose axis-order mistakes.
nrrdtest.run(nrrdtest.tool("teem-tend"), "helix", "-s", 9, 10, 11, "-ip", 0.2, -0.3, 0.25,
             "-mp", -0.3, 0.1, 0.4, "-o", path("helix.nrrd"))
fields = nrrdtest.header_fields(path("helix.nrrd"))
print("tend helix header:", fields)
directions = [d for d in nrrdtest.vectors(fields["space directions"]) if d is not None]
origin = nrrdtest.vectors(fields["space origin"])[0]
M = np.stack(nrrdtest.vectors(fields["measurement frame"]), axis=1)
check(not np.allclose(M, np.eye(3)) and not np.allclose(np.abs(np.stack(directions)),
      np.diag(np.abs(np.stack(directions)).diagonal())),
      "tend helix wrote a rotated frame and rotated space directions")

teem = nrrdtest.teem_values(path("helix.nrrd")).reshape(-1, 7)
nx, ny, nz = 9, 10, 11
k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
ijk = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(float)
expected_points = origin + ijk @ np.stack(directions)  # row n: sum of i_a * direction_a
expected_tensors = M @ nrrdtest.tensors_from_nrrd6(teem[:, 1:]) @ M.T

base, errors = nrrdtest.read(path("helix.nrrd"))
check("ERROR" not in errors, "tend helix file loads")
check_close("voxel positions = origin + sum i_a d_a (rotated directions)",
            nrrdtest.world_points(base), expected_points, 1e-9)
base_tensors = nrrdtest.array(base, "Tensors").reshape(-1, 3, 3)
check_close("tensors = M D M^T of Teem's numbers", base_tensors, expected_tensors, 1e-6)
check_close("Mask = Teem's confidence", nrrdtest.array(base, "Mask"), teem[:, 0], 0)
d = base.GetDirectionMatrix()
D = np.array([[d.GetElement(r, c) for c in range(3)] for r in range(3)])
check_close("the direction matrix is the rotation of the image axes", D.T @ D, np.eye(3), 1e-12)

# World tensors do not depend on the frame they were measured in: the same helix written with
# an identity measurement frame (same image axes, so the same sample positions) gives the same
# tensors.
nrrdtest.run(nrrdtest.tool("teem-tend"), "helix", "-s", 9, 10, 11, "-ip", 0.2, -0.3, 0.25,
             "-o", path("helix-frame0.nrrd"))
plain, _ = nrrdtest.read(path("helix-frame0.nrrd"))
check_close("same image axes, identity frame: same world tensors",
            nrrdtest.array(plain, "Tensors").reshape(-1, 3, 3), base_tensors, 2e-6)

# Encodings x endians x attached / detached: all must give the numbers of the raw file. Text
# has no endian (and teem-unu 1.12 "save -e ascii -en big" writes byte-swapped numbers).
for encoding in ("raw", "gzip", "bzip2", "ascii", "hex"):
    for endian in ("little",) if encoding == "ascii" else ("little", "big"):
        for suffix in ("nrrd", "nhdr"):
            name = path("helix-%s-%s.%s" % (encoding, endian, suffix))
            unu("save", "-i", path("helix.nrrd"), "-f", "nrrd", "-e", encoding, "-en", endian,
                "-o", name)
            image, errors = nrrdtest.read(name)
            check("ERROR" not in errors and image.GetNumberOfPoints() == nx * ny * nz,
                  "%s %s %s loads" % (encoding, endian, suffix))
            check_close("%s %s %s: tensors" % (encoding, endian, suffix),
                        nrrdtest.array(image, "Tensors"), nrrdtest.array(base, "Tensors"),
                        1e-6 if encoding == "ascii" else 0)

# Detached data split into one file per z slice ("data file: LIST").
unu("save", "-i", path("helix.nrrd"), "-f", "nrrd", "-e", "raw", "-o", path("helix-raw.nhdr"))
slices = []
for z in range(nz):
    slices.append(path("slice%02d.raw" % z))
    unu("slice", "-i", path("helix.nrrd"), "-a", 3, "-p", z, "-o", path("s.nrrd"))
    unu("save", "-i", path("s.nrrd"), "-f", "nrrd", "-e", "raw", "-o",
        path("slice%02d.nhdr" % z))  # the raw bytes of the slice go to sliceNN.raw
header = open(path("helix-raw.nhdr")).read().split("data file:")[0]
with open(path("helix-list.nhdr"), "w") as f:
    f.write(header + "data file: LIST 3\n" + "\n".join(os.path.basename(s) for s in slices) + "\n")
image, errors = nrrdtest.read(path("helix-list.nhdr"))
check("ERROR" not in errors, "data file: LIST loads")
check_close("data file: LIST gives the same tensors", nrrdtest.array(image, "Tensors"),
            nrrdtest.array(base, "Tensors"), 0)
# The same files named by a pattern ("data file: <format> <min> <max> <step> <subdim>").
with open(path("helix-pattern.nhdr"), "w") as f:
    f.write(header + "data file: slice%%02d.raw 0 %d 1 3\n" % (nz - 1))
image, errors = nrrdtest.read(path("helix-pattern.nhdr"))
check("ERROR" not in errors, "data file: slice%02d.raw 0 10 1 3 loads")
check_close("a data file pattern gives the same tensors", nrrdtest.array(image, "Tensors"),
            nrrdtest.array(base, "Tensors"), 0)

# The same volume described in LPS: negated x and y for positions, directions, origin and the
# frame; the RAS output must not change, the file-space output is S times it.
S = np.diag([-1.0, -1.0, 1.0])
fmt = lambda v: "(%s)" % ",".join("%.17g" % x for x in v)
unu("make", "-h", "-i", "helix-raw.raw", "-t", "float", "-s", 7, nx, ny, nz, "-e", "raw",
    "-en", "little", "-k", "3D-masked-symmetric-matrix", "space", "space", "space",
    "-cn", "none", "cell", "cell", "cell", "-spc", "LPS", "-orig", fmt(S @ origin),
    "-dirs", "none " + " ".join(fmt(S @ d) for d in directions),
    "-mf", " ".join(fmt(S @ M[:, c]) for c in range(3)), "-o", path("helix-lps.nhdr"))
lps, errors = nrrdtest.read(path("helix-lps.nhdr"))
check("ERROR" not in errors, "the LPS description loads")
check(nrrdtest.field(lps, "FileSpace") == ["left-posterior-superior"] and
      nrrdtest.field(lps, "OutputSpace") == ["right-anterior-superior"], "LPS file, RAS output")
check_close("LPS file: same RAS positions", nrrdtest.world_points(lps), expected_points, 1e-9)
check_close("LPS file: same RAS tensors", nrrdtest.array(lps, "Tensors").reshape(-1, 3, 3),
            base_tensors, 1e-6)
kept, _ = nrrdtest.read(path("helix-lps.nhdr"), OutputSpace="File Space")
check(nrrdtest.field(kept, "OutputSpace") == ["left-posterior-superior"], "File Space: LPS output")
check_close("File Space: LPS positions", nrrdtest.world_points(kept), expected_points @ S, 1e-9)
check_close("File Space: LPS tensors S D S", nrrdtest.array(kept, "Tensors").reshape(-1, 3, 3),
            S @ base_tensors @ S, 1e-6)

# Every sample type and both endians on a scalar volume (the confidence channel x 100, with
# negative values for the signed types), compared with Teem's numbers exactly.
unu("slice", "-i", path("helix.nrrd"), "-a", 0, "-p", 0, "-o", path("conf.nrrd"))
unu("affine", 0, path("conf.nrrd"), 1, -20, 100, "-o", path("scaled.nrrd"))
vtk_types = {"signed char": "signed char", "uchar": "unsigned char", "short": "short",
             "ushort": "unsigned short", "int": "int", "uint": "unsigned int",
             "long long": "long long", "unsigned long long": "unsigned long long", "float": "float",
             "double": "double"}
for teem_type, vtk_type in vtk_types.items():
    for endian in ("little", "big"):
        name = path("scalar-%s-%s.nrrd" % (teem_type.replace(" ", "_"), endian))
        unu("convert", "-i", path("scaled.nrrd"), "-t", teem_type, "-clamp", "-o", path("c.nrrd"))
        unu("save", "-i", path("c.nrrd"), "-f", "nrrd", "-e", "raw", "-en", endian, "-o", name)
        image, errors = nrrdtest.read(name)
        scalars = image.GetPointData().GetScalars()
        check("ERROR" not in errors and scalars.GetDataTypeAsString() == vtk_type,
              "%s %s: loads as %s" % (teem_type, endian, vtk_type))
        check_close("%s %s: = Teem's numbers" % (teem_type, endian),
                    nrrdtest.array(image, "ImageScalars"),
                    nrrdtest.teem_values(name).ravel(), 0)
        check_close("%s %s: positions" % (teem_type, endian), nrrdtest.world_points(image),
                    expected_points, 1e-9)

# Tensors stored as double stay double.
unu("convert", "-i", path("helix.nrrd"), "-t", "double", "-o", path("helix-double.nrrd"))
image, _ = nrrdtest.read(path("helix-double.nrrd"))
check(image.GetPointData().GetTensors().GetDataTypeAsString() == "double",
      "double tensors stay double")
teem_double = nrrdtest.teem_values(path("helix-double.nrrd")).reshape(-1, 7)
check_close("double tensors = M D M^T of Teem's doubles",
            nrrdtest.array(image, "Tensors").reshape(-1, 3, 3),
            M @ nrrdtest.tensors_from_nrrd6(teem_double[:, 1:]) @ M.T, 1e-12)

dtitest.finish()
