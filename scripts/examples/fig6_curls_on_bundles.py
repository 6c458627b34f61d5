"""The paper's Fig. 6: spiral curls on fibers through real-looking bundles. Fibers are tracked
through the brain-like DTI Phantom (14 curved and straight bundles) from every other voxel of its
middle slice and given spiral curls; the bundles' tensors are made planar-ish (l2 = 0.9e-3 mm^2/s
between l1 = 1.7e-3 and l3 = 0.3e-3), so the curls are flat bands that show the plane of
diffusion. Tangent colouring, line lighting and shadows as in the paper.

    pvpython --dr scripts/examples/fig6_curls_on_bundles.py --plugin <DTIFibers.so> [--output-dir D]

Writes fig6-curls-on-bundles.png and prints its path; Testing/Python/TestExampleFig6.py runs it
and checks the curls' size and plane against the tensors along the fibers.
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

AMPLITUDE = 3.0
BUNDLE_EIGENVALUES = [0.0017, 0.0009, 0.0003]
phantom = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[32, 32, 12], Spacing=[2, 2, 2],
                            BundleEigenvalues=BUNDLE_EIGENVALUES)
fibers = simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice", SeedSliceAxis="Z (k)",
                                 MinimumLength=20.0)
curl = simple.DTISpiralCurl(Input=fibers, Tensors=["POINTS", "Tensors"], Amplitude=AMPLITUDE,
                            Frequency=1.0, RandomSeed=2, ComputeDisplacement=1)

view = simple.CreateView("RenderView")
view.ViewSize = [900, 800]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.06, 0.06, 0.08]
display = simple.Show(curl, view)
display.SetRepresentationType("Illuminated Shadowed Lines")
display.TangentColoring = 1
display.LineWidth, display.Ambient, display.Diffuse = 2, 0.2, 0.8
display.Specular, display.SpecularPower = 0.4, 30
display.ShadowMapSize, display.ShadowStrength = 4096, 0.7
view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [30, -60, 100], [0, 0, 0], [0, 1, 0]
simple.ResetCamera(view)
simple.GetActiveCamera().Dolly(1.3)

path = os.path.join(args.output_dir, "fig6-curls-on-bundles.png")
simple.SaveScreenshot(path, view, ImageResolution=[900, 800])
print(path)
simple.Delete(view)
