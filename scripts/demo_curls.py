"""The spiral-curl stage of scripts/demo.py: the paper's Fig. 4(a)-(c) reproduced with DTI Phantom
-> straight fibers along x with probed tensors -> DTI Spiral Curl, rendered side by side.

Also usable on its own (writes the picture docs/spiral-curl.md shows):
    pvpython scripts/demo_curls.py --plugin <DTIFibers.so> --output-dir <dir>
"""
import os
import time

import numpy as np

from paraview import servermanager
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData, vtkPolyData
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter

# Fig. 4 of the paper: (a) linear to planar, bottom to top; (b) linear to spherical; (c) cp = 1,
# the diffusion plane turns from horizontal (left) to vertical (right). Camera directions: (a)
# looks at the x-y plane (the plane of the sines); (b) obliquely from the left front, so the
# helices show their depth; (c) nearly along z, so the in-plane curls on the left show fully
# and the out-of-plane curls on the right (towards the camera) flatten.
PANELS = [
    (0, "(a) linear to planar", [0, 0, 1], [0, 1, 0]),
    (1, "(b) linear to spherical", [-0.9, 0.35, 1], [0, 1, 0]),
    (2, "(c) cp = 1, plane turns", [0, -0.3, 1], [0, 1, 0]),
]


def fibers_along_x(bounds, rows, step=0.25):
    x = np.arange(bounds[0], bounds[1] + 1e-9, step)
    points = np.concatenate([np.stack([x, np.full_like(x, y), np.zeros_like(x)], axis=1) for y in rows])
    offsets = np.arange(len(rows) + 1, dtype=np.int64) * len(x)
    data = vtkPolyData()
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_to_vtk(points, deep=1))
    data.SetPoints(vtk_points)
    lines = vtkCellArray()
    lines.SetData(numpy_to_vtkIdTypeArray(offsets, deep=1),
                  numpy_to_vtkIdTypeArray(np.arange(len(points), dtype=np.int64), deep=1))
    data.SetLines(lines)
    return data


def stitch(paths, out_path):
    """Puts PNG pictures of equal height side by side."""
    images = []
    for path in paths:
        reader = vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        image = reader.GetOutput()
        w, h, _ = image.GetDimensions()
        c = image.GetPointData().GetScalars().GetNumberOfComponents()
        images.append(vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, c)[:, :, :3])
    joined = np.ascontiguousarray(np.concatenate(images, axis=1))
    out = vtkImageData()
    out.SetDimensions(joined.shape[1], joined.shape[0], 1)
    scalars = numpy_to_vtk(joined.reshape(-1, 3), deep=1)
    out.GetPointData().SetScalars(scalars)
    writer = vtkPNGWriter()
    writer.SetFileName(out_path)
    writer.SetInputData(out)
    writer.Write()
    return out_path


def fig4_curls(simple, output_dir, amplitude=4.0, frequency=1.2):
    """Renders Fig. 4(a)-(c); returns (summary rows, [picture path])."""
    rows, panels = [], []
    for pattern, title, direction, up in PANELS:
        phantom = simple.DTIPhantom(Pattern=pattern, Dimensions=[32, 32, 8], Spacing=[2, 2, 2])
        phantom.UpdatePipeline()
        bounds = phantom.GetDataInformation().GetBounds()
        ys = np.linspace(bounds[2] + 2, bounds[3] - 2, 7)
        lines = simple.TrivialProducer()
        lines.GetClientSideObject().SetOutput(fibers_along_x(bounds, ys))
        probe = simple.ResampleWithDataset(SourceDataArrays=phantom, DestinationMesh=lines)
        curl = simple.DTISpiralCurl(Input=probe, Tensors=["POINTS", "Tensors"],
                                    Amplitude=amplitude, Frequency=frequency, RandomSeed=1,
                                    ComputeDisplacement=1)
        start = time.perf_counter()
        curl.UpdatePipeline()
        seconds = time.perf_counter() - start
        data = servermanager.Fetch(curl)
        d = vtk_to_numpy(data.GetPointData().GetArray("Displacement"))
        rows.append(("Fig. 4%s spiral curls" % title[:3], data.GetNumberOfPoints(), seconds,
                     "max |d| %.2f mm (A = %.1f), max |d_z| %.2f mm"
                     % (np.max(np.linalg.norm(d, axis=1)), amplitude, np.max(np.abs(d[:, 2])))))

        view = simple.CreateView("RenderView")
        view.ViewSize = [600, 600]
        view.CameraParallelProjection = 0
        view.OrientationAxesVisibility = 1
        view.Background = [1, 1, 1]
        view.UseColorPaletteForBackground = 0
        display = simple.Show(curl, view)
        display.ColorArrayName = ["POINTS", ""]
        display.AmbientColor = display.DiffuseColor = [0.1, 0.25, 0.6]
        display.LineWidth = 2.0
        display.RenderLinesAsTubes = 1
        text = simple.Text(Text=title)
        text_display = simple.Show(text, view)
        text_display.Color = [0, 0, 0]
        text_display.WindowLocation = "Upper Center"
        view.CameraFocalPoint = [0, 0, 0]
        view.CameraPosition = direction
        view.CameraViewUp = up
        simple.ResetCamera(view)
        path = os.path.join(output_dir, "fig4-curl-%d.png" % pattern)
        simple.SaveScreenshot(path, view, ImageResolution=[600, 600])
        simple.Delete(view)
        panels.append(path)
    return rows, [stitch(panels, os.path.join(output_dir, "fig4-curls.png"))]


if __name__ == "__main__":
    import argparse

    from paraview import simple

    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--output-dir", default="demo-output")
    args, _ = parser.parse_known_args()
    os.makedirs(args.output_dir, exist_ok=True)
    simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
    summary, pictures = fig4_curls(simple, args.output_dir)
    for row in summary:
        print("%-32s %10d %10.3f  %s" % row)
    print("\n".join(pictures))
