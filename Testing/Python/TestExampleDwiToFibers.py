"""The DWI example (scripts/examples/dwi_to_fibers.py, the pvpython twin of GUI.TensorEstimation)
runs: tensors from Slicer's helix DWI with Slicer's FA, fibers tracked from them, the picture
shows the FA slice and the lit fibers."""
import os
import runpy
import sys

import numpy as np
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import dtitest
from dtitest import check

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(dtitest.args().output_dir, "ExampleDwiToFibers")
script = os.path.join(root, "scripts", "examples", "dwi_to_fibers.py")
sys.argv = [script, "--plugin", dtitest.args().plugin, "--output-dir", out]
example = runpy.run_path(script, run_name="__main__")

tensors = dtitest.fetch(example["tensors"])
status = dtitest.point_array(tensors, "FitStatus")
fa = dtitest.point_array(tensors, "FA")
check(np.sum(status == 0) > 500, "%d voxels fitted" % np.sum(status == 0))
check(0.5 < fa.max() <= 1.0, "the helix is anisotropic (max FA %.2f)" % fa.max())
fibers = dtitest.fetch(example["fibers"])
check(fibers.GetNumberOfCells() > 100, "%d fibers tracked" % fibers.GetNumberOfCells())
check(example["fiber_display"].Representation == "Illuminated Shadowed Lines",
      "the fibers are drawn as Illuminated Shadowed Lines")

reader = vtkPNGReader()
reader.SetFileName(os.path.join(out, "dwi_to_fibers.png"))
reader.Update()
rgb = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
background = np.median(rgb[:800], axis=0)
drawn = np.abs(rgb - background).max(axis=1) > 30
check(drawn.mean() > 0.1, "slice and fibers cover %.0f%% of the picture" % (100 * drawn.mean()))
# Tangent colours are saturated, the FA slice is grey: the fibers must be there in colour.
saturation = rgb.max(axis=1) - rgb.min(axis=1)
check(np.mean(saturation > 80) > 0.01, "%.1f%% of the picture is fiber colour"
      % (100 * np.mean(saturation > 80)))
# The render view goes before the interpreter exits (a render window left to the teardown can
# outlive its X display under Xvfb: GLXBadContext), and with it the example's reference.
for v in list(simple.GetViews()):
    simple.Delete(v)
example.clear()
dtitest.finish()
