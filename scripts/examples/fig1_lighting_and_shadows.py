"""The paper's Fig. 1: the same fibers (a) without lighting, (b) with line lighting, (c) with
line lighting and shadows. Fibers are tracked through the brain-like DTI Phantom from every voxel
of its middle slice and drawn as Illuminated Shadowed Lines in a solid colour.

    pvpython --dr scripts/examples/fig1_lighting_and_shadows.py --plugin <DTIFibers.so> [--output-dir D]

Writes fig1a-no-lighting.png, fig1b-lighting.png, fig1c-lighting-shadows.png and prints their
paths; Testing/Python/TestExampleFig1.py runs it and checks that the three pictures differ the way
the paper says.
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

phantom = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[64, 64, 32])
fibers = simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice", MaximumLength=40.0)

view = simple.CreateView("RenderView")
view.ViewSize = [800, 600]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.08, 0.08, 0.1]
display = simple.Show(fibers, view)
display.SetRepresentationType("Illuminated Shadowed Lines")
display.ColorArrayName = ["POINTS", ""]
display.DiffuseColor = display.AmbientColor = [0.95, 0.8, 0.55]
display.LineWidth, display.Ambient, display.Diffuse = 2, 0.15, 0.75
display.Specular, display.SpecularPower = 0.4, 20
display.ShadowMapSize, display.ShadowStrength = 4096, 0.7
view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [40, -70, 120], [0, 0, 0], [0, 1, 0]
simple.ResetCamera(view)

for name, lighting, shadows in (("fig1a-no-lighting.png", 0, 0),
                                ("fig1b-lighting.png", 1, 0),
                                ("fig1c-lighting-shadows.png", 1, 1)):
    display.LineLighting, display.EnableShadows = lighting, shadows
    path = os.path.join(args.output_dir, name)
    simple.SaveScreenshot(path, view, ImageResolution=[800, 600])
    print(path)
simple.Delete(view)
