"""DTI Tract Profile on bad input: no fibers, missing, multi-component and cell arrays (each
error names what is wrong), fibers that cannot be resampled (skipped, counted, the profile of the
rest unchanged), NaN and Inf values (left out per node, statistics 0 and a warning where no
fiber has a value), huge coordinates and values, NumberOfNodes and Orientation out of range
and a NaN orientation point (errors)."""
import numpy as np

import dtitest
import profiletest as pt
from dtitest import CapturedErrors, check, check_close
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

simple = dtitest.load_plugin()
STATISTICS = ("Mean", "StandardDeviation", "Median", "Percentile5", "Percentile95")


def straight(i, n=6):
    x = np.linspace(0.0, 10.0, n)
    return np.c_[x, np.full(n, 0.5 * (i % 3)), np.full(n, 0.5 * (i // 3))]


def run(data, **properties):
    """The profile's table, the core fiber and what VTK printed."""
    with CapturedErrors() as log:
        profile = simple.DTITractProfile(Input=pt.producer(data), **properties)
        table = pt.table(profile)
        core = pt.core_fiber(profile)
    return profile, table, core, log.text


def expect_error(what, data, text, **properties):
    profile, table, core, log = run(data, **properties)
    check("ERR" in log and text in log and not table and core.GetNumberOfPoints() == 0,
          "%s: error mentions %r, empty outputs" % (what, text))
    simple.Delete(profile)


good = [straight(i) for i in range(6)]
values = [3.0 * f[:, 0] + 1.0 for f in good]

# No fibers.
expect_error("empty input", vtkPolyData(), "no fibers", Scalars=["POINTS", "V"])
vertices = vtkPolyData()
vertices.ShallowCopy(pt.polydata_of(good, {"V": values}))
vertices.SetLines(vtkCellArray())
expect_error("points but no lines", vertices, "no fibers", Scalars=["POINTS", "V"])

# Arrays.
data = pt.polydata_of(good, {"V": values, "W3": [np.c_[v, v, v] for v in values]})
expect_error("missing array", data, "no point array 'Nope'", Scalars=["POINTS", "Nope"])
expect_error("three components", data, "'W3' has 3 components", Scalars=["POINTS", "W3"])
cell = numpy_to_vtk(np.arange(len(good), dtype=float), deep=1)
cell.SetName("C")
data.GetCellData().AddArray(cell)
expect_error("cell array", data, "'C' is not a point array", Scalars=["CELLS", "C"])
short = pt.polydata_of(good)
short_array = numpy_to_vtk(np.arange(10, dtype=float), deep=1)
short_array.SetName("Short")
short.GetPointData().AddArray(short_array)
expect_error("fewer values than points", short, "'Short' has 10 values for 36 points",
             Scalars=["POINTS", "Short"])
bare = pt.polydata_of(good)
expect_error("nothing to profile", bare, "neither an 'FA' point array", Scalars=["POINTS", ""])

# Fibers that cannot be resampled: skipped and counted; the rest's profile is unchanged.
reference = run(pt.polydata_of(good, {"V": values}), Scalars=["POINTS", "V"])[1]
nan_fiber = straight(0)
nan_fiber[2, 1] = np.nan
bad = [np.array([[1.0, 2.0, 3.0]]), np.tile([[4.0, 4.0, 4.0]], (3, 1)), nan_fiber]
mixed = bad[:1] + good[:3] + bad[1:] + good[3:]
mixed_values = [np.full(len(f), 7.0) for f in bad[:1]] + values[:3] + \
    [np.full(len(f), 7.0) for f in bad[1:]] + values[3:]
profile, table, core, log = run(pt.polydata_of(mixed, {"V": mixed_values}),
                                Scalars=["POINTS", "V"])
check(pt.field_value(profile, "SkippedFibers") == 3 and "3 of 9 fibers" in log,
      "one-point, zero-length and NaN-point fibers skipped, counted and warned about")
check(all(np.array_equal(table[c], reference[c]) for c in pt.COLUMNS),
      "the profile of the rest is the profile of the good fibers alone")
expect_error("no usable fiber", pt.polydata_of(bad, {"V": [np.ones(len(f)) for f in bad]}),
             "None of the 3 fibers", Scalars=["POINTS", "V"])

# NaN and Inf values: left out of the nodes they reach.
holes = [v.copy() for v in values]
holes[0][:] = np.nan  # one fiber without values
holes[1][-1] = np.inf  # its last node has no value
profile, table, core, log = run(pt.polydata_of(good, {"V": holes}), Scalars=["POINTS", "V"])
check("values of 'V' are NaN or Inf" in log, "non-finite values warned about")
last_segment = table["Position"] > 8.0  # the Inf point's segment: x from 8 to 10
check(np.all(table["FiberCount"][~last_segment] == 5) and
      np.all(table["FiberCount"][last_segment] == 4),
      "FiberCount: 5 fibers with values, 4 where the Inf point's segment is")
for column in ("Mean", "StandardDeviation", "Median", "Percentile5", "Percentile95"):
    check(np.all(np.isfinite(table[column])), "%s finite where fibers have values" % column)
check_close("the finite values' profile is still 3 x + 1", table["Mean"],
            3.0 * table["Position"] + 1.0, 1e-10)
profile, table, core, log = run(
    pt.polydata_of(good, {"V": [np.full(len(v), np.nan) for v in values]}),
    Scalars=["POINTS", "V"])
check("have no finite value" in log and np.all(table["FiberCount"] == 0) and
      all(np.all(table[c] == 0) for c in STATISTICS),
      "no finite value anywhere: statistics 0, FiberCount 0, a warning")

# Huge coordinates and values (their squares overflow): finite, the small bundle's profile
# scaled (2^660 ~ 4.8e198 is an exact scaling).
big = 2.0 ** 660
small = run(pt.polydata_of(good, {"V": values}), Scalars=["POINTS", "V"])[1]
profile, table, core, log = run(pt.polydata_of([f * big for f in good],
                                               {"V": [v * big for v in values]}),
                                Scalars=["POINTS", "V"])
check(all(np.all(np.isfinite(table[c])) for c in pt.COLUMNS), "coordinates and values 5e198: "
      "finite")
check_close("5e198: the profile scaled", table["Mean"] / big, small["Mean"], 1e-12)
check_close("5e198: the spread scaled", table["StandardDeviation"] / big,
            small["StandardDeviation"], 1e-12)

# Absurd parameters.
data = pt.polydata_of(good, {"V": values})
for asked in (0, 1, 10001, 10 ** 9, -5):
    expect_error("NumberOfNodes %d" % asked, data, "NumberOfNodes is %d, expected 2 to 10000"
                 % asked, Scalars=["POINTS", "V"], NumberOfNodes=asked)
for asked, rows in ((2, 2), (10000, 10000)):
    profile, table, core, log = run(data, Scalars=["POINTS", "V"], NumberOfNodes=asked)
    check(len(table["Node"]) == rows and "ERR" not in log, "NumberOfNodes %d: %d rows"
          % (asked, rows))
for asked in (-1, 2):
    expect_error("Orientation %d" % asked, data, "Orientation is %d" % asked,
                 Scalars=["POINTS", "V"], Orientation=asked)
expect_error("NaN orientation point", data, "OrientTowards has a NaN", Scalars=["POINTS", "V"],
             Orientation=1, OrientTowards=[np.nan, 0.0, 0.0])
profile, table, core, log = run(data, Scalars=["POINTS", "V"], Orientation=0,
                                OrientTowards=[np.nan, 0.0, 0.0])
check("ERR" not in log and len(table["Node"]) == 100,
      "a NaN orientation point is not used As First Fiber: no error")
dtitest.finish()
