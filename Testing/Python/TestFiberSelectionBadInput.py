"""DTI Fiber Selection on bad input: empty input, no lines, NaN points, a label image without
scalars or with several components, bad label values, labels without an image, bad regions.
Never a crash or a silent wrong answer: an error that says what is wrong, or a warning and the
documented result."""
import numpy as np

import dtitest
from paraview import servermanager
import selectiontest as st
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData

simple = dtitest.load_plugin()


def run(selection):
    """(output, log text) of a fresh update."""
    with dtitest.CapturedErrors() as log:
        selection.MarkModified(selection)
        out = dtitest.fetch(selection)
    return out, log.text


def straight_fibers():
    rows = [np.stack([np.arange(5.0), np.full(5, y), np.zeros(5)], axis=1) for y in range(4)]
    points = np.concatenate(rows)
    offsets = np.concatenate([[0], np.cumsum([len(r) for r in rows])])
    return points, offsets


def test_empty():
    selection = simple.DTIFiberSelection(Input=st.producer(vtkPolyData()), IncludeRegion="Box")
    out, log = run(selection)
    dtitest.check(out.GetNumberOfPoints() == 0 and out.GetNumberOfCells() == 0 and log == "",
                  "empty input: empty output, no message")
    dtitest.check(st.counts(out) == (0, 0), "empty input: SelectedCount 0, RejectedCount 0")
    simple.Delete(selection)


def test_no_lines():
    sphere = simple.Sphere()  # polygons only
    selection = simple.DTIFiberSelection(Input=sphere)
    out, log = run(selection)
    dtitest.check(out.GetNumberOfCells() == 0 and "not fibers" in log and "ERR" not in log,
                  "polygons only: empty output and a warning (%s)" % log.strip()[-90:])
    # Lines and polygons together: the lines are selected, the polygons left out.
    points, offsets = straight_fibers()
    data = st.polydata(points, offsets)
    merged = simple.AppendGeometry(Input=[st.producer(data), simple.Sphere()])
    selection = simple.DTIFiberSelection(Input=merged)
    out, log = run(selection)
    dtitest.check(out.GetNumberOfLines() == 4 and out.GetNumberOfPolys() == 0 and
                  "not fibers" in log, "lines and polygons: the 4 lines kept, polygons dropped")


def test_nan_points():
    points, offsets = straight_fibers()
    points[2] = np.nan  # fiber 0, its third point
    points[7] = [np.inf, 0, 0]  # fiber 1
    selection = simple.DTIFiberSelection(Input=st.producer(st.polydata(points, offsets)),
                                         IncludeRegion="Box")
    selection.IncludeRegion.Position = [1.5, -1, -1]
    selection.IncludeRegion.Length = [1, 10, 2]  # x in [1.5, 2.5]: only point 2 of each fiber
    out, log = run(selection)
    dtitest.check(st.counts(out) == (2, 2) and log == "",
                  "NaN and Inf points meet nothing: fibers 2 and 3 selected, no message")
    selection.IncludeRegion = "None"
    out, log = run(selection)
    dtitest.check(st.counts(out) == (4, 0), "no region: every fiber kept, NaN ones included")
    simple.Delete(selection)


def image(scalars=True, components=1):
    data = vtkImageData()
    data.SetDimensions(4, 4, 4)
    if scalars:
        values = np.ones((64, components), dtype=np.uint8)
        array = numpy_to_vtk(values if components > 1 else values.ravel(), deep=1)
        array.SetName("Labels")
        data.GetPointData().SetScalars(array)
    return data


def test_labels():
    points, offsets = straight_fibers()
    fibers = st.producer(st.polydata(points, offsets))
    selection = simple.DTIFiberSelection(Input=fibers, IncludeLabels=[1])
    out, log = run(selection)
    dtitest.check("no label image is connected" in log and out.GetNumberOfCells() == 0,
                  "labels without a label image: an error")
    selection.Labels = st.producer(image(scalars=False))
    out, log = run(selection)
    dtitest.check("no point scalars" in log, "label image without scalars: an error")
    selection.Labels = st.producer(image(components=3))
    out, log = run(selection)
    dtitest.check("components, expected 1" in log, "label image of 3 components: an error")
    selection.Labels = st.producer(image())
    selection.IncludeLabels = [float("nan")]
    out, log = run(selection)
    dtitest.check("not finite" in log, "a NaN label value: an error")
    selection.IncludeLabels = [5]
    out, log = run(selection)
    dtitest.check("No voxel" in log and "5" in log and st.counts(out) == (0, 4),
                  "a label no voxel has: a warning, nothing selected")
    selection.IncludeLabels = [1]
    out, log = run(selection)
    dtitest.check(log == "" and st.counts(out) == (4, 0), "label 1 everywhere: all selected")
    selection.IncludeLabels = []
    out, log = run(selection)
    dtitest.check("not used" in log and st.counts(out) == (4, 0),
                  "a label image and no labels: a warning, every fiber kept")
    selection.IncludeLabels = list(range(65))
    out, log = run(selection)
    dtitest.check("64" in log and "ERR" in log, "65 include labels: more than the 64 include regions, an error")
    simple.Delete(selection)


def test_bad_regions():
    points, offsets = straight_fibers()
    selection = simple.DTIFiberSelection(Input=st.producer(st.polydata(points, offsets)),
                                         IncludeRegion="Sphere")
    selection.IncludeRegion.Radius = -1
    out, log = run(selection)
    dtitest.check("radius" in log and "include region" in log and out.GetNumberOfCells() == 0,
                  "a negative sphere radius: an error naming the include region")
    selection.IncludeRegion = "Plane"
    selection.IncludeRegion.Normal = [0, 0, 0]
    out, log = run(selection)
    dtitest.check("normal" in log, "a zero plane normal: an error")
    selection.IncludeRegion = "Box"
    selection.IncludeRegion.Length = [0, 1, 1]
    out, log = run(selection)
    dtitest.check("singular" in log, "a box of zero length: an error (singular transform)")
    selection.IncludeRegion = "Sphere"
    selection.IncludeRegion.Center = [float("nan"), 0, 0]
    out, log = run(selection)
    dtitest.check("not finite" in log, "a NaN sphere centre: an error")
    # pvpython can set any implicit function, not only those the panel offers.
    selection.IncludeRegion = servermanager.implicit_functions.PerlinNoise()
    out, log = run(selection)
    dtitest.check("vtkPerlinNoise is not supported" in log and out.GetNumberOfCells() == 0,
                  "an implicit function that is not a Box, Sphere, Plane or Cylinder: an error")
    simple.Delete(selection)


test_empty()
test_no_lines()
test_nan_points()
test_labels()
test_bad_regions()
dtitest.finish()
