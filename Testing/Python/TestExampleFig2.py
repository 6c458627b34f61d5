"""The Fig. 2 example script runs and its pictures show tangent colouring: without lighting a
fiber pixel's colour is |T| as RGB (the circles seen from +z: |T| = (|dy|, |dx|, 0) / r at the
offset (dx, dy) from the centre), with lighting the same hues vary in brightness."""
import os
import runpy
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import dtitest
from dtitest import check

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(dtitest.args().output_dir, "ExampleFig2")
script = os.path.join(root, "scripts", "examples", "fig2_tangent_colouring.py")
# Run the example as a user would, in this pvpython process (a failure raises and fails here).
sys.argv = [script, "--plugin", dtitest.args().plugin, "--output-dir", out]
runpy.run_path(script, run_name="__main__")


def rgb(name):
    path = os.path.join(out, name)
    check(os.path.exists(path), "the example wrote %s" % name)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    w, h, _ = reader.GetOutput().GetDimensions()
    pixels = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3]
    return pixels.reshape(h, w, 3).astype(float)


unlit, lit = rgb("fig2a-tangent-unlit.png"), rgb("fig2b-tangent-lit.png")
h, w, _ = unlit.shape
y, x = np.mgrid[0:h, 0:w]
dx, dy = x - (w - 1) / 2, y - (h - 1) / 2
r = np.hypot(dx, dy) + 1e-9
expected = 255 * np.stack([np.abs(dy) / r, np.abs(dx) / r, np.zeros_like(r)], axis=2)

# Fiber pixels: the middle of the lines (|T|'s largest component is >= 0.71, i.e. >= 181).
fibers = unlit.max(axis=2) > 150
check(fibers.mean() > 0.05, "fibers cover %.0f%% of the picture" % (100 * fibers.mean()))
error = np.abs(unlit - expected)[fibers]
check(np.median(error) < 12 and np.percentile(error, 95) < 40,
      "unlit colour = |T| as RGB: median error %.1f, 95th percentile %.1f grey levels"
      % (np.median(error), np.percentile(error, 95)))
# Sectors: above/below the centre red dominates (T along x), left/right green (T along y).
along_x = fibers & (np.abs(dy) > 3 * np.abs(dx))
along_y = fibers & (np.abs(dx) > 3 * np.abs(dy))
check(np.mean(unlit[along_x][:, 0] > unlit[along_x][:, 1] + 100) > 0.95
      and np.mean(unlit[along_y][:, 1] > unlit[along_y][:, 0] + 100) > 0.95,
      "red where the fibers run along x, green where they run along y")
check(np.median(unlit[fibers][:, 2]) < 10, "no blue: the fibers lie in the x-y plane")

# The same pixels lit: their brightness relative to the unlit |T| colour spreads out (the
# geometry is the same, so the ratio compares like with like).
ratio = lit.max(axis=2)[fibers] / unlit.max(axis=2)[fibers]
spread = np.percentile(ratio, 90) - np.percentile(ratio, 10)
check(spread > 0.15, "lighting varies the brightness: lit / unlit spreads over %.2f (10th-90th), "
      "from %.2f to %.2f" % (spread, np.percentile(ratio, 10), np.percentile(ratio, 90)))
dtitest.finish()
