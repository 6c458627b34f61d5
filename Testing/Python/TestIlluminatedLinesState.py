"""Illuminated Shadowed Lines: every property round-trips through a .pvsm state file and the
reloaded state renders the same picture; the representation works in pvbatch and for an
unstructured grid of lines; bad input (no lines, NaN points, empty data, absurd parameters)
gives clear messages and no crash."""
import os
import subprocess
import sys

import numpy as np

import dtitest
import linetest
from dtitest import CapturedErrors, check, check_close

simple = dtitest.load_plugin()
out = dtitest.args().output_dir

SETTINGS = dict(LineWidth=4.0, Ambient=0.2, Diffuse=0.7, Specular=0.3, SpecularPower=15.0,
                LineLighting=1, TangentColoring=1, EnableShadows=1, ShadowMapSize=1024,
                ShadowLineWidthFactor=1.5, ShadowStrength=0.45, LightMode="Fixed in World",
                LightAzimuth=-15.0, LightElevation=35.0, LightDirection=[0.0, 1.0, 2.0])

bundle = linetest.polylines(linetest.helix_bundle(fibers=8, points=80))
v = linetest.view((300, 300), parallel=False)
linetest.camera(v, (30, -32, 38), focal=(0, 0, 6), up=(0, 0, 1))
d = linetest.show_lines(bundle, v, **SETTINGS)
before = linetest.capture(v, "IlluminatedLinesState_before")

state = os.path.join(out, "IlluminatedLinesState.pvsm")
simple.SaveState(state)
check("Illuminated Shadowed Lines" in open(state).read(), "the state names the representation")
simple.ResetSession()
simple.LoadPlugin(dtitest.args().plugin, remote=False, ns=vars(simple))
simple.LoadState(state)
v = simple.GetActiveViewOrCreate("RenderView")
print("reloaded view: FXAA %s, size %s" % (v.UseFXAA, list(v.ViewSize)))
v.UseFXAA = 0  # a general setting, not part of the state
d = simple.GetDisplayProperties(simple.FindSource("ProgrammableSource1"), v)
check(d.Representation == "Illuminated Shadowed Lines", "the representation type is restored")
for name, value in SETTINGS.items():
    restored = d.GetPropertyValue(name)
    if isinstance(value, str):
        check(restored == value, "%s restored (%s)" % (name, restored))
    else:
        check_close(name + " restored", restored, value, 1e-9)
after = linetest.capture(v, "IlluminatedLinesState_after")
# The camera goes through text in the state: allow line edges to move by one pixel.
difference = np.min([np.abs(after - np.roll(np.roll(before, dy, 0), dx, 1)).max(axis=2)
                     for dy in (-1, 0, 1) for dx in (-1, 0, 1)], axis=0)
check(difference.mean() < 0.002 and np.mean(difference > 0.1) < 0.001,
      "the reloaded state renders the same picture (mean difference %.4f, %.2f%% pixels off)"
      % (difference.mean(), 100 * np.mean(difference > 0.1)))
for view in list(simple.GetViews()):
    simple.Delete(view)

# pvbatch: the same representation, offscreen, from a script of its own.
script = os.path.join(out, "IlluminatedLinesBatch.py")
with open(script, "w") as f:
    f.write("""
import sys
from paraview import simple
simple.LoadPlugin(sys.argv[1], remote=False, ns=vars(simple))
source = simple.Helix() if hasattr(simple, 'Helix') else simple.Line(Resolution=50)
v = simple.CreateView('RenderView')
d = simple.Show(source, v)
d.SetRepresentationType('Illuminated Shadowed Lines')
d.EnableShadows = 1
simple.ResetCamera(v)
simple.SaveScreenshot(sys.argv[2], v, ImageResolution=[200, 200])
print('batch ok')
""")
png = os.path.join(out, "IlluminatedLinesBatch.png")
pvbatch = os.path.join(os.path.dirname(sys.executable), "pvbatch")
if not os.path.exists(pvbatch):
    pvbatch = "pvbatch"
run = subprocess.run([pvbatch, "--dr", script, dtitest.args().plugin, png],
                     capture_output=True, text=True, timeout=300)
check(run.returncode == 0 and "batch ok" in run.stdout,
      "pvbatch renders the representation (exit %d)" % run.returncode)
check(os.path.exists(png) and linetest.read_png(png).max() > 0.2, "pvbatch wrote a picture")

# An unstructured grid of lines (e.g. a merged or converted tractogram) works too.
v = linetest.view((200, 200))
grid = simple.MergeBlocks(Input=linetest.polylines([linetest.line((-5, 0, 0), (5, 0, 0), 11),
                                                    linetest.line((0, -5, 0), (0, 5, 0), 11)]))
g = simple.Show(grid, v)
check("Illuminated Shadowed Lines" in g.Representation.Available,
      "unstructured grids offer the representation")
g.SetRepresentationType("Illuminated Shadowed Lines")
g.AmbientColor = g.DiffuseColor = [1, 1, 1]
g.ColorArrayName = ["POINTS", ""]
g.LineWidth = 3
linetest.camera(v, (0, 0, 50), parallel_scale=6)
check(linetest.capture(v, "IlluminatedLinesState_grid").max() > 0.5,
      "an unstructured grid of lines is drawn")
simple.Hide(grid, v)

# Bad input: no line cells, NaN coordinates, nothing at all, absurd parameters.
sphere = simple.Sphere()
s = simple.Show(sphere, v)
s.SetRepresentationType("Illuminated Shadowed Lines")
with CapturedErrors() as captured:
    image = linetest.capture(v, "IlluminatedLinesState_nolines")
check("line and polyline cells only" in captured.text and "other cells" in captured.text,
      "polygons only: a warning says only lines are drawn")
check(image.max() < 0.05, "polygons only: nothing drawn")
simple.Hide(sphere, v)

with_nan = linetest.polylines([linetest.line((-5, 1, 0), (5, 1, 0), 11),
                          np.array([[0, 0, 0], [np.nan, 0, 0], [1, 1, 0]])])
n = linetest.show_lines(with_nan, v, EnableShadows=1, LineWidth=3)
with CapturedErrors() as captured:
    image = linetest.capture(v, "IlluminatedLinesState_nan")
check("NaN/Inf" in captured.text and "1 fibers" in captured.text,
      "a fiber with a NaN point is left out with a warning")
check(np.isfinite(image).all() and image.max() > 0.5, "the good fiber is still drawn")

with CapturedErrors() as captured:
    n.LightMode = "Fixed in World"
    n.LightDirection = [0, 0, 0]
    n.ShadowMapSize = 100000
    n.ShadowStrength = float("nan")
    image = linetest.capture(v, "IlluminatedLinesState_absurd")
check("LightDirection must be a finite, non-zero vector" in captured.text,
      "a zero light direction is refused with a clear error")
check("exceeds this GL's maximum texture size" in captured.text,
      "a shadow map beyond the GL's limit is clamped with a warning")
check(np.isfinite(image).all() and image.max() > 0.5, "absurd parameters: still drawn")
simple.Hide(with_nan, v)

empty = simple.ProgrammableSource(OutputDataSetType="vtkPolyData", Script="pass")
e = linetest.show_lines(empty, v, EnableShadows=1)
image = linetest.capture(v, "IlluminatedLinesState_empty")
check(image.max() < 0.05, "empty input: an empty picture, no crash")

linetest.finish()
