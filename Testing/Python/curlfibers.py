"""Fibers for the DTI Spiral Curl tests, benchmarks and the demo: polylines from numpy arrays;
straight polylines along x through a DTI Phantom, with the phantom's tensors probed at their
vertices (ParaView's Resample With Dataset, i.e. vtkProbeFilter: trilinear interpolation of the
tensor entries); the fibers DTI Fiber Tracking gives on SlicerDMRI's helix."""
import os

import numpy as np

from paraview import simple
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData


def polylines(fibers, point_arrays=None, cell_arrays=None):
    """vtkPolyData with one polyline per (n, 3) array in `fibers`; optional point and cell arrays
    given as {name: numpy array}."""
    points = np.concatenate([np.asarray(f, dtype=float).reshape(-1, 3) for f in fibers])
    counts = np.array([len(f) for f in fibers])
    offsets = np.concatenate([[0], np.cumsum(counts)])
    data = vtkPolyData()
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_to_vtk(points, deep=1))
    data.SetPoints(vtk_points)
    lines = vtkCellArray()
    lines.SetData(numpy_to_vtkIdTypeArray(offsets.astype(np.int64), deep=1),
                  numpy_to_vtkIdTypeArray(np.arange(len(points), dtype=np.int64), deep=1))
    data.SetLines(lines)
    for attributes, arrays in ((data.GetPointData(), point_arrays), (data.GetCellData(), cell_arrays)):
        for name, values in (arrays or {}).items():
            array = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
            array.SetName(name)
            attributes.AddArray(array)
    return data


def producer(data):
    """A pipeline source that outputs `data`."""
    source = simple.TrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    return source


def rows_along_x(phantom_data, rows, step=0.5, z=0.0):
    """Straight fibers along x across the phantom's box, one at each y in `rows`."""
    bounds = phantom_data.GetBounds()
    x = np.arange(bounds[0], bounds[1] + 1e-9, step)
    return [np.stack([x, np.full_like(x, y), np.full_like(x, z)], axis=1) for y in rows]


def probed_fibers(phantom, fibers):
    """The fibers with the phantom's 'Tensors' probed at their vertices."""
    lines = producer(polylines(fibers))
    return simple.ResampleWithDataset(SourceDataArrays=phantom, DestinationMesh=lines)


def tracked_helix():
    """Fibers tracked through the helix, with their Tensors, ArcLength and FA point arrays."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "nrrd",
                        "helix-DTI.nhdr")
    reader = simple.DTINrrdReader(FileName=path)
    tracking = simple.DTIFiberTracking(Input=reader, MaskArray="Mask", SeedingMode="Volume",
                                       StepUnit="Millimetres", StepSize=0.5, SeedsPerVoxel=21)
    tracking.UpdatePipeline()
    fibers = vtkPolyData()
    fibers.DeepCopy(tracking.GetClientSideObject().GetOutputDataObject(0))
    fibers.GetCellData().Initialize()
    simple.Delete(tracking)
    simple.Delete(reader)
    return fibers
