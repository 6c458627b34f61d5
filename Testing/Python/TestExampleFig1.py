"""The Fig. 1 example script runs and its three pictures differ as the paper says: lighting
spreads the brightness of one solid colour over a range (shape cues), shadows darken part of the
lit fibers and never brighten any."""
import os
import runpy
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import dtitest
from dtitest import check

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(dtitest.args().output_dir, "ExampleFig1")
script = os.path.join(root, "scripts", "examples", "fig1_lighting_and_shadows.py")
# Run the example as a user would, in this pvpython process (a failure raises and fails here).
sys.argv = [script, "--plugin", dtitest.args().plugin, "--output-dir", out]
runpy.run_path(script, run_name="__main__")
NAMES = ("fig1a-no-lighting.png", "fig1b-lighting.png", "fig1c-lighting-shadows.png")
check(all(os.path.isfile(os.path.join(out, n)) for n in NAMES), "the example wrote its 3 pictures")


def luminance(name):
    reader = vtkPNGReader()
    reader.SetFileName(os.path.join(out, name))
    reader.Update()
    image = reader.GetOutput()
    rgb = vtk_to_numpy(image.GetPointData().GetScalars())[:, :3].astype(float)
    return rgb @ [0.299, 0.587, 0.114]


flat, lit, shadowed = (luminance(n) for n in NAMES)
fibers = flat > 60  # background is 0.08 grey (~21); the unlit colour is bright
check(fibers.mean() > 0.05, "fibers cover %.0f%% of the picture" % (100 * fibers.mean()))


def share_at_mode(values):
    """Fraction of pixels within 3 grey levels of the most common value: ~1 for one flat colour."""
    mode = np.bincount(np.rint(values).astype(int)).argmax()
    return np.mean(np.abs(values - mode) <= 3)


check(share_at_mode(flat[fibers]) > 0.8 and share_at_mode(lit[fibers]) < 0.4,
      "unlit fibers are one flat colour (%.0f%% at the mode), lit ones spread (%.0f%%)"
      % (100 * share_at_mode(flat[fibers]), 100 * share_at_mode(lit[fibers])))
spread = np.percentile(lit[fibers], 90) - np.percentile(lit[fibers], 10)
check(spread > 50, "lighting spreads the brightness over %.0f grey levels (10th-90th)" % spread)
darker = shadowed < lit - 10
check(0.01 < darker[fibers].mean() < 0.9,
      "shadows darken %.0f%% of the fiber pixels" % (100 * darker[fibers].mean()))
check(np.mean(shadowed[fibers] > lit[fibers] + 10) < 0.002, "shadows brighten (almost) nothing")
dtitest.finish()
