"""The Fig. 5 example script runs: its fibers are short (at most Maximum Length each way from a
seed), seeded on one slice only, and its picture shows them in all three tangent colours."""
import os
import runpy
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import dtitest
from dtitest import check

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(dtitest.args().output_dir, "ExampleFig5")
script = os.path.join(root, "scripts", "examples", "fig5_slice_seeds.py")
# Run the example as a user would, in this pvpython process (a failure raises and fails here).
sys.argv = [script, "--plugin", dtitest.args().plugin, "--output-dir", out]
example = runpy.run_path(script, run_name="__main__")

fibers = dtitest.fetch(example["fibers"])
limit = example["MAXIMUM_LENGTH"]
check(fibers.GetNumberOfCells() > 2000, "%d fibers from one slice" % fibers.GetNumberOfCells())
length = vtk_to_numpy(fibers.GetCellData().GetArray("Length"))
check(length.max() <= 2 * limit + 1e-6, "no fiber is longer than 2 x %.0f mm (longest %.2f mm)"
      % (limit, length.max()))
z = vtk_to_numpy(fibers.GetPoints().GetData())[:, 2]
# The seeded (middle) slice of 32 voxels of 1 mm is at z = -0.5, its seeds jittered within the
# voxels (z in [-1, 0]); a fiber goes at most Maximum Length from its seed.
check(np.abs(z).max() <= 1.0 + limit + 1e-6 and np.abs(z).max() > 1.5,
      "fibers leave the seeded slice by at most %.0f mm (farthest point at |z| = %.2f mm)"
      % (limit, np.abs(z).max()))

reader = vtkPNGReader()
reader.SetFileName(os.path.join(out, "fig5-slice-seeds.png"))
reader.Update()
rgb = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
lit = rgb.max(axis=1) > 60  # the background is 0.06 grey (~15)
check(lit.mean() > 0.2, "fibers cover %.0f%% of the picture" % (100 * lit.mean()))
for channel, name in enumerate(("red (along x)", "green (along y)", "blue (along z)")):
    others = np.delete(rgb, channel, axis=1).max(axis=1)
    share = np.mean(lit & (rgb[:, channel] > 1.5 * others + 20))
    check(share > 0.01, "%.1f%% of the picture is %s" % (100 * share, name))
dtitest.finish()
