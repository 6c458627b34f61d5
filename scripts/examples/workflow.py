"""The clinician's workflow of docs/user-guide.md in pvpython, step for step what the GUI test
Testing/XML/Workflow.xml does by clicks: DTI Phantom (brain-like) -> DTI Tensor Measures with the
direction-encoded colour map, shown as a slice -> DTI Fiber Tracking seeded on the middle slice
-> DTI Spiral Curl -> Illuminated Shadowed Lines with tangent colouring and shadows.

    pvpython --dr scripts/examples/workflow.py --plugin <DTIFibers.so> [--output-dir D]

Writes workflow.png and workflow.pvsm (File > Load State in the GUI opens the same scene) and
prints their paths; Testing/Python/TestExampleWorkflow.py runs it and checks the pipeline, the
picture and the state file.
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

# 1. The tensor volume: the embedded phantom (a DTI NRRD would be simple.OpenDataFile(path)).
phantom = simple.DTIPhantom(Pattern="Brain-like")
# 2. Measures: FA (on by default) and the direction-encoded colour map |e1| x FA.
measures = simple.DTITensorMeasures(Input=phantom, ComputeDirectionColor=1)
# 3. Fibers from every voxel of the middle axial slice, the tensors kept for the curls.
fibers = simple.DTIFiberTracking(Input=measures, SeedingMode="Slice", SeedSliceAxis="Z (k)")
# 4. Spiral curls around each fiber (Eq. 11; A = 2 mm, W = 1 rad/mm by default); the curl asks
# the tracking for the tensors it needs, so nothing is switched on above.
curls = simple.DTISpiralCurl(Input=fibers)

view = simple.CreateView("RenderView")
view.ViewSize = [800, 800]
view.OrientationAxesVisibility = 0
slice_display = simple.Show(measures, view)
slice_display.SetRepresentationType("Slice")
simple.ColorBy(slice_display, ("POINTS", "DirectionColor"))
slice_display.MapScalars = 0  # the RGB values are the colours
curl_display = simple.Show(curls, view)
curl_display.SetRepresentationType("Illuminated Shadowed Lines")
simple.ColorBy(curl_display, None)
curl_display.TangentColoring = 1
curl_display.EnableShadows = 1
simple.ResetCamera(view)

picture = os.path.join(args.output_dir, "workflow.png")
simple.SaveScreenshot(picture, view, ImageResolution=[800, 800])
state = os.path.join(args.output_dir, "workflow.pvsm")
simple.SaveState(state)
print(picture)
print(state)
