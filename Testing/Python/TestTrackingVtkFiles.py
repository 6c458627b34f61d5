"""A tensor volume saved as a VTK file (legacy .vtk with TENSORS, XML .vti) and opened again with
File > Open (OpenDataFile) tracks exactly like the volume itself: the workflow's "or a VTK
tensor file" entry. Also: a 6-component symmetric array (the other tensor layout the filters
accept) from a .vti file gives the same fibers.

The .vti files are written with inline binary data (DataMode Binary), not ParaView's default
appended raw data: Debian 12's security-updated expat (2.5.0-1+deb12u*, with 2.6's "reparse
deferral") makes ParaView 5.11's XML readers reject appended data ("not well-formed (invalid
token)"; VTK issue 19258, fixed in VTK 9.3.1). docs/user-guide.md tells users."""
import os

import numpy as np
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy

import dtitest
from dtitest import check

dtitest.load_plugin()
out = os.path.join(dtitest.args().output_dir, "TrackingVtkFiles")
os.makedirs(out, exist_ok=True)

phantom = simple.DTIPhantom(Pattern="Helix", Dimensions=[24, 24, 12])
direct = dtitest.fetch(simple.DTIFiberTracking(Input=phantom, StepSize=0.5))
reference = vtk_to_numpy(direct.GetPoints().GetData())
check(direct.GetNumberOfCells() > 50, "%d fibers tracked on the phantom itself"
      % direct.GetNumberOfCells())


def track_file(path, **tracking):
    reader = simple.OpenDataFile(path)
    check(reader is not None, "ParaView opens %s" % os.path.basename(path))
    fibers = dtitest.fetch(simple.DTIFiberTracking(Input=reader, StepSize=0.5, **tracking))
    return fibers


for name, options in (("phantom.vtk", {}), ("phantom.vti", {"DataMode": "Binary"})):
    path = os.path.join(out, name)
    simple.SaveData(path, proxy=phantom, **options)
    fibers = track_file(path)
    points = vtk_to_numpy(fibers.GetPoints().GetData())
    check(fibers.GetNumberOfCells() == direct.GetNumberOfCells() and points.shape == reference.shape,
          "%s: the same %d fibers and %d points" % (name, fibers.GetNumberOfCells(), len(points)))
    err = np.abs(points - reference).max()
    # Both files hold the doubles in binary: equal up to nothing (1e-4 would allow ASCII files).
    check(err < 1e-4, "%s: fiber points agree with the phantom's to %.1e mm" % (name, err))

# 6 components (xx, yy, zz, xy, yz, xz: VTK's symmetric order) in a .vti, built with numpy.
image = dtitest.fetch(phantom)
t = vtk_to_numpy(image.GetPointData().GetArray("Tensors")).reshape(-1, 3, 3)
sym = np.stack([t[:, 0, 0], t[:, 1, 1], t[:, 2, 2], t[:, 0, 1], t[:, 1, 2], t[:, 0, 2]], axis=1)
from vtkmodules.util.numpy_support import numpy_to_vtk  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter  # noqa: E402
arr = numpy_to_vtk(np.ascontiguousarray(sym), deep=1)
arr.SetName("Tensors6")
copy = image.NewInstance()
copy.ShallowCopy(image)
copy.GetPointData().Initialize()
copy.GetPointData().AddArray(arr)
w = vtkXMLImageDataWriter()
w.SetFileName(os.path.join(out, "phantom6.vti"))
w.SetInputData(copy)
w.SetDataModeToBinary()
w.Write()
fibers = track_file(os.path.join(out, "phantom6.vti"), Tensors=["POINTS", "Tensors6"])
points = vtk_to_numpy(fibers.GetPoints().GetData())
check(points.shape == reference.shape and np.abs(points - reference).max() < 1e-9,
      "6-component tensors from a .vti: the same %d fibers, points equal to 1e-9 mm"
      % fibers.GetNumberOfCells())
dtitest.finish()
