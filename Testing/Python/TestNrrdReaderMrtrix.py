"""An oblique volume from MRtrix3 (MRtrix3/test_data's msmt mask, 2.5 mm voxels, rotated
transform): converted with mrconvert, described as NRRD by teem-unu from the converted file's
own NIfTI header, read by the DTI NRRD reader; every voxel must lie where `mrinfo -transform`
of the original .mif puts it, in RAS and from an LPS description of the same volume.
(Debian's MRtrix3 3.0.3 does not write NRRD itself, hence the NIfTI step.)"""
import os

import nibabel
import numpy as np

import dtitest
import nrrdtest
from dtitest import check, check_close
from nrrdtest import unu

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("NrrdReaderMrtrix")
mif = os.path.join(nrrdtest.DATA, "mrtrix", "mask-msmt-15x15x11.mif")
nii = os.path.join(work, "mask.nii")
nrrdtest.run(nrrdtest.tool("mrconvert"), "-quiet", "-force", "-datatype", "float32le", mif, nii)

# MRtrix's voxel -> scanner (RAS) transform: rotation (unit columns) and translation; voxel
# sizes separately.
transform = np.array(nrrdtest.run(nrrdtest.tool("mrinfo"), "-transform", mif).split(),
                     dtype=float).reshape(4, 4)
voxel = np.array(nrrdtest.run(nrrdtest.tool("mrinfo"), "-spacing", mif).split(), dtype=float)
sizes = [int(s) for s in nrrdtest.run(nrrdtest.tool("mrinfo"), "-size", mif).split()]
check(not np.allclose(transform[:3, :3], np.eye(3), atol=1e-3), "the MRtrix transform is oblique")
nx, ny, nz = sizes
k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
ijk = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(float)
mrtrix_points = transform[:3, 3] + (ijk * voxel) @ transform[:3, :3].T

# The NRRD header comes from the converted file (its sform, read by nibabel), not from mrinfo.
image = nibabel.load(nii)
sform = image.header.get_sform()
offset = int(image.dataobj.offset)  # where nibabel finds the data (352)
values = np.asarray(image.dataobj, dtype=np.float32).ravel(order="F")
fmt = lambda v: "(%s)" % ",".join("%.9g" % x for x in v)
for space, S in (("RAS", np.eye(3)), ("LPS", np.diag([-1.0, -1.0, 1.0]))):
    header = os.path.join(work, "mask-%s.nhdr" % space)
    unu("make", "-h", "-i", "mask.nii", "-bs", offset, "-t", "float", "-s", nx, ny, nz,
        "-e", "raw", "-en", "little", "-k", "space", "space", "space",
        "-spc", space, "-orig", fmt(S @ sform[:3, 3]),
        "-dirs", " ".join(fmt(S @ sform[:3, a]) for a in range(3)), "-o", header)
    out, errors = nrrdtest.read(header)
    check("ERROR" not in errors and out.GetDimensions() == (nx, ny, nz),
          "%s description of the mrconvert output loads" % space)
    check_close("%s: voxel positions = mrinfo -transform of the .mif (mm)" % space,
                nrrdtest.world_points(out), mrtrix_points, 1e-3)
    check_close("%s: voxel values = the converted file's" % space,
                nrrdtest.array(out, "ImageScalars"), values, 0)
    m = out.GetDirectionMatrix()
    D = np.array([[m.GetElement(r, c) for c in range(3)] for r in range(3)])
    check_close("%s: the direction matrix is MRtrix's rotation" % space, D, transform[:3, :3],
                1e-5)
check(values.sum() > 0, "the mask is not empty (%d voxels)" % values.sum())

dtitest.finish()
