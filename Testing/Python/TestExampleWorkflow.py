"""The workflow example (scripts/examples/workflow.py, the pvpython twin of GUI.Workflow) runs:
one curl per fiber, the picture shows the direction-colour slice and the lit curls, and its
state file brings back every proxy with every property."""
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
out = os.path.join(dtitest.args().output_dir, "ExampleWorkflow")
script = os.path.join(root, "scripts", "examples", "workflow.py")
sys.argv = [script, "--plugin", dtitest.args().plugin, "--output-dir", out]
example = runpy.run_path(script, run_name="__main__")

fibers = dtitest.fetch(example["fibers"])
curls = dtitest.fetch(example["curls"])
check(fibers.GetNumberOfCells() > 300, "%d fibers from the middle slice" % fibers.GetNumberOfCells())
check(curls.GetNumberOfCells() == fibers.GetNumberOfCells(),
      "one curl per fiber (%d curls)" % curls.GetNumberOfCells())
check(curls.GetNumberOfPoints() >= fibers.GetNumberOfPoints(),
      "curls have at least the fibers' vertices (%d >= %d)"
      % (curls.GetNumberOfPoints(), fibers.GetNumberOfPoints()))
check(example["curl_display"].Representation == "Illuminated Shadowed Lines",
      "the curls are drawn as Illuminated Shadowed Lines")

reader = vtkPNGReader()
reader.SetFileName(os.path.join(out, "workflow.png"))
reader.Update()
rgb = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
background = np.median(rgb[:800], axis=0)  # the top rows are background
drawn = np.abs(rgb - background).max(axis=1) > 30
check(drawn.mean() > 0.2, "slice and curls cover %.0f%% of the picture" % (100 * drawn.mean()))
# The direction colour is pure red/green/blue-ish per bundle; both the slice's blue (z bundles)
# and the curls' red and green (in-plane tangents) must be there.
for channel, name in enumerate(("red", "green", "blue")):
    others = np.delete(rgb, channel, axis=1).max(axis=1)
    share = np.mean(drawn & (rgb[:, channel] > 1.5 * others + 20))
    check(share > 0.01, "%.1f%% of the picture is %s" % (100 * share, name))

# The slice alone has those colours too: the curls must change the picture where they are drawn.
simple.Hide(example["curls"], example["view"])
bare = os.path.join(out, "workflow-without-curls.png")
simple.SaveScreenshot(bare, example["view"], ImageResolution=[800, 800])
reader.SetFileName(bare)
reader.Modified()
reader.Update()
rgb_bare = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
changed = np.mean(np.abs(rgb - rgb_bare).max(axis=1) > 30)
check(changed > 0.05, "the lit curls cover %.0f%% of the picture over the slice" % (100 * changed))
simple.Show(example["curls"], example["view"])

# The state file the example wrote restores the pipeline, every property of every proxy.
names = {name: proxy for (name, _), proxy in simple.GetSources().items()}
before = {name: dtitest.property_values(proxy) for name, proxy in names.items()}
simple.ResetSession()
dtitest.load_plugin()
simple.LoadState(os.path.join(out, "workflow.pvsm"))
for name, values in before.items():
    proxy = simple.FindSource(name)
    check(proxy is not None, "%s is back after LoadState" % name)
    after = dtitest.property_values(proxy)
    wrong = [p for p, v in values.items() if after.get(p) != v]
    check(not wrong, "%s: %d properties restored%s" % (name, len(values),
                                                       (", wrong: %s" % wrong) if wrong else ""))
displays = [simple.GetDisplayProperties(simple.FindSource(n), simple.GetRenderViews()[0])
            for n in names]
check(any(d.Representation == "Illuminated Shadowed Lines" and d.TangentColoring == 1
          and d.EnableShadows == 1 for d in displays),
      "the curls' Illuminated Shadowed Lines display (tangent colouring, shadows) is restored")
dtitest.finish()
