"""The paper's Fig. 5: a whole slice seeded with short fibers, drawn with line lighting and
shadows. Every voxel of the middle axial slice of the brain-like DTI Phantom seeds a fiber of at
most 2 x 3 mm; tangent colouring shows their directions, and the shadows separate the fibers
that lie above one another.

    pvpython --dr scripts/examples/fig5_slice_seeds.py --plugin <DTIFibers.so> [--output-dir D]

Writes fig5-slice-seeds.png and prints its path; Testing/Python/TestExampleFig5.py runs it and
checks the fibers' lengths and seeds, and the picture.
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

MAXIMUM_LENGTH = 3.0  # mm each way from the seed: "short fibers"
phantom = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[96, 96, 32], Spacing=[1, 1, 1])
fibers = simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice", SeedSliceAxis="Z (k)",
                                 SeedsPerVoxel=2, RandomSeed=5, MaximumLength=MAXIMUM_LENGTH)

view = simple.CreateView("RenderView")
view.ViewSize = [900, 800]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.06, 0.06, 0.08]
display = simple.Show(fibers, view)
display.SetRepresentationType("Illuminated Shadowed Lines")
display.TangentColoring = 1
display.LineWidth, display.Ambient, display.Diffuse = 2, 0.2, 0.8
display.Specular, display.SpecularPower = 0.4, 30
display.ShadowMapSize, display.ShadowStrength = 4096, 0.7
# Obliquely from above the slice, so the fibers leaving it upwards and downwards show.
view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [0, -90, 110], [0, 0, 0], [0, 1, 0]
simple.ResetCamera(view)
simple.GetActiveCamera().Dolly(1.35)

path = os.path.join(args.output_dir, "fig5-slice-seeds.png")
simple.SaveScreenshot(path, view, ImageResolution=[900, 800])
print(path)
simple.Delete(view)
