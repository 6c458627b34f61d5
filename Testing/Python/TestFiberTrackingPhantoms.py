"""DTI Fiber Tracking on phantoms with exact fibers: circles, helices, an oblique bundle on
anisotropic voxels, a rotated image (direction matrix); termination reasons; slice seeding (the
paper's Fig. 5 workflow) and a Slice filter as seed source; identical output for any number of
threads."""
import os

import numpy as np

import dtitest
from dtitest import check, check_close, point_array
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints, vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData

simple = dtitest.load_plugin()

REASONS = ["Seed", "LowAnisotropy", "HighCurvature", "MaximumLength", "MaximumSteps",
           "LeftVolume", "LeftMask", "InvalidTensor", "UndefinedDirection"]


def fibers(data):
    """List of (points array, cell index) for every polyline."""
    pts = vtk_to_numpy(data.GetPoints().GetData()) if data.GetNumberOfPoints() else np.zeros((0, 3))
    offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray())
    return [pts[offsets[c]:offsets[c + 1]] for c in range(len(offsets) - 1)]


def cell_array(data, name):
    return vtk_to_numpy(data.GetCellData().GetArray(name))


def line_source(p1, p2, n):
    return simple.Line(Point1=p1, Point2=p2, Resolution=n - 1)


# --- Circles: every point on the circle through its seed; both ends reach MaximumLength. ---
circles = simple.DTIPhantom(Pattern="Circles", Dimensions=[64, 64, 8], Spacing=[1, 1, 1])
seeds = line_source([4, 0.25, 0], [28, 0.25, 0], 25)
track = simple.DTIFiberTracking(OutputPrecision="Double", Input=circles, SeedSource=seeds,
                                MaximumLength=60.0, ComputeTensors=1, ComputeArcLength=1)
out = dtitest.fetch(track)
lines = fibers(out)
seed_ids = cell_array(out, "SeedId")
check(len(lines) == 25, "circles: 25 seeds, 25 fibers")
check(np.array_equal(seed_ids, np.arange(25)), "fibers ordered by seed")
check(np.array_equal(cell_array(out, "FiberId"), np.arange(25)), "FiberId counts fibers")
seed_points = vtk_to_numpy(dtitest.fetch(seeds).GetPoints().GetData())
worst = 0.0
for line, s in zip(lines, seed_ids):
    r0 = np.hypot(*seed_points[s][:2])
    worst = max(worst, np.max(np.abs(np.hypot(line[:, 0], line[:, 1]) - r0)))
    worst = max(worst, np.max(np.abs(line[:, 2])))
check(worst < 0.01, "circles: max distance to the exact circle %.2e mm < 0.01" % worst)
reasons = cell_array(out, "TerminationReason")
check(reasons.shape == (25, 2) and np.all(reasons == REASONS.index("MaximumLength")),
      "circles: both ends stop on MaximumLength")
check_close("circles: Length = 2 x MaximumLength", cell_array(out, "Length"), 120.0, 1e-9)
arc = point_array(out, "ArcLength")
check_close("ArcLength runs 0 .. Length along each fiber",
            [arc[o] for o in vtk_to_numpy(out.GetLines().GetOffsetsArray())[:-1]], 0.0, 0.0)
fa = point_array(out, "FA")
# The voxels' FA is 0.73; trilinear mixing of rotated tensors lowers it a little between them.
check(np.all((fa > 0.6) & (fa <= 0.7334)), "FA on circles in [0.6, 0.733] (%.3f..%.3f)"
      % (fa.min(), fa.max()))
tensors = point_array(out, "Tensors")
check(tensors.shape[1] == 6, "Tensors has 6 components (XX YY ZZ XY YZ XZ)")

# The FA on the fibers agrees with DTI Tensor Measures applied to the fiber's own tensors.
measures = dtitest.fetch(simple.DTITensorMeasures(Input=track, ComputeFA=1))
check_close("fiber FA = DTI Tensor Measures FA", point_array(measures, "FA"), fa, 1e-9)

# Eigen outputs on request: E1 sign-continuous along each fiber and tangent to it, frames
# right-handed.
track.ComputeE1 = 1
track.ComputeE2 = 1
track.ComputeE3 = 1
track.ComputeEigenvalues = 1
out = dtitest.fetch(track)
e1, e2, e3 = (point_array(out, n) for n in ("E1", "E2", "E3"))
offsets = vtk_to_numpy(out.GetLines().GetOffsetsArray())
ok_sign, ok_tangent = True, True
for c in range(len(offsets) - 1):
    a, b = offsets[c], offsets[c + 1]
    ok_sign &= bool(np.all(np.sum(e1[a:b - 1] * e1[a + 1:b], axis=1) > 0))
    ok_sign &= bool(np.all(np.sum(e2[a:b - 1] * e2[a + 1:b], axis=1) > 0))
    seg = np.diff(vtk_to_numpy(out.GetPoints().GetData())[a:b], axis=0)
    seg /= np.linalg.norm(seg, axis=1)[:, None]
    ok_tangent &= bool(np.all(np.abs(np.sum(seg * e1[a:b - 1], axis=1)) > 0.99))
check(ok_sign, "E1 and E2 sign-continuous along every fiber")
check(ok_tangent, "E1 is tangent to the fiber")
check_close("right-handed frames", np.einsum("ij,ij->i", np.cross(e1, e2), e3), 1.0, 1e-9)
check(point_array(out, "Eigenvalues").shape[1] == 3, "Eigenvalues on request")
check(out.GetPointData().GetArray("Cl") is None, "an array not asked for is absent")

# --- Helix: constant radius, z advances by pitch / (2 pi) per radian; leaves through z faces.
helix = simple.DTIPhantom(Pattern="Helix", Dimensions=[48, 48, 48], Spacing=[1, 1, 1],
                          HelixPitch=40.0)
seeds = line_source([6, 0, 0], [20, 0, 0], 8)
out = dtitest.fetch(simple.DTIFiberTracking(OutputPrecision="Double", Input=helix, SeedSource=seeds, MaximumLength=500.0))
seed_points = vtk_to_numpy(dtitest.fetch(seeds).GetPoints().GetData())
worst = 0.0
for line, s in zip(fibers(out), cell_array(out, "SeedId")):
    r0 = seed_points[s][0]
    worst = max(worst, np.max(np.abs(np.hypot(line[:, 0], line[:, 1]) - r0)))
    phi = np.unwrap(np.arctan2(line[:, 1], line[:, 0]))
    check_close("helix %d: z = c phi" % s, line[:, 2] - line[0, 2],
                40.0 / (2 * np.pi) * (phi - phi[0]), 0.15)
check(worst < 0.02, "helix: max radial error %.2e mm < 0.02" % worst)
check(np.all(cell_array(out, "TerminationReason") == REASONS.index("LeftVolume")),
      "helix: fibers leave the volume at both ends")

# --- Oblique bundle on anisotropic voxels: straight lines along (1, 2, 3). ---
oblique = simple.DTIPhantom(Pattern="Oblique Bundle", Dimensions=[40, 24, 16],
                            Spacing=[0.5, 1.0, 1.5])
seeds = line_source([-3, 1, 0], [3, -1, 0.5], 6)
for method in ("Euler", "Runge-Kutta 2", "Runge-Kutta 4", "Runge-Kutta 4-5 (adaptive)"):
    out = dtitest.fetch(simple.DTIFiberTracking(OutputPrecision="Double", Input=oblique, SeedSource=seeds,
                                                IntegrationMethod=method))
    axis = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
    worst = 0.0
    for line in fibers(out):
        d = line - line[0]
        worst = max(worst, np.max(np.linalg.norm(d - np.outer(d @ axis, axis), axis=1)))
    check(len(fibers(out)) == 6 and worst < 1e-9,
          "oblique, %s: straight along (1,2,3), deviation %.1e mm" % (method, worst))
    # Step in voxels = 0.5 x the smallest spacing (0.5 mm) = 0.25 mm for fixed steps.
    if method == "Euler":
        seg = np.linalg.norm(np.diff(fibers(out)[0], axis=0), axis=1)
        check_close("step 0.5 voxel = 0.25 mm", seg, 0.25, 1e-9)

# --- A rotated image: direction matrix R, tensors R D R^T: the fibers are R x circles. ---
src = dtitest.fetch(simple.DTIPhantom(Pattern="Circles", Dimensions=[48, 48, 6],
                                      Spacing=[1.0, 1.0, 1.0]))
angle = 0.7
c, s = np.cos(angle), np.sin(angle)
R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]]) @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
T = point_array(src, "Tensors").reshape(-1, 3, 3)
rotated = vtkImageData()
rotated.SetDimensions(src.GetDimensions())
rotated.SetSpacing(src.GetSpacing())
rotated.SetOrigin(*(R @ np.array(src.GetOrigin())))
rotated.SetDirectionMatrix(R.ravel())
array = numpy_to_vtk(np.ascontiguousarray(np.einsum("ij,njk,lk->nil", R, T, R).reshape(-1, 9)), deep=1)
array.SetName("Tensors")
rotated.GetPointData().SetTensors(array)
producer = simple.TrivialProducer()
producer.GetClientSideObject().SetOutput(rotated)
seed_local = np.array([[r, 0.2, 0.0] for r in (5.0, 9.0, 14.0)])
seed_world = seed_local @ R.T
poly = simple.TrivialProducer()
p = vtkPoints()
for x in seed_world:
    p.InsertNextPoint(*x)
seed_data = vtkPolyData()
seed_data.SetPoints(p)
poly.GetClientSideObject().SetOutput(seed_data)
out = dtitest.fetch(simple.DTIFiberTracking(OutputPrecision="Double", Input=producer, SeedSource=poly, MaximumLength=30.0))
worst = 0.0
for line, sid in zip(fibers(out), cell_array(out, "SeedId")):
    local = line @ R  # back into the phantom's frame
    worst = max(worst, np.max(np.hypot(np.hypot(local[:, 0], local[:, 1]) -
                                       np.hypot(*seed_local[sid][:2]), local[:, 2])))
check(len(fibers(out)) == 3 and worst < 0.02,
      "direction matrix honoured: rotated circles, max error %.2e mm" % worst)

# --- Fig. 5 workflow: seed the whole middle slice, short fibers, one filter. ---
brain = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[48, 48, 24])
track = simple.DTIFiberTracking(OutputPrecision="Double", Input=brain, SeedingMode="Slice", MaximumLength=6.0)
out = dtitest.fetch(track)
seeds_total = out.GetFieldData().GetArray("NumberOfSeeds").GetValue(0)
check(seeds_total == 48 * 48, "Slice seeding: one seed per voxel of the middle slice")
check(out.GetNumberOfCells() > 500, "Slice seeding: %d fibers" % out.GetNumberOfCells())
rejected = vtk_to_numpy(out.GetFieldData().GetArray("RejectedSeeds")).ravel()
check(out.GetNumberOfCells() + rejected.sum() +
      out.GetFieldData().GetArray("ShortFibers").GetValue(0) == seeds_total,
      "every seed is a fiber, a rejection or a short fiber")
check(rejected[REASONS.index("LowAnisotropy")] > 0, "background seeds rejected on anisotropy")
check(np.all(cell_array(out, "Length") <= 12.0 + 1e-9), "short fibers: at most 2 x 6 mm")
check(np.all(point_array(out, "FA") >= 0.2), "every point above the threshold")
# The same with a Slice filter as seed source (seeds at the slice's points, z = 0 here).
sl = simple.Slice(Input=brain)
sl.SliceType = "Plane"
sl.SliceType.Normal = [0, 0, 1]
via_slice = dtitest.fetch(simple.DTIFiberTracking(OutputPrecision="Double", Input=brain, SeedSource=sl, MaximumLength=6.0))
check(via_slice.GetNumberOfCells() > 500, "a Slice filter works as seed source (%d fibers)"
      % via_slice.GetNumberOfCells())

# --- Jittered seeds: reproducible; identical output for 1, 2 and 4 threads. ---
small = simple.DTIPhantom(Pattern="Brain-like", Dimensions=[32, 32, 12])
track = simple.DTIFiberTracking(OutputPrecision="Double", Input=small, SeedsPerVoxel=2, RandomSeed=5, MaximumLength=8.0,
                                ComputeE1=1, IntegrationMethod="Runge-Kutta 4-5 (adaptive)")
# A threaded backend, if this VTK has one (Debian's ParaView defaults to Sequential).
backends = [b for b in ("STDThread",) if vtkSMPTools.SetBackend(b)]
print("threaded SMP backends:", backends)


def snapshot():
    data = dtitest.fetch(track)
    arrays = [vtk_to_numpy(data.GetPoints().GetData()).tobytes(),
              vtk_to_numpy(data.GetLines().GetOffsetsArray()).tobytes()]
    for attributes in (data.GetPointData(), data.GetCellData()):
        for i in range(attributes.GetNumberOfArrays()):
            arrays.append(vtk_to_numpy(attributes.GetArray(i)).tobytes())
    return arrays, data.GetNumberOfPoints()


results = []
for threads in (1, 2, 4):
    vtkSMPTools.Initialize(threads)
    used = vtkSMPTools.GetEstimatedNumberOfThreads()
    check(used >= min(threads, 2) or not backends or os.cpu_count() < 2,
          "%s backend: %d threads asked, %d used" % (vtkSMPTools.GetBackend(), threads, used))
    track.RandomSeed = 5
    track.SeedsPerVoxel = 3
    track.SeedsPerVoxel = 2
    results.append(snapshot())
    print("threads %d (backend %s): %d points" % (threads, vtkSMPTools.GetBackend(), results[-1][1]))
check(results[0][1] > 5000, "jittered seeding: %d points" % results[0][1])
check(all(r[0] == results[0][0] for r in results), "byte-identical for 1, 2 and 4 threads")
track.RandomSeed = 6
other = snapshot()
check(other[0] != results[0][0], "another RandomSeed gives other seeds")

dtitest.finish()
