"""Curls and lighting on fibers from a file: the path a user takes with another tool's
tractogram. Fibers tracked through a DTI Phantom are written as .tck and read back with DTI
Tractogram Reader (geometry only, as from any tool); ParaView's own Resample With Dataset puts
the phantom's tensors on them (trilinear, as the tracker interpolates); DTI Spiral Curl and
Illuminated Shadowed Lines then take them with no new filter.

Checked: the resampled tensors equal the tracker's own interpolated tensors at the same points
(to the float32 rounding of the file's coordinates), so the curls made from the file equal the
curls made straight from the tracking output; and the loaded fibers, shown as Illuminated
Shadowed Lines with shadows, cover the view as the tracked ones do."""
import os

import numpy as np

import dtitest
import linetest
from dtitest import check, check_close, point_array
from vtkmodules.util.numpy_support import vtk_to_numpy

simple = dtitest.load_plugin()
out = dtitest.args().output_dir

phantom = simple.DTIPhantom(Pattern=1, Dimensions=[24, 24, 6], Spacing=[1, 1, 1])
tracking = simple.DTIFiberTracking(Input=phantom, SeedingMode=1, SeedSliceAxis=0,
                                   ComputeTensors=1)
tracked = dtitest.fetch(tracking)
check(tracked.GetNumberOfCells() > 50, "%d fibers tracked" % tracked.GetNumberOfCells())

# The file: positions only (float32 RAS mm, as the tracker's default output is float32).
tck = os.path.join(out, "TractogramCurl.tck")
simple.SaveData(tck, proxy=tracking)
reader = simple.DTITractogramReader(FileName=tck)
loaded = dtitest.fetch(reader)
check(loaded.GetNumberOfCells() == tracked.GetNumberOfCells(),
      "%d streamlines read back" % loaded.GetNumberOfCells())
check(loaded.GetPointData().GetArray("Tensors") is None, "the file carries no tensors")
check_close("read-back points = tracked points (float32, .tck)",
            vtk_to_numpy(loaded.GetPoints().GetData()),
            vtk_to_numpy(tracked.GetPoints().GetData()), 0.0)

resampled = simple.ResampleWithDataset(SourceDataArrays=phantom, DestinationMesh=reader)
data = dtitest.fetch(resampled)
valid = point_array(data, "vtkValidPointMask")
check(valid.size == loaded.GetNumberOfPoints() and np.all(valid == 1),
      "every fiber point lies in the volume")
mine = dtitest.tensors33(point_array(data, "Tensors"))
theirs = dtitest.tensors33(point_array(tracked, "Tensors"))
scale = np.max(np.abs(theirs))
# Both trilinear in the same voxels at the same float32 points: they differ only by the
# tracker's float32 tensor output and the order of the sums.
check_close("resampled tensors = tracker's interpolated tensors (relative)",
            mine / scale, theirs / scale, 1e-6)

# The curl of the loaded fibers against the curl of the tracked ones.
params = dict(Amplitude=1.0, Frequency=1.0, RandomPhase=0, ComputeDisplacement=1)
curl_file = simple.DTISpiralCurl(Input=resampled, Tensors=["POINTS", "Tensors"], **params)
curl_tracked = simple.DTISpiralCurl(Input=tracking, Tensors=["POINTS", "Tensors"], **params)
a, b = dtitest.fetch(curl_file), dtitest.fetch(curl_tracked)
check(a.GetNumberOfCells() == b.GetNumberOfCells() and a.GetNumberOfPoints() ==
      b.GetNumberOfPoints(), "curls of the file: %d vertices, as from the tracking output"
      % a.GetNumberOfPoints())
da, db = point_array(a, "Displacement"), point_array(b, "Displacement")
check(np.max(np.linalg.norm(db, axis=1)) > 0.05, "the curls are not flat (planar diffusion)")
check_close("curl displacement from the file = from the tracking output", da, db, 1e-6)

# Illuminated Shadowed Lines on the loaded fibers and on the tracked ones: same coverage.
view = simple.CreateRenderView(ViewSize=[400, 400], OrientationAxesVisibility=0)
coverage = []
for source in (resampled, tracking):
    display = simple.Show(source, view)
    if source is tracking:
        check(display.Representation == "Illuminated Shadowed Lines",
              "the tracking output comes up as Illuminated Shadowed Lines")
    else:  # ParaView's own filter has no hint: the user picks it, as here
        display.SetRepresentationType("Illuminated Shadowed Lines")
    if display.ColorArrayName[1]:  # one colour for both: coverage compares geometry only
        simple.ColorBy(display, None)
    display.EnableShadows = 1
    simple.ResetCamera(view)
    simple.Render(view)
    image = os.path.join(out, "TractogramCurl_%s.png" % source.GetXMLName())
    simple.SaveScreenshot(image, view, ImageResolution=[400, 400])
    from vtkmodules.vtkIOImage import vtkPNGReader
    png = vtkPNGReader()
    png.SetFileName(image)
    png.Update()
    rgb = vtk_to_numpy(png.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
    background = rgb[0]
    coverage.append(np.mean(np.any(rgb != background, axis=1)))
    simple.Hide(source, view)
check(coverage[0] > 0.05, "loaded fibers drawn (%.1f%% of the view)" % (100 * coverage[0]))
check(abs(coverage[0] - coverage[1]) < 0.01 * max(coverage),
      "same coverage as the tracked fibers (%.2f%% vs %.2f%%)"
      % (100 * coverage[0], 100 * coverage[1]))
loaded_display = simple.Show(reader, view)
check(loaded_display.Representation == "Illuminated Shadowed Lines",
      "the reader's output comes up as Illuminated Shadowed Lines")
linetest.finish()  # deletes the view first (Xvfb teardown)
