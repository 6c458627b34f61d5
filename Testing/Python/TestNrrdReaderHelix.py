"""The DTI NRRD reader on SlicerDMRI's helix (helix-DTI.nhdr: masked tensors, gzip, detached
data, anisotropic voxels, a non-identity measurement frame): e1 follows the helix bundle, and
the same check fails when the measurement frame is ignored. Also: File > Open's choice of
reader (OpenDataFile), the field data, and a state file round trip."""
import os

import numpy as np

import dtitest
import nrrdtest
from dtitest import check, check_close

simple = dtitest.load_plugin()

image, errors = nrrdtest.read(nrrdtest.HELIX)
check("ERROR" not in errors, "helix loads without errors")
check(image.GetDimensions() == (64, 32, 16), "helix dimensions 64 x 32 x 16")
check_close("spacing from the space directions", image.GetSpacing(), [3.125, 6.25, 12.5], 0)
check_close("origin = space origin (centre of the first sample)", image.GetOrigin(),
            [-98.4375, -96.875, -93.75], 0)
tensors = nrrdtest.array(image, "Tensors").reshape(-1, 3, 3)
mask = nrrdtest.array(image, "Mask")
check(image.GetPointData().GetTensors().GetName() == "Tensors", "Tensors is the active tensor")
check(set(np.unique(mask)) == {0.0, 1.0} and int(mask.sum()) == 546,
      "Mask is the confidence channel: 546 voxels of 32768 inside the bundle")
check_close("tensors are symmetric", tensors - tensors.transpose(0, 2, 1), 0, 0)

# Teem's own numbers: D_world = M D M^T with the frame vectors as the columns of M.
teem = nrrdtest.teem_values(nrrdtest.HELIX).reshape(-1, 7)
frame = nrrdtest.vectors(nrrdtest.header_fields(nrrdtest.HELIX)["measurement frame"])
M = np.stack(frame, axis=1)
expected = M @ nrrdtest.tensors_from_nrrd6(teem[:, 1:]) @ M.T
check_close("tensors = M D M^T of Teem's samples", tensors, expected, 1e-9)
check_close("Mask = Teem's confidence channel", mask, teem[:, 0], 0)

# The bundle's axis at each voxel: the main direction of the bundle voxels within 25 mm (a
# local principal component analysis of positions, independent of the tensors).
inside = mask > 0.5
points = nrrdtest.world_points(image)[inside]


def bundle_axis(points, radius=25.0):
    axes = []
    for p in points:
        near = points[np.linalg.norm(points - p, axis=1) < radius]
        w, v = np.linalg.eigh(np.cov((near - near.mean(axis=0)).T))
        axes.append(v[:, -1])
    return np.array(axes)


axis = bundle_axis(points)


def alignment(image):
    t = nrrdtest.array(image, "Tensors").reshape(-1, 3, 3)[inside]
    return np.abs(np.sum(nrrdtest.e1(t) * axis, axis=1))


cosines = alignment(image)
print("mean |cos(e1, bundle axis)| = %.3f, median %.3f" % (cosines.mean(), np.median(cosines)))
check(cosines.mean() > 0.85 and np.median(cosines) > 0.9,
      "with the measurement frame, e1 follows the helix bundle (mean |cos| > 0.85)")

# The same test with the frame ignored must fail.
ignored, errors = nrrdtest.read(nrrdtest.HELIX, ApplyMeasurementFrame=0)
wrong = alignment(ignored)
print("frame ignored: mean |cos| = %.3f" % wrong.mean())
check(not (wrong.mean() > 0.85 and np.median(wrong) > 0.9) and wrong.mean() < 0.6,
      "ignoring the measurement frame fails the same test (mean |cos| < 0.6)")
check_close("frame ignored: tensors are the file's numbers",
            nrrdtest.array(ignored, "Tensors").reshape(-1, 3, 3),
            nrrdtest.tensors_from_nrrd6(teem[:, 1:]), 1e-9)
check(nrrdtest.field(ignored, "MeasurementFrameApplied")[0] == 0, "field data: frame not applied")

# Field data say what was applied.
check(nrrdtest.field(image, "FileSpace") == ["right-anterior-superior"], "field data: file space")
check(nrrdtest.field(image, "OutputSpace") == ["right-anterior-superior"], "field data: output space")
check(nrrdtest.field(image, "FileKind") == ["3D-masked-symmetric-matrix"], "field data: kind")
check(nrrdtest.field(image, "Centerings") == ["cell"] * 3, "field data: centerings")
check_close("field data: MeasurementFrame (row-major M)", nrrdtest.field(image, "MeasurementFrame"),
            M.ravel(), 0)
check_close("field data: ValueRotation = S M with S = I for RAS",
            nrrdtest.field(image, "ValueRotation"), M.ravel(), 0)
check(nrrdtest.field(image, "MeasurementFrameApplied")[0] == 1, "field data: frame applied")

# File > Open / OpenDataFile: ParaView's reader factory picks the first of the readers whose
# extension matches and whose CanReadFile says yes, in the order of their names.
opened = simple.OpenDataFile(nrrdtest.HELIX)
check(opened.GetXMLName() == "DTINrrdReader", "OpenDataFile picks the DTI NRRD reader")
check(opened.GetXMLLabel() == "DTI Nrrd Reader", "its label reads DTI Nrrd Reader")
factory = simple.servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
session = simple.servermanager.ActiveConnection.Session
readers = factory.GetReaders(nrrdtest.HELIX, session)
names = [readers.GetString(i) for i in range(1, readers.GetLength(), 3)]
print("readers offered for .nhdr:", names)
check("DTINrrdReader" in names and "NrrdReader" in names,
      "File > Open offers both readers for a DTI file (so the GUI asks, see README)")
can_read = simple.servermanager.vtkSMReaderFactory.CanReadFile
check(can_read(nrrdtest.HELIX, opened.SMProxy) and
      not can_read(os.path.join(nrrdtest.DATA, "nrrd", "README.md"), opened.SMProxy),
      "CanReadFile: yes for NRRD, no for other files")

# A state file round trip keeps the properties.
opened.OutputSpace = "File Space"
opened.ApplyMeasurementFrame = 0
opened.NonFiniteSamples = "Replace With Zero"
state = os.path.join(os.path.abspath(dtitest.args().output_dir), "NrrdReaderHelix.pvsm")
simple.SaveState(state)
simple.ResetSession()
simple = dtitest.load_plugin()
simple.LoadState(state)
restored = [p for p in simple.GetSources().values() if p.GetXMLName() == "DTINrrdReader"][0]
check(restored.OutputSpace == "File Space" and restored.ApplyMeasurementFrame == 0 and
      restored.NonFiniteSamples == "Replace With Zero" and
      os.path.samefile(restored.FileName, nrrdtest.HELIX), "state file round trip")

dtitest.finish()
