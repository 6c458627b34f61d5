"""Illuminated Shadowed Lines keep ParaView's coincident-topology offset for lines (the mapper
applies it to the vertices instead of gl_FragDepth, docs/rendering.md): a grid of lines lying
slightly *behind* an opaque plane, by a third of the offset, is drawn in front of it; with
coincident-topology resolution switched off the plane hides it. So the offset is there, has its
size and its sign."""
import numpy as np
from paraview import simple
from vtkmodules.vtkRenderingCore import vtkMapper

import dtitest
import linetest
from dtitest import check

dtitest.load_plugin()
view = simple.CreateView("RenderView")
view.ViewSize = [300, 300]
view.OrientationAxesVisibility = 0
view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [0, 0, 5], [0, 0, 0], [0, 1, 0]
plane = simple.Plane(Origin=[-1, -1, 0], Point1=[1, -1, 0], Point2=[-1, 1, 0])
plane_display = simple.Show(plane, view)
plane_display.AmbientColor = plane_display.DiffuseColor = [1, 0, 0]
simple.ResetCamera(view)
simple.Render(view)
near, far = view.GetActiveCamera().GetClippingRange()
distance = 5.0
# Window depth z_w = f/(f-n) (1 - n/d) along the view axis: dz_w/dd = f n / ((f - n) d^2).
# ParaView's line offset is -4 units of 1/65000 of window depth toward the camera.
slope = far * near / ((far - near) * distance ** 2)
behind = (4.0 / 65000.0) / 3.0 / slope
grid = simple.Plane(Origin=[-0.8, -0.8, -behind], Point1=[0.8, -0.8, -behind],
                    Point2=[-0.8, 0.8, -behind], XResolution=8, YResolution=8)
lines = simple.Show(simple.ExtractEdges(Input=grid), view)
lines.SetRepresentationType("Illuminated Shadowed Lines")
lines.ColorArrayName = ["POINTS", ""]
lines.AmbientColor = lines.DiffuseColor = [0, 1, 0]
lines.LineLighting = 0
lines.LineWidth = 3


def green_pixels(name):
    rgb = linetest.capture(view, name).reshape(-1, 3) * 255.0
    return int(np.sum((rgb[:, 1] > 100) & (rgb[:, 0] < 80)))


with_offset = green_pixels("IlluminatedLinesCoincident_offset")
mode = vtkMapper.GetResolveCoincidentTopology()
vtkMapper.SetResolveCoincidentTopologyToOff()
lines.LineWidth = 2  # a property change rebuilds the shaders without the offset
lines.LineWidth = 3
without_offset = green_pixels("IlluminatedLinesCoincident_off")
vtkMapper.SetResolveCoincidentTopology(mode)
print("lines %.2e behind the plane: %d line pixels with the offset, %d without"
      % (behind, with_offset, without_offset))
check(with_offset > 1500, "with the coincident offset the lines show (%d pixels)" % with_offset)
check(without_offset < with_offset / 20,
      "without it the plane hides them (%d pixels): the offset is what lifts them"
      % without_offset)
simple.Delete(view)
dtitest.finish()
