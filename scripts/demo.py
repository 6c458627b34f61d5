"""The main job on the embedded default data: DTI Phantom -> DTI Tensor Measures -> pictures.

Run by scripts/demo.sh as
    pvpython --dr scripts/demo.py --plugin <DTIFibers.so> --output-dir <dir>
It writes PNG pictures into the output folder and prints a short summary. Later stages of the
pipeline (tracking, spiral curls, illuminated shadowed lines) join here as they land.
"""
import argparse
import os
import time

import numpy as np

from paraview import servermanager
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--output-dir", default="demo-output")
args, _ = parser.parse_known_args()
os.makedirs(args.output_dir, exist_ok=True)
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))


def measures_of(source, **switches):
    measures = simple.DTITensorMeasures(Input=source, **switches)
    start = time.perf_counter()
    measures.UpdatePipeline()
    seconds = time.perf_counter() - start
    return measures, servermanager.Fetch(measures), seconds


def array(data, name):
    return vtk_to_numpy(data.GetPointData().GetArray(name))


def save_slice(source, array_name, file_name, title, map_scalars=True, lut_range=None):
    view = simple.CreateView("RenderView")
    view.ViewSize = [800, 800]
    view.OrientationAxesVisibility = 1
    view.Background = [1, 1, 1]
    view.UseColorPaletteForBackground = 0
    sl = simple.Slice(Input=source)
    sl.SliceType = "Plane"
    sl.SliceType.Normal = [0, 0, 1]
    display = simple.Show(sl, view)
    simple.ColorBy(display, ("POINTS", array_name))
    display.MapScalars = 1 if map_scalars else 0
    if map_scalars:
        lut = simple.GetColorTransferFunction(array_name)
        if lut_range:
            lut.RescaleTransferFunction(*lut_range)
        display.SetScalarBarVisibility(view, True)
        bar = simple.GetScalarBar(lut, view)
        bar.TitleColor = bar.LabelColor = [0, 0, 0]
    text = simple.Text(Text=title)
    text_display = simple.Show(text, view)
    text_display.Color = [0, 0, 0]
    text_display.WindowLocation = "Upper Center"
    view.CameraPosition = [0, 0, 1]
    view.CameraViewUp = [0, 1, 0]
    simple.ResetCamera(view)
    path = os.path.join(args.output_dir, file_name)
    simple.SaveScreenshot(path, view, ImageResolution=[800, 800])
    simple.Delete(view)
    return path


rows = []
pictures = []

# 1. Fig. 4(a) of the paper: bottom to top, linear diffusion turns planar.
fig4a = simple.DTIPhantom(Pattern=0, Dimensions=[32, 32, 8])
m, data, seconds = measures_of(fig4a, ComputeCl=1, ComputeCp=1, ComputeCs=1)
cl, cp = array(data, "Cl"), array(data, "Cp")
rows.append(("Fig. 4(a) linear to planar", data.GetNumberOfPoints(), seconds,
             "cl %.2f..%.2f, cp %.2f..%.2f" % (cl.min(), cl.max(), cp.min(), cp.max())))
pictures.append(save_slice(m, "Cp", "fig4a-cp.png", "Fig. 4(a) phantom: planar measure cp",
                           lut_range=(0, 1)))

# 2. The brain-like field: FA and the direction-encoded colour map (paper section 3.1).
brain = simple.DTIPhantom(Pattern=7, Dimensions=[96, 96, 48], Spacing=[2, 2, 2])
m, data, seconds = measures_of(brain, ComputeFA=1, ComputeDirectionColor=1)
fa = array(data, "FA")
rows.append(("Brain-like, direction colour", data.GetNumberOfPoints(), seconds,
             "FA mean %.2f, %.0f%% of voxels FA > 0.4" % (fa.mean(), 100 * np.mean(fa > 0.4))))
pictures.append(save_slice(m, "DirectionColor", "brainlike-dec.png",
                           "Brain-like phantom: direction colour, abs(e1) x FA as RGB", map_scalars=False))
pictures.append(save_slice(m, "FA", "brainlike-fa.png", "Brain-like phantom: FA",
                           lut_range=(0, 1)))

print()
print("DTIFibers demo (%s)" % time.strftime("%Y-%m-%d %H:%M"))
print("%-32s %10s %10s  %s" % ("stage", "points", "seconds", "result"))
for name, points, seconds, result in rows:
    print("%-32s %10d %10.3f  %s" % (name, points, seconds, result))
print("pictures:")
for p in pictures:
    print("  " + p)
