"""The main job on the embedded default data: DTI Phantom -> DTI Tensor Measures -> pictures.

Run by scripts/demo.sh as
    pvpython --dr scripts/demo.py --plugin <DTIFibers.so> --output-dir <dir>
It writes PNG pictures into the output folder and prints a short summary: the pipeline's
stages on the phantom and on SlicerDMRI's helix, then the example scripts of
scripts/examples/ (the paper's Figs. 1, 2, 4, 5, 6 and the user guide's workflow), run in this
process as their tests run them, their pictures in <output-dir>/examples.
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

# 2b. Fiber tracking (paper section 3.1, Fig. 5): seed the middle slice of the brain-like
# phantom, RK4 along e1, FA stop 0.2; fibers coloured by FA.
track = simple.DTIFiberTracking(Input=brain, SeedingMode="Slice", MaximumLength=30.0)
start = time.perf_counter()
fibers = servermanager.Fetch(track)
seconds = time.perf_counter() - start
ends = vtk_to_numpy(fibers.GetCellData().GetArray("TerminationReason")).ravel()
names = [fibers.GetFieldData().GetAbstractArray("TerminationReasonNames").GetValue(i)
         for i in range(9)]
common = ", ".join("%s %d" % (names[v], np.sum(ends == v)) for v in np.argsort(-np.bincount(ends, minlength=9))[:3])
rows.append(("Fiber tracking, slice seeds", fibers.GetNumberOfPoints(), seconds,
             "%d fibers from %d seeds; ends: %s" % (fibers.GetNumberOfCells(),
             fibers.GetFieldData().GetArray("NumberOfSeeds").GetValue(0), common)))


def save_lines(source, file_name, camera_position, focal_point=(0, 0, 0), tangent=True,
               line_width=2):
    """A picture of `source` as Illuminated Shadowed Lines (lit by Eqs. 2-4, id shadow map),
    coloured by the local tangent (paper Fig. 2) or solid; returns its path."""
    view = simple.CreateView("RenderView")
    view.ViewSize = [1000, 800]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.08, 0.08, 0.1]
    display = simple.Show(source, view)
    display.SetRepresentationType("Illuminated Shadowed Lines")
    display.ColorArrayName = ["POINTS", ""]
    display.LineWidth, display.Ambient, display.Diffuse = line_width, 0.15, 0.75
    display.Specular, display.SpecularPower = 0.4, 20
    display.TangentColoring, display.EnableShadows = 1 if tangent else 0, 1
    display.ShadowMapSize, display.ShadowStrength = 4096, 0.7
    view.CameraPosition, view.CameraFocalPoint = list(camera_position), list(focal_point)
    view.CameraViewUp = [0, 1, 0]
    simple.ResetCamera(view)  # keep the direction, frame the data
    path = os.path.join(args.output_dir, file_name)
    simple.SaveScreenshot(path, view, ImageResolution=[1000, 800])
    simple.Delete(view)
    return path


# The paper's Fig. 5: short fibers from every voxel of one slice, lit and shadowed.
pictures.append(save_lines(track, "fibers-slice-seeds.png", (60, -90, 160)))

# 3. Illuminated Shadowed Lines (paper section 4): a bundle of helices, lit by Eqs. 2-4 and
# shadowed by the id shadow map, coloured by the local tangent (Fig. 2).
helices = simple.ProgrammableSource(OutputDataSetType="vtkPolyData", Script="""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
fibers, points = 60, 161
rng = np.random.default_rng(3)
t = np.linspace(0, 3 * np.pi, points)
r = 6 + 2.0 * (rng.random(fibers) - 0.5)
dz = 3 * (rng.random(fibers) - 0.5)
ph = 0.4 * (rng.random(fibers) - 0.5)
xyz = np.stack([r[:, None] * np.cos(t + ph[:, None]), r[:, None] * np.sin(t + ph[:, None]),
                1.5 * t + dz[:, None]], axis=2).reshape(-1, 3)
pts = vtkPoints(); pts.SetData(numpy_to_vtk(np.ascontiguousarray(xyz), deep=1))
cells = vtkCellArray()
cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, fibers * points + 1, points, dtype=np.int64), deep=1),
              numpy_to_vtkIdTypeArray(np.arange(fibers * points, dtype=np.int64), deep=1))
out = self.GetPolyDataOutput(); out.SetPoints(pts); out.SetLines(cells)
""")
lines_view = simple.CreateView("RenderView")
lines_view.ViewSize = [800, 800]
lines_view.OrientationAxesVisibility = 0
lines_view.UseColorPaletteForBackground = 0
lines_view.Background = [0.08, 0.08, 0.1]
lines = simple.Show(helices, lines_view)
lines.SetRepresentationType("Illuminated Shadowed Lines")
lines.ColorArrayName = ["POINTS", ""]
lines.LineWidth, lines.Ambient, lines.Diffuse, lines.Specular = 3, 0.15, 0.75, 0.4
lines.SpecularPower, lines.TangentColoring, lines.EnableShadows = 20, 1, 1
lines.ShadowMapSize, lines.ShadowStrength = 4096, 0.7
lines_view.CameraPosition, lines_view.CameraFocalPoint = [32, -30, 34], [0, 0, 7]
lines_view.CameraViewUp = [0, 0, 1]
start = time.perf_counter()
path = os.path.join(args.output_dir, "illuminated-shadowed-lines.png")
simple.SaveScreenshot(path, lines_view, ImageResolution=[800, 800])
lines.UpdatePropertyInformation()
rows.append(("Illuminated shadowed lines", 60 * 161, time.perf_counter() - start,
             "%d segments lit + shadowed, %d shadow map(s) of 4096^2 drawn"
             % (60 * 160, lines.GetProperty("ShadowMapRenderCount").GetData())))
pictures.append(path)
simple.Delete(lines_view)

# 4. Spiral curls (paper section 5): Fig. 4(a)-(c) on fibers through the phantoms.
import demo_curls  # noqa: E402  (scripts/demo_curls.py)
curl_rows, curl_pictures = demo_curls.fig4_curls(simple, args.output_dir)
rows += curl_rows
pictures += curl_pictures

# 5. Real data: SlicerDMRI's helix (DTI NRRD, measurement frame) -> measures -> tracking.
import demo_nrrd  # noqa: E402  (scripts/demo_nrrd.py)
nrrd_rows, nrrd_pictures = demo_nrrd.helix_stage(simple, args.output_dir)
rows += nrrd_rows
pictures += nrrd_pictures

# 6. The whole chain on the default data (the paper's Fig. 6): phantom, tracking from a few
# seeds, spiral curls showing e2, e3 and the eigenvalues, Illuminated Shadowed Lines.
chain_phantom = simple.DTIPhantom(Pattern="Fig. 4(a): Linear to Planar", Dimensions=[48, 32, 8],
                                  MinimumLinearity=0.1)
seeds = simple.Line(Point1=[-46, -30, 0], Point2=[-46, 30, 0], Resolution=11)
chain_fibers = simple.DTIFiberTracking(Input=chain_phantom, SeedSource=seeds,
                                       TrackingDirection="Forward", StoppingThreshold=0.05)
curls = simple.DTISpiralCurl(Input=chain_fibers, Amplitude=3.0, Frequency=1.2)
start = time.perf_counter()
curl_data = servermanager.Fetch(curls)
rows.append(("Phantom > tracking > curls", curl_data.GetNumberOfPoints(),
             time.perf_counter() - start, "%d fibers curled, %d curl vertices"
             % (curl_data.GetNumberOfCells(), curl_data.GetNumberOfPoints())))
pictures.append(save_lines(curls, "pipeline-curls.png", (30, -70, 150), line_width=3))

# 7. The example scripts (docs/examples.md, docs/user-guide.md), each in a fresh session.
import glob  # noqa: E402
import runpy  # noqa: E402
import sys  # noqa: E402

examples_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "examples")
examples_out = os.path.join(args.output_dir, "examples")
for script in sorted(glob.glob(os.path.join(examples_dir, "*.py"))):
    simple.ResetSession()
    simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
    before = set(glob.glob(os.path.join(examples_out, "*.png")))
    start = time.perf_counter()
    sys.argv = [script, "--plugin", args.plugin, "--output-dir", examples_out]
    runpy.run_path(script, run_name="__main__")
    written = sorted(set(glob.glob(os.path.join(examples_out, "*.png"))) - before)
    rows.append(("example " + os.path.splitext(os.path.basename(script))[0], None,
                 time.perf_counter() - start, "%d picture(s)" % len(written)))
    pictures += written

print()
print("DTIFibers demo (%s)" % time.strftime("%Y-%m-%d %H:%M"))
print("%-32s %10s %10s  %s" % ("stage", "points", "seconds", "result"))
for name, points, seconds, result in rows:
    print("%-32s %10s %10.3f  %s" % (name, "-" if points is None else points, seconds, result))
print("pictures:")
for p in pictures:
    print("  " + p)
