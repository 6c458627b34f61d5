"""DTI Fiber Selection against a numpy brute force over every segment (selectiontest.py): the
DTI Phantom's crossing (include one arm, exclude the other), the brain-like phantom's tracts,
the in-vivo .tck, a plane between 2 mm steps, a label image (origin, spacing, direction), the
end region, invert, every array carried over with its type, and the state round trip."""
import os

import numpy as np

import dtitest
import selectiontest as st
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkImageData

simple = dtitest.load_plugin()
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "tractograms")


def crossing():
    phantom = simple.DTIPhantom(Pattern="Crossing")
    tracking = simple.DTIFiberTracking(Input=phantom, ComputeArcLength=1, ComputeTensors=1)
    return tracking, dtitest.fetch(tracking)


def test_crossing_arms(tracking, data):
    points, offsets = st.fibers_of(data)
    first, last = st.first_last(points, offsets)
    along_x = np.abs(last[:, 0] - first[:, 0]) > np.abs(last[:, 1] - first[:, 1])
    dtitest.check(along_x.sum() > 100 and (~along_x).sum() > 100,
                  "the crossing gives fibers in both arms (%d along x, %d along y)"
                  % (along_x.sum(), (~along_x).sum()))
    selection = simple.DTIFiberSelection(Input=tracking)
    # Include a slab across the x arm (x in [18, 19] mm), exclude a slab across the y arm.
    selection.IncludeRegion = "Box"
    selection.IncludeRegion.Position = [18, -40, -40]
    selection.IncludeRegion.Length = [1, 80, 80]
    selection.ExcludeRegion = "Box"
    selection.ExcludeRegion.Position = [-40, 18, -40]
    selection.ExcludeRegion.Length = [80, 1, 80]
    dtitest.fetch(selection)
    keep = (st.reference_box(selection.IncludeRegion, points, offsets)
            & ~st.reference_box(selection.ExcludeRegion, points, offsets))
    st.check_selection("crossing, include x arm, exclude y arm", selection, points, offsets, keep)
    dtitest.check(keep.sum() > 20 and np.all(along_x[keep]),
                  "the %d selected fibers all run along x" % keep.sum())
    selection.IncludeRegion = "None"  # the exclude region alone: the y arm's fibers through it
    dtitest.fetch(selection)
    keep = ~st.reference_box(selection.ExcludeRegion, points, offsets)
    dtitest.check((~keep).sum() > 20 and np.all(~along_x[~keep]),
                  "the exclude box rejects %d fibers, all along y" % (~keep).sum())
    st.check_selection("crossing, exclude y arm", selection, points, offsets, keep)
    selection.IncludeRegion = "Box"
    selection.IncludeRegion.Position = [18, -40, -40]
    selection.IncludeRegion.Length = [1, 80, 80]
    # A rotated box (its transform from Rotation) and an end region.
    selection.ExcludeRegion = "None"
    selection.IncludeRegion.Rotation = [10, 20, 30]
    selection.EndRegion = "Sphere"
    selection.EndRegion.Center = [31, 0, 0]
    selection.EndRegion.Radius = 8
    dtitest.fetch(selection)
    first, last = st.first_last(points, offsets)
    in_end = lambda p: np.sum((p - [31, 0, 0]) ** 2, axis=1) <= 64
    keep = st.reference_box(selection.IncludeRegion, points, offsets) & (in_end(first) | in_end(last))
    st.check_selection("rotated include box and an end sphere", selection, points, offsets, keep)
    selection.InvertSelection = 1
    st.check_selection("the same, inverted", selection, points, offsets, ~keep)
    simple.Delete(selection)


def test_plane_between_steps():
    # Fibers along x with 2 mm steps, vertices at odd x; the plane x = 0 lies between two.
    xs = np.arange(-9.0, 10.0, 2.0)
    rows = []
    for y in np.linspace(-5, 5, 11):
        rows.append(np.stack([xs, np.full_like(xs, y), np.zeros_like(xs)], axis=1))
    rows.append(np.stack([xs[:4], np.zeros(4), np.ones(4)], axis=1))  # stops at x = -3
    points = np.concatenate(rows)
    offsets = np.concatenate([[0], np.cumsum([len(r) for r in rows])])
    source = st.producer(st.polydata(points, offsets))
    selection = simple.DTIFiberSelection(Input=source, IncludeRegion="Plane")
    selection.IncludeRegion.Origin = [0, 0, 0]
    selection.IncludeRegion.Normal = [1, 0.2, 0]
    dtitest.fetch(selection)
    a, b, fiber = st.segments(points, offsets)
    keep = st.per_fiber(st.plane_hits(a, b, np.zeros(3), np.array([1, 0.2, 0])), fiber, len(rows))
    dtitest.check(keep.sum() == 11, "11 fibers cross the plane between their vertices")
    st.check_selection("plane between 2 mm steps", selection, points.astype(np.float32).astype(float),
                       offsets, keep)
    simple.Delete(selection)


def test_brain_like():
    phantom = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[48, 48, 32])
    tracking = simple.DTIFiberTracking(Input=phantom, SeedingMode="Slice", SeedSliceAxis="Z (k)")
    data = dtitest.fetch(tracking)
    points, offsets = st.fibers_of(data)
    selection = simple.DTIFiberSelection(Input=tracking, IncludeRegion="Sphere",
                                         ExcludeRegion="Cylinder")
    bounds = np.array(data.GetBounds())
    centre = 0.5 * (bounds[0::2] + bounds[1::2])
    selection.IncludeRegion.Center = list(centre)
    selection.IncludeRegion.Radius = 10
    selection.ExcludeRegion.Center = list(centre + [4, 0, 0])
    selection.ExcludeRegion.Axis = [0, 0.3, 1]
    selection.ExcludeRegion.Radius = 2
    dtitest.fetch(selection)
    # vtkPVCylinder keeps its axis along y and orients it by its transform.
    cylinder = selection.ExcludeRegion.GetClientSideObject()
    a, b, fiber = st.segments(points, offsets)
    m = st.function_matrix(cylinder)
    axis = np.array(cylinder.GetAxis()) / np.linalg.norm(cylinder.GetAxis())
    centre_local = np.array(cylinder.GetCenter())
    off = lambda p: ((st.apply(m, p) - centre_local)
                     - np.outer((st.apply(m, p) - centre_local) @ axis, axis))
    hits_cyl = st.sphere_hits(off(a), off(b), np.zeros(3), 2.0)
    included = st.per_fiber(st.sphere_hits(a, b, centre, 10.0), fiber, len(offsets) - 1)
    keep = included & ~st.per_fiber(hits_cyl, fiber, len(offsets) - 1)
    dtitest.check(20 < keep.sum() < included.sum(),
                  "brain-like: %d of %d fibers meet the sphere, %d of them miss the cylinder"
                  % (included.sum(), len(keep), keep.sum()))
    st.check_selection("brain-like, include sphere, exclude cylinder", selection, points,
                       offsets, keep)
    simple.Delete(selection)


def test_tck():
    reader = simple.DTITractogramReader(FileName=os.path.join(DATA, "invivo-tensordet.tck"))
    data = dtitest.fetch(reader)
    points, offsets = st.fibers_of(data)
    bounds = np.array(data.GetBounds())
    selection = simple.DTIFiberSelection(Input=reader, IncludeRegion="Box")
    selection.IncludeRegion.Position = list(0.5 * (bounds[0::2] + bounds[1::2]) - 3)
    selection.IncludeRegion.Length = [6, 6, 6]
    dtitest.fetch(selection)
    keep = st.reference_box(selection.IncludeRegion, points, offsets)
    dtitest.check(0 < keep.sum() < len(keep), ".tck: %d of %d streamlines meet the box"
                  % (keep.sum(), len(keep)))
    st.check_selection(".tck, include box", selection, points, offsets, keep)
    simple.Delete(selection)


def label_image():
    """12 x 10 x 8 labels, spacing (2, 3, 1.5), origin (-30, 20, -6), direction: 90 degrees
    about z (index i runs along -y... world = origin + D diag(s) index). Label 1: i in 2..3,
    j in 1..8, all k; label 2: i in 7..8, j in 4..5, all k; 0 elsewhere."""
    labels = np.zeros((8, 10, 12), dtype=np.int16)  # k, j, i
    labels[:, 1:9, 2:4] = 1
    labels[:, 4:6, 7:9] = 2
    image = vtkImageData()
    image.SetDimensions(12, 10, 8)
    image.SetSpacing(2, 3, 1.5)
    image.SetOrigin(-30, 20, -6)
    image.SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1)
    array = numpy_to_vtk(labels.ravel(), deep=1)
    array.SetName("Atlas")
    image.GetPointData().SetScalars(array)
    return image


def label_box(image, i, j, k):
    """The world->index map of the image and the index box of a label block (voxel cubes)."""
    d = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]], dtype=float) @ np.diag(image.GetSpacing())
    m = np.eye(4)
    m[:3, :3] = np.linalg.inv(d)
    m[:3, 3] = -m[:3, :3] @ np.array(image.GetOrigin())
    return m, np.array([i[0], j[0], k[0]]) - 0.5, np.array([i[1], j[1], k[1]]) + 0.5


def test_labels():
    image = label_image()
    # Fibers: random straight segments of 1 mm steps through the image's world box.
    rng = np.random.default_rng(5)
    rows = []
    for _ in range(1500):
        start = rng.uniform([-62, -14, -8], [2, 52, 8])
        step = rng.normal(size=3)
        step /= np.linalg.norm(step)
        rows.append(start + np.arange(rng.integers(2, 40))[:, None] * step)
    points = np.concatenate(rows).astype(np.float32).astype(float)
    offsets = np.concatenate([[0], np.cumsum([len(r) for r in rows])])
    source = st.producer(st.polydata(points, offsets))
    labels = st.producer(image)
    selection = simple.DTIFiberSelection(Input=source, Labels=labels, IncludeLabels=[1],
                                         ExcludeLabels=[2])
    dtitest.fetch(selection)
    a, b, fiber = st.segments(points, offsets)
    hit = {}
    for label, block in ((1, ((2, 3), (1, 8), (0, 7))), (2, ((7, 8), (4, 5), (0, 7)))):
        m, lo, hi = label_box(image, *block)
        hit[label] = st.per_fiber(st.box_hits(st.apply(m, a), st.apply(m, b), lo, hi), fiber,
                                  len(rows))
    keep = hit[1] & ~hit[2]
    dtitest.check(keep.sum() > 20 and hit[2].sum() > 20,
                  "labels: %d fibers meet label 1, %d label 2" % (hit[1].sum(), hit[2].sum()))
    st.check_selection("include label 1, exclude label 2", selection, points, offsets, keep)
    selection.ExcludeLabels = []
    selection.IncludeLabels = [1, 2]  # each of them
    st.check_selection("include labels 1 and 2", selection, points, offsets, hit[1] & hit[2])
    simple.Delete(selection)


def test_arrays_preserved():
    rows = [np.stack([np.arange(n, dtype=float), np.full(n, y), np.zeros(n)], axis=1)
            for n, y in ((5, 0.0), (3, 1.0), (6, 2.0), (4, 3.0))]
    points = np.concatenate(rows)
    offsets = np.concatenate([[0], np.cumsum([len(r) for r in rows])])
    data = st.polydata(points, offsets, dtype=np.float64)
    n = len(points)
    for name, values in (("Short", np.arange(n, dtype=np.int16)),
                         ("Vector", np.arange(3 * n, dtype=np.float64).reshape(n, 3))):
        array = numpy_to_vtk(values, deep=1)
        array.SetName(name)
        data.GetPointData().AddArray(array)
    tag = numpy_to_vtk(np.array([10, 20, 30, 40], dtype=np.uint8), deep=1)
    tag.SetName("Tag")
    data.GetCellData().AddArray(tag)
    names = vtkStringArray()
    names.SetName("Name")
    for s in ("a", "b", "c", "d"):
        names.InsertNextValue(s)
    data.GetCellData().AddArray(names)
    selection = simple.DTIFiberSelection(Input=st.producer(data), IncludeRegion="Sphere")
    selection.IncludeRegion.Center = [1, 1.5, 0]
    selection.IncludeRegion.Radius = 0.6  # fibers 1 and 2 (y = 1 and y = 2) only
    out = dtitest.fetch(selection)
    dtitest.check(out.GetPoints().GetDataType() == data.GetPoints().GetDataType(),
                  "point coordinates keep their type (double)")
    short = out.GetPointData().GetArray("Short")
    dtitest.check(short.GetDataTypeAsString() == "short" and
                  list(vtk_to_numpy(short)) == list(range(5, 14)),
                  "point array Short: type short, values of fibers 1 and 2")
    dtitest.check(np.array_equal(vtk_to_numpy(out.GetPointData().GetArray("Vector")),
                                 np.arange(3 * n).reshape(n, 3)[5:14]), "3-component array")
    dtitest.check(list(vtk_to_numpy(out.GetCellData().GetArray("Tag"))) == [20, 30],
                  "cell array Tag (unsigned char): 20 30")
    name = out.GetCellData().GetAbstractArray("Name")
    dtitest.check([name.GetValue(i) for i in range(2)] == ["b", "c"], "string cell array")
    simple.Delete(selection)


def test_state(tracking):
    # On the tracker's output (a trivial producer's data would not survive the state).
    selection = simple.DTIFiberSelection(Input=tracking)
    selection.IncludeRegion = "Box"
    selection.IncludeRegion.Position = [1, 2, 3]
    selection.IncludeRegion.Length = [4, 5, 6]
    selection.IncludeLabels = [3, 7]
    selection.InvertSelection = 1
    simple.RenameSource("Selection", selection)
    dtitest.check_state_round_trip({"Selection": selection},
                                   os.path.join(dtitest.args().output_dir, "fiber-selection.pvsm"))
    loaded = simple.FindSource("Selection")
    region = loaded.IncludeRegion
    dtitest.check(region.GetXMLName() == "Box" and list(region.Position) == [1, 2, 3]
                  and list(region.Length) == [4, 5, 6],
                  "state round trip: the include Box and its position and length")


tracking, data = crossing()
test_crossing_arms(tracking, data)
test_plane_between_steps()
test_brain_like()
test_tck()
test_labels()
test_arrays_preserved()
test_state(tracking)
dtitest.finish()
