"""The real-data stage of scripts/demo.py: SlicerDMRI's helix (a DTI NRRD with a non-identity
measurement frame, Testing/Data/nrrd) through the DTI NRRD reader, DTI Tensor Measures and DTI
Fiber Tracking seeded in the file's Mask; the fibers must wind along the helix bundle.

Also usable on its own:
    pvpython scripts/demo_nrrd.py --plugin <DTIFibers.so> --output-dir <dir>
"""
import os
import time

import numpy as np

from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy

HELIX = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing", "Data", "nrrd",
                     "helix-DTI.nhdr")


def helix_stage(simple, output_dir):
    """Returns (summary rows, picture paths)."""
    start = time.perf_counter()
    reader = simple.DTINrrdReader(FileName=HELIX)
    image = servermanager.Fetch(reader)
    read_seconds = time.perf_counter() - start
    frame = vtk_to_numpy(image.GetFieldData().GetArray("MeasurementFrame")).reshape(3, 3)
    rows = [("NRRD reader, SlicerDMRI helix", image.GetNumberOfPoints(), read_seconds,
             "measurement frame applied (|M - I| = %.2f), %d voxels in Mask"
             % (np.abs(frame - np.eye(3)).max(),
                vtk_to_numpy(image.GetPointData().GetArray("Mask")).sum()))]

    measures = simple.DTITensorMeasures(Input=reader, ComputeFA=1)
    track = simple.DTIFiberTracking(Input=measures, MaskArray="Mask", SeedingMode="Volume")
    start = time.perf_counter()
    fibers = servermanager.Fetch(track)
    seconds = time.perf_counter() - start
    points = vtk_to_numpy(fibers.GetPoints().GetData()) if fibers.GetNumberOfPoints() else np.zeros((0, 3))
    lines = fibers.GetLines()
    offsets = vtk_to_numpy(lines.GetOffsetsArray())
    ids = vtk_to_numpy(lines.GetConnectivityArray())
    lengths = [np.linalg.norm(np.diff(points[ids[a:b]], axis=0), axis=1).sum()
               for a, b in zip(offsets[:-1], offsets[1:])]
    rows.append(("Tracking in the helix's Mask", fibers.GetNumberOfPoints(), seconds,
                 "%d fibers, mean length %.1f mm (along the helix, see the picture)"
                 % (fibers.GetNumberOfCells(), np.mean(lengths) if lengths else 0.0)))

    view = simple.CreateView("RenderView")
    view.ViewSize = [800, 800]
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    outline = simple.Show(reader, view)
    outline.Representation = "Outline"
    outline.AmbientColor = outline.DiffuseColor = [0.3, 0.3, 0.3]
    display = simple.Show(track, view)
    simple.ColorBy(display, ("POINTS", "FA"))
    simple.GetColorTransferFunction("FA").RescaleTransferFunction(0.2, 0.8)
    view.CameraPosition, view.CameraViewUp = [1, -1.5, 1], [0, 0, 1]
    simple.ResetCamera(view)
    path = os.path.join(output_dir, "nrrd-helix-fibers.png")
    simple.SaveScreenshot(path, view, ImageResolution=[800, 800])
    simple.Delete(view)
    return rows, [path]


if __name__ == "__main__":
    import argparse

    from paraview import simple

    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--output-dir", default="demo-output")
    args, _ = parser.parse_known_args()
    os.makedirs(args.output_dir, exist_ok=True)
    simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
    rows, pictures = helix_stage(simple, args.output_dir)
    for row in rows:
        print("%-32s %10d %10.3f  %s" % row)
    print(pictures)
