"""DTI Spiral Curl on hand-made fibers: per-fiber phases (reproducible, thread-independent),
composite (multiblock) input, no jumps at eigenvector sign flips, carried point and cell arrays,
fibers of one and two points, duplicate points, NaN tensors, and bad input (clear errors, empty
output)."""
import numpy as np

import curlfibers
import dtitest
from dtitest import CapturedErrors, check, check_close, point_array
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkMultiBlockDataSet

simple = dtitest.load_plugin()


def frame_tensor(e1, e2, l):
    e3 = np.cross(e1, e2)
    return (l[0] * np.outer(e1, e1) + l[1] * np.outer(e2, e2) + l[2] * np.outer(e3, e3)).ravel()


def curl_of(data, **properties):
    defaults = dict(Tensors=["POINTS", "T"], ComputeDisplacement=1)
    defaults.update(properties)
    proxy = simple.DTISpiralCurl(Input=curlfibers.producer(data), **defaults)
    return proxy, dtitest.fetch(proxy)


def coordinates(data):
    return vtk_to_numpy(data.GetPoints().GetData()) if data.GetPoints() else np.zeros((0, 3))


# Twenty identical straight fibers (along x, tensor diag(3, 2, 1) e-3): only the phase differs.
x = np.arange(0, 10, 0.2)
fibers = [np.stack([x, np.full_like(x, 3.0 * i), np.zeros_like(x)], axis=1) for i in range(20)]
tensor = np.diag([3e-3, 2e-3, 1e-3]).ravel()
data = curlfibers.polylines(fibers, {"T": np.tile(tensor, (len(x) * 20, 1))})
proxy, out = curl_of(data, RandomSeed=5)
d = point_array(out, "Displacement").reshape(20, len(x), 3)
phases = np.arctan2(d[:, 0, 2] / (2.0 / 6), d[:, 0, 1] / (2.0 * 2 / 6)) % (2 * np.pi)
check(len(np.unique(np.round(phases, 9))) == 20, "every fiber has its own phase")
drift = np.arctan2(d[:, :, 2] / (2.0 / 6), d[:, :, 1] / (2.0 * 2 / 6)) - (phases[:, None] + x)
check_close("the angle along a fiber is W t + phi0 (sin of the difference)", np.sin(drift), 0, 1e-9)
check(np.all(np.cos(drift) > 0), "the angle along a fiber is W t + phi0 (cos of the difference)")
again = coordinates(curl_of(data, RandomSeed=5)[1])
check(np.array_equal(again, coordinates(out)), "same seed: identical curls")
other = coordinates(curl_of(data, RandomSeed=6)[1])
check(not np.allclose(other, coordinates(out)), "another seed: other curls")
# Any thread count gives the same bits. 3000 fibers with random steps and tensors, resampled.
# Debian's ParaView defaults to the Sequential SMP backend; STDThread runs real threads.
rng = np.random.default_rng(1)
many = [np.cumsum(rng.uniform(0.05, 1.5, size=(30, 3)), axis=0) for _ in range(3000)]
noise = rng.normal(0, 0.3e-3, size=(90000, 3, 3))
random_tensors = (np.diag([1.7e-3, 0.5e-3, 0.3e-3]) + noise + noise.transpose(0, 2, 1)).reshape(-1, 9)
big = curlfibers.polylines(many, {"T": random_tensors})
reference = None
check(vtkSMPTools.SetBackend("STDThread"), "STDThread SMP backend available")
for threads in (1, 2, 3, 8):
    vtkSMPTools.Initialize(threads)
    curve = coordinates(curl_of(big, RandomSeed=5)[1])
    if reference is None:
        reference = curve
        check(len(curve) > 2 * 90000 and np.all(np.isfinite(curve)), "%d curl points" % len(curve))
    else:
        check(np.array_equal(curve, reference),
              "bit-identical with %d threads (backend %s)" % (threads, vtkSMPTools.GetBackend()))
vtkSMPTools.Initialize(0)

# A composite input: every block's curls, the fibers numbered across the blocks in order, so a
# multiblock of two sets of fibers (one nested, beside an empty block) gives the curls of the
# two sets merged into one polydata; each block keeps its cached analysis.
first, second = many[:40], many[40:100]
blocks = vtkMultiBlockDataSet()
blocks.SetBlock(0, curlfibers.polylines(first, {"T": random_tensors[:40 * 30]}))
blocks.SetBlock(1, vtkMultiBlockDataSet())
nested = vtkMultiBlockDataSet()
nested.SetBlock(0, curlfibers.polylines(second, {"T": random_tensors[40 * 30:100 * 30]}))
blocks.SetBlock(2, nested)
proxy = simple.DTISpiralCurl(Input=curlfibers.producer(blocks), Tensors=["POINTS", "T"],
                             ComputeDisplacement=1, RandomSeed=5)
proxy.UpdatePipeline()
out = proxy.GetClientSideObject().GetOutputDataObject(0)
check(out.IsA("vtkMultiBlockDataSet") and out.GetNumberOfBlocks() == 3 and
      out.GetBlock(2).IsA("vtkMultiBlockDataSet") and out.GetBlock(1).GetNumberOfBlocks() == 0,
      "multiblock input: a multiblock output of the same structure")
leaves = [out.GetBlock(0), out.GetBlock(2).GetBlock(0)]
merged = curlfibers.polylines(first + second, {"T": random_tensors[:100 * 30]})
whole = curl_of(merged, RandomSeed=5)[1]
check(np.array_equal(np.concatenate([coordinates(leaf) for leaf in leaves]),
                     coordinates(whole)) and
      np.array_equal(np.concatenate([point_array(leaf, "Displacement") for leaf in leaves]),
                     point_array(whole, "Displacement")),
      "the blocks' curls are those of the merged fibers, bit for bit (fibers numbered across "
      "the blocks: the second block's phases are not the first's)")
lines = [leaf.GetLines().GetOffsetsArray().GetMTime() for leaf in leaves]
proxy.Amplitude = 3.0
proxy.UpdatePipeline()
out = proxy.GetClientSideObject().GetOutputDataObject(0)
leaves = [out.GetBlock(0), out.GetBlock(2).GetBlock(0)]
check([leaf.GetLines().GetOffsetsArray().GetMTime() for leaf in leaves] == lines,
      "new Amplitude: every block's cached analysis reused")
check_close("new Amplitude: the curls scale (A 2 -> 3)",
            point_array(leaves[1], "Displacement"),
            1.5 * point_array(whole, "Displacement")[leaves[0].GetNumberOfPoints():], 1e-12)
simple.Delete(proxy)

# The tensor frame turns 270 degrees around the fiber, so the solver's e2 sign flips on the
# way; the curl must not jump.
n = 400
x = np.linspace(0, 20, n)
theta = 1.5 * np.pi * np.arange(n) / (n - 1)
e2 = np.stack([np.zeros(n), np.cos(theta), np.sin(theta)], axis=1)
T = np.array([frame_tensor(np.array([1.0, 0, 0]), e2[i], [1.7e-3, 0.6e-3, 0.2e-3]) for i in range(n)])
data = curlfibers.polylines([np.stack([x, np.zeros(n), np.zeros(n)], axis=1)], {"T": T})
proxy, out = curl_of(data, RandomPhase=0, Amplitude=2.0, Frequency=1.0)
d = point_array(out, "Displacement")
check(np.max(np.linalg.norm(np.diff(d, axis=0), axis=1)) < 0.15,
      "no jumps where the eigenvectors' signs flip (largest step %.3f mm)"
      % np.max(np.linalg.norm(np.diff(d, axis=0), axis=1)))
cosine = np.cos(x)
ratio = np.sum(d * e2, axis=1)[np.abs(cosine) > 0.2] / (2.0 * 0.6 / 2.5 * cosine[np.abs(cosine) > 0.2])
check(np.all(ratio > 0.999) or np.all(ratio < -0.999), "one sign of e2 along the whole fiber")

# Carried arrays: a float and an int point array (interpolated), cell arrays passed unchanged.
p0 = np.array([[0, 0, 0], [3, 0, 0], [3, 3, 0.0]])  # 3 mm segments: resampled
p1 = np.array([[0, 5, 0], [0.1, 5, 0]])             # dense: untouched
scalar = np.array([0.0, 3.0, 6.0, 10.0, 20.0])
label = np.array([0, 30, 60, 100, 200], dtype=np.int32)
T = np.tile(np.diag([3e-3, 1e-3, 1e-3]).ravel(), (5, 1))
data = curlfibers.polylines([p0, p1], {"T": T, "S": scalar, "L": label,
                                      "F": (scalar / 4).astype(np.float32)},
                            {"FiberId": np.array([7, 9], dtype=np.int32)})
proxy, out = curl_of(data, RandomPhase=0, Frequency=1.0, SamplesPerTurn=16)
h = 2 * np.pi / 16
parts = int(np.ceil(3 / h))
check(out.GetNumberOfPoints() == 1 + 2 * parts + 2, "resampled: %d parts per 3 mm segment" % parts)
check(out.GetNumberOfCells() == 2, "one polyline per fiber")
check_close("cell array passed", vtk_to_numpy(out.GetCellData().GetArray("FiberId")), [7, 9], 0)
fiber = coordinates(out) - point_array(out, "Displacement")
s = point_array(out, "S")
arc = np.concatenate([np.arange(2 * parts + 1) * 3.0 / parts, [0, 0.1]])
check_close("float array interpolated linearly (= arc length on fiber 0)", s[:-2], arc[:-2], 1e-12)
check_close("dense fiber keeps its vertices and values", s[-2:], [10, 20], 0)
single = point_array(out, "F")
check(single.dtype == np.float32, "float32 array stays float32")
check_close("float32 array interpolated linearly", single[:-2], arc[:-2] / 4, 1e-6)
check_close("dense fiber keeps its points", fiber[-2:], p1, 1e-15)
labels = point_array(out, "L")
check(labels.dtype == np.int32 and labels[parts] == 30 and labels[parts // 2] in (14, 15, 16),
      "int array interpolated and rounded, type kept")
check_close("carried tensors interpolated", point_array(out, "T"), np.tile(T[0], (len(s), 1)), 1e-18)

# Dense fibers (no resampling): with points numbered fiber after fiber the output vertices are
# the input points and the arrays pass unchanged; with the points referenced out of order (here
# each fiber backwards, and the fibers swapped) every array must follow the output's order.
from vtkmodules.util.numpy_support import numpy_to_vtkIdTypeArray  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkCellArray  # noqa: E402

xs = np.arange(0, 2, 0.1)
dense = [np.stack([xs, np.full_like(xs, 1.0 * i), np.zeros_like(xs)], axis=1) for i in range(2)]
count = 2 * len(xs)
arrays = {"T": np.tile(tensor, (count, 1)), "S": np.arange(count, dtype=float),
          "L": np.arange(count, dtype=np.int32) * 3, "B": (np.arange(count) % 251).astype(np.uint8)}
data = curlfibers.polylines(dense, arrays)
proxy, out = curl_of(data, RandomPhase=0)
check(out.GetNumberOfPoints() == count, "dense fibers keep their vertices")
for name, values in arrays.items():
    carried = point_array(out, name)
    check(carried.dtype == values.dtype and np.array_equal(carried.reshape(values.shape), values),
          "dense, points in order: %s passed unchanged" % name)
order = np.concatenate([np.arange(2 * len(xs) - 1, len(xs) - 1, -1), np.arange(len(xs) - 1, -1, -1)])
lines = vtkCellArray()
lines.SetData(numpy_to_vtkIdTypeArray(np.array([0, len(xs), count], dtype=np.int64), deep=1),
              numpy_to_vtkIdTypeArray(order.astype(np.int64), deep=1))
data.SetLines(lines)
proxy, out = curl_of(data, RandomPhase=0)
fiber = coordinates(out) - point_array(out, "Displacement")
check_close("dense, points out of order: vertices follow the lines", fiber,
            np.concatenate(dense)[order], 1e-15)
for name, values in arrays.items():
    carried = point_array(out, name)
    check(carried.dtype == values.dtype and np.array_equal(carried.reshape(values.shape), values[order]),
          "dense, points out of order: %s follows the vertices" % name)

# One-point, two-point fibers, duplicate points, a NaN tensor, a zero tensor.
fibers = [np.array([[1.0, 1, 1]]), np.array([[0, 0, 0], [0.2, 0, 0]]),
          np.array([[0, 2, 0], [0, 2, 0], [0.2, 2, 0], [0.2, 2, 0], [0.4, 2, 0]]),
          np.array([[0, 4, 0], [0.2, 4, 0], [0.4, 4, 0], [0.6, 4, 0]])]
T = np.tile(np.diag([3e-3, 2e-3, 1e-3]).ravel(), (12, 1))
T[9, 4] = np.nan
T[10] = 0
data = curlfibers.polylines(fibers, {"T": T})
with CapturedErrors() as log:
    proxy, out = curl_of(data)
check("ERROR" not in log.text, "degenerate fibers: no error")
check(out.GetNumberOfPoints() == 12 and out.GetNumberOfCells() == 4, "1, 2, 5 and 4 points kept")
xyz = coordinates(out)
check(np.all(np.isfinite(xyz)) and np.all(np.isfinite(point_array(out, "Displacement"))),
      "all finite")
check(np.array_equal(xyz[3], xyz[4]) and np.array_equal(xyz[5], xyz[6]),
      "duplicate points give identical curl points")
check_close("NaN and zero tensors: no displacement", point_array(out, "Displacement")[9:11], 0, 0)

# Bad input: a clear error naming the problem and an empty output.
good = curlfibers.polylines([np.array([[0, 0, 0], [1, 0, 0.0]])], {"T": np.tile(tensor, (2, 1)),
                                                                  "V": np.ones((2, 3))})


def expect_error(what, data, text, **properties):
    with CapturedErrors() as log:
        proxy, out = curl_of(data, **properties)
    check(text in log.text and out.GetNumberOfPoints() == 0,
          "%s: error mentions %r, empty output" % (what, text))
    simple.Delete(proxy)


no_tensors = curlfibers.polylines([np.array([[0, 0, 0], [1, 0, 0.0]])])
expect_error("no tensor array", no_tensors, "tensor array", Tensors=["POINTS", ""])
expect_error("3-component array as tensors", good, "3 components", Tensors=["POINTS", "V"])
polygons = curlfibers.polylines([np.array([[0, 0, 0], [1, 0, 0.0]])], {"T": np.tile(tensor, (2, 1))})
polygons.SetPolys(polygons.GetLines())
expect_error("polygons in the input", polygons, "only lines")
image = vtkImageData()
image.SetDimensions(2, 2, 2)
expect_error("image data input", image, "Expected polylines (vtkPolyData)")
blocks = vtkMultiBlockDataSet()
blocks.SetBlock(0, good)
blocks.SetBlock(1, image)
blocks.GetMetaData(1).Set(vtkMultiBlockDataSet.NAME(), "scan")
expect_error("multiblock input with image data in block 'scan'", blocks,
             "block 'scan' (flat index 2) is a vtkImageData")
nan_points = curlfibers.polylines([np.array([[0, 0, 0], [np.nan, 0, 0.0]])], {"T": np.tile(tensor, (2, 1))})
expect_error("NaN point", nan_points, "NaN or Inf coordinates")
for name, value in [("Amplitude", -1.0), ("Amplitude", float("nan")), ("Frequency", 0.0),
                    ("Frequency", float("inf")), ("SamplesPerTurn", 1), ("SamplesPerTurn", 5000),
                    ("AmplitudeMapping", 3)]:
    expect_error("%s = %s" % (name, value), good, name, **{name: value})
expect_error("CpRange [0.6, 0.2]", good, "CpRange", AmplitudeMapping=1, CpRange=[0.6, 0.2])
long_fiber = curlfibers.polylines([np.array([[0, 0, 0], [1000, 0, 0.0]])], {"T": np.tile(tensor, (2, 1))})
expect_error("absurdly many vertices", long_fiber, "Lower Frequency or SamplesPerTurn",
             Frequency=1e6, SamplesPerTurn=1000)

# Empty input: empty output, no error.
with CapturedErrors() as log:
    proxy, out = curl_of(curlfibers.polylines([np.zeros((0, 3))], {"T": np.zeros((0, 9))}))
check(out.GetNumberOfPoints() == 0 and "ERROR" not in log.text, "fiber without points: empty output")
with CapturedErrors() as log:
    proxy, out = curl_of(curlfibers.vtkPolyData())
check(out.GetNumberOfPoints() == 0 and "ERROR" not in log.text, "empty input, empty output")

dtitest.finish()
