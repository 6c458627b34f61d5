"""DWI series: ukftractography's single_tensor.nhdr (LPS, negative z step, the list of 82
volumes on the LAST axis, a measurement frame flipping x and y): voxel values against Teem's
numbers, positions in RAS, the gradient table rotated into the output space, b-values."""
import os
import re

import numpy as np

import dtitest
import nrrdtest
from dtitest import check, check_close
from nrrdtest import unu

simple = dtitest.load_plugin()
work = nrrdtest.temp_dir("NrrdReaderDWI")

image, errors = nrrdtest.read(nrrdtest.UKF)
check("ERROR" not in errors, "single_tensor.nhdr loads")
check(image.GetDimensions() == (70, 20, 5), "the list axis is not a spatial axis: 70 x 20 x 5")
dwi = nrrdtest.array(image, "DWI")
check(dwi.shape == (70 * 20 * 5, 82), "82 diffusion-weighted volumes as components of 'DWI'")
check(image.GetPointData().GetScalars().GetName() == "DWI", "DWI is the active scalars")
teem = nrrdtest.teem_values(nrrdtest.UKF)  # shape (82, 5, 20, 70): Teem's numbers
# (Teem prints floats with 8 digits: equal to a float's precision.)
check_close("DWI values = Teem's numbers, volume by volume", dwi, teem.reshape(82, -1).T,
            1e-7 * np.abs(teem).max())

fields = nrrdtest.header_fields(nrrdtest.UKF)
directions = [d for d in nrrdtest.vectors(fields["space directions"]) if d is not None]
origin = nrrdtest.vectors(fields["space origin"])[0]
S = np.diag([-1.0, -1.0, 1.0])
k, j, i = np.meshgrid(np.arange(5), np.arange(20), np.arange(70), indexing="ij")
ijk = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(float)
lps = origin + ijk @ np.stack(directions)
check_close("positions: LPS header -> RAS", nrrdtest.world_points(image), lps @ S, 1e-9)
check(np.linalg.det(np.array([[image.GetDirectionMatrix().GetElement(r, c) for c in range(3)]
                              for r in range(3)])) < 0,
      "the negative z step stays a flip in the direction matrix")

# Gradient table: given in the measurement frame M (columns), R = S M in the output space.
text = open(nrrdtest.UKF).read()
gradients = np.array([[float(x) for x in m.split()] for m in
                      re.findall(r"DWMRI_gradient_\d+:=(.*)", text)])
b = float(re.search(r"DWMRI_b-value:=(.*)", text).group(1))
M = np.stack(nrrdtest.vectors(fields["measurement frame"]), axis=1)
lengths = np.linalg.norm(gradients, axis=1)
unit = gradients / np.where(lengths > 0, lengths, 1)[:, None]
check_close("DWIBValue", nrrdtest.field(image, "DWIBValue"), [b], 0)
check_close("DWIBValues = b (|g| / max |g|)^2", nrrdtest.field(image, "DWIBValues"),
            b * (lengths / lengths.max()) ** 2, 1e-9)
check_close("DWIGradients = S M g (RAS)", nrrdtest.field(image, "DWIGradients"),
            unit @ (S @ M).T, 1e-12)
check_close("ValueRotation = S M", nrrdtest.field(image, "ValueRotation"), (S @ M).ravel(), 0)
check(nrrdtest.field(image, "SpaceUnits") == ["mm"] * 3, "space units recorded")

kept, _ = nrrdtest.read(nrrdtest.UKF, OutputSpace="File Space")
check_close("File Space: DWIGradients = M g", nrrdtest.field(kept, "DWIGradients"), unit @ M.T,
            1e-12)
check_close("File Space: LPS positions", nrrdtest.world_points(kept), lps, 1e-9)
raw, _ = nrrdtest.read(nrrdtest.UKF, ApplyMeasurementFrame=0)
check_close("frame ignored: DWIGradients = S g", nrrdtest.field(raw, "DWIGradients"), unit @ S,
            1e-12)

# The list axis first instead of last (unu permute): the same output.
permuted = os.path.join(work, "single_tensor-list-first.nrrd")
unu("permute", "-i", nrrdtest.UKF, "-p", 3, 0, 1, 2, "-o", permuted)
image2, errors = nrrdtest.read(permuted)
check("ERROR" not in errors, "the permuted file loads")
check_close("list axis first: same DWI values", nrrdtest.array(image2, "DWI"), dwi, 0)
check_close("list axis first: same positions", nrrdtest.world_points(image2),
            nrrdtest.world_points(image), 1e-9)
check_close("list axis first: same gradients", nrrdtest.field(image2, "DWIGradients"),
            nrrdtest.field(image, "DWIGradients"), 0)

# A DWI whose gradient table does not match its volumes is an error.
short = os.path.join(work, "missing-gradient.nhdr")
with open(short, "w") as f:
    f.write(re.sub(r"DWMRI_gradient_0081:=.*\n", "", text).replace(
        "data file: single_tensor.raw.gz",
        "data file: " + os.path.join(nrrdtest.DATA, "nrrd", "single_tensor.raw.gz")))
bad, errors = nrrdtest.read(short)
check(errors.count("ERROR") == 1 and "no gradient for volume 81 of 82" in errors and
      bad.GetNumberOfPoints() == 0, "a missing gradient: one error, empty output")

dtitest.finish()
