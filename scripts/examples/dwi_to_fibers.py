"""From the scanner's diffusion-weighted series to lit fibers in pvpython, the twin of the GUI
test Testing/XML/TensorEstimation.xml: DTI Nrrd Reader (a DWI NRRD, its gradients rotated by the
measurement frame into RAS) -> DTI Tensor Estimation (iterated WLS, FA) -> DTI Fiber Tracking
seeded in every voxel with FA > 0.2 -> Illuminated Shadowed Lines, over an FA slice.

    pvpython --dr scripts/examples/dwi_to_fibers.py --plugin <DTIFibers.so> [--dwi FILE]
        [--output-dir D]

The DWI defaults to Slicer's helix (Testing/Data/nrrd/helix-DWI.nhdr). A NIfTI series from
dcm2niix works the same with simple.DTINiftiReader(FileName=..., BValuesFile=...bval,
BVectorsFile=...bvec) as step 1. Writes dwi_to_fibers.png and prints its path;
Testing/Python/TestExampleDwiToFibers.py runs it and checks the pipeline and the picture.
"""
import argparse
import os

from paraview import simple

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--dwi", default=os.path.join(root, "Testing", "Data", "nrrd",
                                                  "helix-DWI.nhdr"))
parser.add_argument("--output-dir", default=".")
args, _ = parser.parse_known_args()
os.makedirs(args.output_dir, exist_ok=True)
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))

# 1. The DWI series: volumes as the components of "DWI", b-values and gradients in field data.
dwi = simple.DTINrrdReader(FileName=args.dwi)
# 2. Tensors: iterated WLS (MRtrix3 dwi2tensor's default), FA on (the default). The helix's
# background (b0 < 47, weighted signals ~0) is masked by its b0 instead of failing the fit.
tensors = simple.DTITensorEstimation(Input=dwi, DWIArray=["POINTS", "DWI"],
                                     FitMethod="Iterated WLS", S0MaskThreshold=50)
# 3. Fibers: every voxel is a seed; tracking stops below FA 0.2 (its default threshold).
fibers = simple.DTIFiberTracking(Input=tensors)

view = simple.CreateView("RenderView")
view.ViewSize = [800, 800]
view.OrientationAxesVisibility = 0
slice_display = simple.Show(tensors, view)
slice_display.SetRepresentationType("Slice")
simple.ColorBy(slice_display, ("POINTS", "FA"))
slice_display.LookupTable = simple.GetColorTransferFunction("FA")
slice_display.LookupTable.ApplyPreset("Grayscale", True)
slice_display.LookupTable.RescaleTransferFunction(0.0, 1.0)
fiber_display = simple.Show(fibers, view)
fiber_display.SetRepresentationType("Illuminated Shadowed Lines")
simple.ColorBy(fiber_display, None)
fiber_display.TangentColoring = 1
simple.ResetCamera(view)

picture = os.path.join(args.output_dir, "dwi_to_fibers.png")
simple.SaveScreenshot(picture, view, ImageResolution=[800, 800])
print(picture)
