"""The paper's Fig. 2: fibers coloured by their local tangent, |T| as RGB (x red, y green, z
blue), (a) without lighting, (b) with line lighting. Fibers are tracked through the Circles DTI
Phantom (concentric circles around the z axis) from 16 seeds on a line and seen
from +z, so that the colour of a pixel follows only its angle around the centre: red where the
circles run along x (above and below the centre), green where they run along y (left and right).

    pvpython --dr scripts/examples/fig2_tangent_colouring.py --plugin <DTIFibers.so> [--output-dir D]

Writes fig2a-tangent-unlit.png and fig2b-tangent-lit.png and prints their paths;
Testing/Python/TestExampleFig2.py runs it and checks the unlit colours against |T| and that
lighting varies their brightness.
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

# Background on: the circles stop at the annulus' rim instead of running into the corners.
phantom = simple.DTIPhantom(Pattern="Circles", Dimensions=[64, 64, 3], Spacing=[1, 1, 1],
                            Background=1)
# Seeds on a line along +x give 16 separate concentric circles (every voxel of a slice would
# give a solid disc).
seeds = simple.Line(Point1=[8, 0, 0], Point2=[27, 0, 0], Resolution=15)
fibers = simple.DTIFiberTracking(Input=phantom, SeedSource=seeds, MaximumAngle=90.0)

view = simple.CreateView("RenderView")
view.ViewSize = [700, 700]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.05, 0.05, 0.06]
display = simple.Show(fibers, view)
display.SetRepresentationType("Illuminated Shadowed Lines")
display.TangentColoring = 1
display.EnableShadows = 0
display.LineWidth, display.Ambient, display.Diffuse = 5, 0.2, 0.8
display.Specular, display.SpecularPower = 0.3, 30
# Straight down the z axis, centred on it: the circles' centre is the picture's centre.
view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [0, 0, 150], [0, 0, 0], [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 30

for name, lighting in (("fig2a-tangent-unlit.png", 0), ("fig2b-tangent-lit.png", 1)):
    display.LineLighting = lighting
    path = os.path.join(args.output_dir, name)
    simple.SaveScreenshot(path, view, ImageResolution=[700, 700])
    print(path)
simple.Delete(view)
