"""Helpers of the DTI Tract Profile tests: fibers in and out of ParaView, the profile's table,
and the same profile by DIPY 1.6 (dipy.stats.analysis.afq_profile and gaussian_weights)."""
import numpy as np

from dipy.stats.analysis import afq_profile, gaussian_weights
from dipy.tracking.streamline import (Streamlines, orient_by_streamline, set_number_of_points,
                                      values_from_volume)
from paraview import servermanager, simple
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

COLUMNS = ("Node", "Position", "Mean", "StandardDeviation", "Median", "Percentile5",
           "Percentile95", "FiberCount")


def fibers_of(polydata):
    """The polylines of a vtkPolyData as a list of (n, 3) float64 arrays."""
    points = vtk_to_numpy(polydata.GetPoints().GetData()).astype(float)
    offsets = vtk_to_numpy(polydata.GetLines().GetOffsetsArray())
    ids = vtk_to_numpy(polydata.GetLines().GetConnectivityArray())
    return [points[ids[offsets[i]:offsets[i + 1]]] for i in range(len(offsets) - 1)]


def polydata_of(fibers, arrays=None):
    """A vtkPolyData of polylines (list of (n, 3) arrays) with point arrays {name: list of
    per-fiber value arrays (n,) or (n, c)}."""
    data = vtkPolyData()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    xyz = np.concatenate([np.asarray(f, dtype=float).reshape(-1, 3) for f in fibers]) \
        if fibers else np.zeros((0, 3))
    points.SetData(numpy_to_vtk(np.ascontiguousarray(xyz), deep=1))
    data.SetPoints(points)
    lines = vtkCellArray()
    start = 0
    for f in fibers:
        n = len(f)
        lines.InsertNextCell(n)
        for i in range(n):
            lines.InsertCellPoint(start + i)
        start += n
    data.SetLines(lines)
    for name, values in (arrays or {}).items():
        array = numpy_to_vtk(np.ascontiguousarray(np.concatenate(values), dtype=float), deep=1)
        array.SetName(name)
        data.GetPointData().AddArray(array)
    return data


def producer(polydata):
    """A source proxy that outputs `polydata`."""
    source = simple.PVTrivialProducer()
    source.GetClientSideObject().SetOutput(polydata)
    return source


def table(profile):
    """The profile's table (output port 0) as {column: numpy array}."""
    profile.UpdatePipeline()
    t = servermanager.Fetch(profile)
    return {name: vtk_to_numpy(t.GetColumnByName(name)).astype(float) for name in COLUMNS
            if t.GetColumnByName(name) is not None}


def core_fiber(profile):
    """The core fiber (output port 1) as a vtkPolyData."""
    profile.UpdatePipeline()
    return servermanager.Fetch(profile, idx=1)


def field_value(profile, name):
    t = servermanager.Fetch(profile)
    return t.GetFieldData().GetAbstractArray(name).GetValue(0)


def sample(volume, affine, fibers):
    """DIPY's trilinear sampling of `volume` (voxel space, affine to world) at each fiber's
    own points: what a point array on the fibers probed from that volume holds."""
    return [np.asarray(v, dtype=float)
            for v in values_from_volume(volume, Streamlines(fibers), affine)]


def dipy_profile(volume, affine, fibers, n_points=100):
    """DIPY 1.6 on the bundle: afq_profile oriented by the first fiber and weighted by
    gaussian_weights, plus its oriented bundle, weights and node values for the other
    statistics."""
    bundle = Streamlines([np.asarray(f, dtype=float) for f in fibers])
    mean = afq_profile(volume, bundle, affine, n_points=n_points, orient_by=bundle[0],
                       weights=gaussian_weights)
    oriented = orient_by_streamline(bundle, bundle[0])
    weights = gaussian_weights(oriented, n_points=n_points)
    nodes = set_number_of_points(oriented, n_points)
    values = np.array(values_from_volume(volume, nodes, affine))
    return dict(mean=mean, oriented=oriented, weights=weights, values=values,
                nodes=np.array([np.asarray(s) for s in nodes]))


def along_fiber(oriented, point_values, flips, n_points=100):
    """Our sampling written with numpy: each oriented DIPY fiber's point values interpolated
    linearly in arc length at the resampled nodes (`flips[i]`: fiber i was reversed)."""
    out = []
    for fiber, values, flip in zip(oriented, point_values, flips):
        values = values[::-1] if flip else values
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(fiber, axis=0), axis=1))])
        out.append(np.interp(np.linspace(0.0, arc[-1], n_points), arc, values))
    return np.array(out)


def flips_of(fibers, oriented):
    """Which fibers DIPY's orient_by_streamline reversed."""
    return [not np.array_equal(np.asarray(a), np.asarray(b)) for a, b in zip(fibers, oriented)]


def weighted_statistics(values, weights):
    """The table's statistics from node values (fibers, nodes) and weights, with numpy."""
    mean = np.average(values, weights=weights, axis=0)
    std = np.sqrt(np.average((values - mean) ** 2, weights=weights, axis=0))
    return dict(Mean=mean, StandardDeviation=std, Median=np.median(values, axis=0),
                Percentile5=np.percentile(values, 5, axis=0),
                Percentile95=np.percentile(values, 95, axis=0))


def image_volume(image, name):
    """A point array of a vtkImageData as a DIPY volume (x, y, z) and its voxel-to-world
    affine (axis-aligned: origin and spacing)."""
    nx, ny, nz = image.GetDimensions()
    values = vtk_to_numpy(image.GetPointData().GetArray(name)).astype(float)
    volume = values.reshape(nz, ny, nx).transpose(2, 1, 0).copy()
    affine = np.diag(list(image.GetSpacing()) + [1.0])
    affine[:3, 3] = image.GetOrigin()
    return volume, affine


def linear_volume(shape, affine, gradient, offset):
    """A volume whose value at every voxel is gradient . world position + offset: trilinear
    interpolation of it is exact inside the voxel-centre box."""
    i, j, k = np.meshgrid(*[np.arange(n) for n in shape], indexing="ij")
    voxels = np.stack([i, j, k, np.ones_like(i)], axis=-1).astype(float)
    world = voxels @ affine.T
    return world[..., :3] @ np.asarray(gradient, dtype=float) + offset


def inside_voxel_box(fiber, affine, shape):
    """True when every point of the fiber lies in the box of voxel centres [0, n - 1]."""
    voxels = (np.c_[fiber, np.ones(len(fiber))] @ np.linalg.inv(affine).T)[:, :3]
    return bool(np.all(voxels >= 0.0) and np.all(voxels <= np.asarray(shape) - 1.0))
