"""The paper's Fig. 4 (a)-(c): spiral curls (Eqs. 10-11) on fibers tracked through the three
Fig. 4 DTI Phantoms. (a) linear to planar, bottom to top: the fibers along x stay straight at the
bottom (cl = 1) and curl in a flat sine at the top (cp = 1); (b) linear to spherical: the curls
become round helices at the top (cs = 1); (c) cp = 1 everywhere, the plane of diffusion turns from
horizontal (left) to vertical (right): flat curls that turn with it.

Minimum Linearity 0.2 keeps e1 = x defined where the paper has cl = 0, so the tracking can follow
the fibers through the planar and spherical parts (the Stopping Threshold is lowered for them).

    pvpython --dr scripts/examples/fig4_spiral_curls.py --plugin <DTIFibers.so> [--output-dir D]

Writes fig4a-linear-to-planar.png, fig4b-linear-to-spherical.png, fig4c-rotating-plane.png and
prints their paths; Testing/Python/TestExampleFig4.py runs it and checks the curls' amplitudes
against the tensors along the fibers.
"""
import argparse
import os

from paraview import simple

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--output-dir", default=".")
args, _ = parser.parse_known_args()
os.makedirs(args.output_dir, exist_ok=True)
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))

AMPLITUDE, FREQUENCY = 4.0, 1.0
# (pattern, picture, camera position (looking at the origin)): (a) faces the x-y plane of its
# sines; (b) and (c) look obliquely so that helices and out-of-plane curls show their depth.
PANELS = [(0, "fig4a-linear-to-planar.png", [0, 0, 100]),
          (1, "fig4b-linear-to-spherical.png", [-50, 30, 80]),
          (2, "fig4c-rotating-plane.png", [0, 45, 90])]

curls = []
view = simple.CreateView("RenderView")
view.ViewSize = [700, 600]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.06, 0.06, 0.08]
for pattern, name, position in PANELS:
    phantom = simple.DTIPhantom(Pattern=pattern, Dimensions=[32, 32, 8], Spacing=[2, 2, 2],
                                MinimumLinearity=0.2)
    # Nine seeds on a vertical line through the centre: one fiber every 6 mm from bottom to top.
    seeds = simple.Line(Point1=[0, -24, 0], Point2=[0, 24, 0], Resolution=8)
    fibers = simple.DTIFiberTracking(Input=phantom, SeedSource=seeds, StoppingThreshold=0.05,
                                     MaximumAngle=90.0)
    curl = simple.DTISpiralCurl(Input=fibers, Tensors=["POINTS", "Tensors"], Amplitude=AMPLITUDE,
                                Frequency=FREQUENCY, RandomSeed=3, SamplesPerTurn=32,
                                ComputeDisplacement=1)
    curls.append(curl)
    display = simple.Show(curl, view)
    display.SetRepresentationType("Illuminated Shadowed Lines")
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = display.AmbientColor = [0.55, 0.75, 1.0]
    display.LineWidth, display.Ambient, display.Diffuse = 3, 0.2, 0.8
    display.Specular, display.SpecularPower = 0.5, 30
    display.ShadowMapSize, display.ShadowStrength = 4096, 0.6
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = position, [0, 0, 0], [0, 1, 0]
    simple.ResetCamera(view)
    simple.GetActiveCamera().Dolly(1.1 if pattern == 1 else 1.4)  # (b)'s oblique view is wider
    path = os.path.join(args.output_dir, name)
    simple.SaveScreenshot(path, view, ImageResolution=[700, 600])
    print(path)
    simple.Hide(curl, view)
simple.Delete(view)
