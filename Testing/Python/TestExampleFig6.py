"""The Fig. 6 example script runs and its curls follow Eq. 10 on fibers tracked through the
brain-like phantom: one curl per fiber, |d| never above A l2 / (l1 + l2 + l3) and reaching it on
(nearly) every fiber, flat bands whose width ratio is l3 / l2 of the bundles; the picture shows
them over a good part of the frame."""
import os
import runpy
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import dtitest
from dtitest import check, point_array

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(dtitest.args().output_dir, "ExampleFig6")
script = os.path.join(root, "scripts", "examples", "fig6_curls_on_bundles.py")
# Run the example as a user would, in this pvpython process (a failure raises and fails here).
sys.argv = [script, "--plugin", dtitest.args().plugin, "--output-dir", out]
example = runpy.run_path(script, run_name="__main__")
A = example["AMPLITUDE"]

fibers, data = dtitest.fetch(example["fibers"]), dtitest.fetch(example["curl"])
check(fibers.GetNumberOfCells() > 200 and data.GetNumberOfCells() == fibers.GetNumberOfCells(),
      "%d curls for %d tracked fibers" % (data.GetNumberOfCells(), fibers.GetNumberOfCells()))
d = point_array(data, "Displacement")
tensors = dtitest.tensors33(point_array(data, "Tensors"))
eigenvalues = np.linalg.eigvalsh(tensors)  # ascending: l3, l2, l1
a2 = A * eigenvalues[:, 1] / eigenvalues.sum(axis=1)
size = np.linalg.norm(d, axis=1)
check(np.all(size <= a2 + 1e-3), "|d| <= A l2 / trace everywhere (worst excess %.2g mm)"
      % np.max(size - a2))
offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray())
curls = [slice(offsets[i], offsets[i + 1]) for i in range(len(offsets) - 1)]
reach = np.array([size[c].max() / a2[c].max() for c in curls])
check(np.mean(reach > 0.9) > 0.95, "%.1f%% of the curls reach their envelope"
      % (100 * np.mean(reach > 0.9)))
# A flat band: the displacement turns between A l2 / trace (widest) and A l3 / trace (narrowest).
l3, l2, _ = sorted(example["BUNDLE_EIGENVALUES"])
flatness = np.median([size[c].min() / size[c].max() for c in curls])
check(abs(flatness - l3 / l2) < 0.1, "the curls are flat bands: narrowest / widest %.2f "
      "(the bundles' l3 / l2 = %.2f)" % (flatness, l3 / l2))

reader = vtkPNGReader()
reader.SetFileName(os.path.join(out, "fig6-curls-on-bundles.png"))
reader.Update()
rgb = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
drawn = rgb.max(axis=1) > 60  # the background is 0.06 grey (~15)
check(drawn.mean() > 0.15, "the curls cover %.0f%% of the picture" % (100 * drawn.mean()))
dtitest.finish()
