"""The scene of TestIlluminatedLinesRanks, run by it under `mpiexec -n N pvbatch --symmetric`:
the far and near lines of TestIlluminatedLinesShadows (a line along x, a line along y 5 mm
above it, 6 px wide, light 30 degrees from the view axis), the far line on rank 0 and the near
line on the last rank (both on one rank when there is one), shown as Illuminated Shadowed Lines
with shadows; rank 0 saves the picture to the path given.

    pvbatch --symmetric illuminated_lines_ranks.py <DTIFibers.so> <picture.png>
"""
import sys

from paraview import simple

PLUGIN, PICTURE = sys.argv[1], sys.argv[2]
simple.LoadPlugin(PLUGIN, remote=False, ns=vars(simple))

SCRIPT = """
import numpy as _np
from vtkmodules.vtkCommonCore import vtkPoints as _vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray as _vtkCellArray
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as _sddp
_info = self.GetOutputInformation(0)
_piece = _info.Get(_sddp.UPDATE_PIECE_NUMBER())
_pieces = _info.Get(_sddp.UPDATE_NUMBER_OF_PIECES())
_lines = []
if _piece == 0:
    _lines.append(_np.linspace((-10, 0, 0), (10, 0, 0), 401))      # the far line
if _piece == _pieces - 1:
    _lines.append(_np.linspace((0, -10, 5), (0, 10, 5), 401))      # the near line, 5 above
# Off screen, on every rank: each rank's bounds then cover the view (IceT draws only inside a
# rank's projected bounds, and a rank's flat bounds would crop its wide lines).
_lines.append(_np.linspace((-30, -30, 0), (-29, -30, 0), 2))
_lines.append(_np.linspace((30, 30, 5), (29, 30, 5), 2))
_pts = _vtkPoints(); _cells = _vtkCellArray()
for _f in _lines:
    _cells.InsertNextCell(len(_f))
    for _p in _f:
        _cells.InsertCellPoint(_pts.InsertNextPoint(*_p))
_out = self.GetPolyDataOutput(); _out.SetPoints(_pts); _out.SetLines(_cells)
"""
lines_source = simple.ProgrammableSource(OutputDataSetType="vtkPolyData", Script=SCRIPT)
simple._DisableFirstRenderCameraReset()
lines_view = simple.CreateView("RenderView")
lines_view.ViewSize = [600, 600]
lines_view.OrientationAxesVisibility = 0
lines_view.UseColorPaletteForBackground = 0
lines_view.Background = [0, 0, 0]
lines_view.CameraParallelProjection = 1
lines_view.UseFXAA = 0
lines_view.CameraPosition = [0, 0, 100]
lines_view.CameraFocalPoint = [0, 0, 0]
lines_view.CameraViewUp = [0, 1, 0]
lines_view.CameraParallelScale = 12.0
d = simple.Show(lines_source, lines_view)
d.SetRepresentationType("Illuminated Shadowed Lines")
d.ColorArrayName = ["POINTS", ""]
d.AmbientColor = d.DiffuseColor = [1, 1, 1]
d.LineWidth, d.Ambient, d.Diffuse, d.Specular = 6, 0.2, 0.8, 0.0
d.EnableShadows, d.ShadowStrength, d.ShadowMapSize = 1, 1.0, 2048
d.LightMode, d.LightDirection = "Fixed in World", [0.5, 0, 0.8660254]
simple.Render(lines_view)
simple.SaveScreenshot(PICTURE, lines_view, ImageResolution=[600, 600], TransparentBackground=0)
simple.Delete(lines_view)
