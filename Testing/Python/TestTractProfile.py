"""DTI Tract Profile against DIPY 1.6's afq_profile and gaussian_weights, run here on the same
bundles: fibers tracked through the DTI Phantom's oblique bundle (a third of them reversed) and
the in-vivo .tck of Testing/Data/tractograms.

Sampling: DIPY samples a volume at the resampled nodes; the filter interpolates a point array
along each fiber. The point arrays here are that volume sampled by DIPY (values_from_volume) at
the fibers' own points. For a linear field, trilinear interpolation inside the box of voxel
centres is exact, so both give the same node values and everything must agree (1e-6 relative).
For a real field (FA) the filter must equal DIPY's orientation and weights applied to the
along-fiber values (1e-6), and its difference from afq_profile's volume sampling is measured.

Also: a known profile (straight fibers through a linear field give a linear profile), the
orientations (first fiber, towards a point), a flat bundle (where DIPY's gaussian_weights fails:
the weights of the coordinates that vary), FA chosen by default, the Line Chart View hint,
the same bits on 1 and on several threads, and the state round trip."""
import os

import numpy as np

import dtitest
import profiletest as pt
from dtitest import check, check_close
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools

simple = dtitest.load_plugin()
out = dtitest.args().output_dir
data_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "tractograms")
STATISTICS = ("Mean", "StandardDeviation", "Median", "Percentile5", "Percentile95")


def relative(name, ours, reference, tolerance, scale=None):
    """|ours - reference| / scale <= tolerance, scale = max |reference| unless given."""
    scale = max(np.max(np.abs(reference)) if scale is None else scale, 1e-300)
    check_close(name + " (relative)", np.asarray(ours) / scale, np.asarray(reference) / scale,
                tolerance)


made = []  # (profile, source) pairs over in-memory fibers, deleted before the state test


def profile_of(fibers, arrays, scalars, **properties):
    source = pt.producer(pt.polydata_of(fibers, arrays))
    profile = simple.DTITractProfile(Input=source, Scalars=["POINTS", scalars], **properties)
    made.append((profile, source))
    return profile


def compare_with_dipy(label, fibers, volume, affine, point_values, exact):
    """Ours on `point_values` (the volume sampled at the fibers' points) against DIPY."""
    ref = pt.dipy_profile(volume, affine, fibers)
    profile = profile_of(fibers, {"Values": point_values}, "Values")
    ours = pt.table(profile)
    flips = pt.flips_of(fibers, ref["oriented"])
    check(pt.field_value(profile, "FlippedFibers") == sum(flips),
          "%s: %d fibers flipped, as orient_by_streamline" % (label, sum(flips)))
    check(np.all(ours["FiberCount"] == len(fibers)), "%s: %d fibers at every node"
          % (label, len(fibers)))
    core = pt.fibers_of(pt.core_fiber(profile))[0]
    check_close(label + ": core fiber = mean of DIPY's resampled oriented fibers (mm)", core,
                ref["nodes"].mean(axis=0), 1e-9)
    # Our sampling (along the fiber) with DIPY's orientation and weights.
    along = pt.along_fiber(ref["oriented"], point_values, flips)
    expected = pt.weighted_statistics(along, ref["weights"])
    scale = np.max(np.abs(along))  # the values' scale (a spread may be near 0)
    for column in STATISTICS:
        relative("%s: %s = DIPY weights x along-fiber values" % (label, column), ours[column],
                 expected[column], 1e-6, scale)
    difference = np.max(np.abs(ours["Mean"] - ref["mean"])) / np.max(np.abs(ref["mean"]))
    if exact:
        relative(label + ": Mean = DIPY afq_profile", ours["Mean"], ref["mean"], 1e-6)
        unweighted = np.mean(ref["values"], axis=0)
        sensitivity = np.max(np.abs(unweighted - ref["mean"])) / np.max(np.abs(ref["mean"]))
        check(sensitivity > 1e-4, "%s: the weights matter (unweighted mean %.1e away)"
              % (label, sensitivity))
    print("measured %s: max |Mean - afq_profile| / max |afq_profile| = %.3e" % (label, difference))
    return difference


# --- 1. The DTI Phantom's oblique bundle, tracked, a third of the fibers reversed.
phantom = simple.DTIPhantom(Pattern=5, Dimensions=[32, 32, 32])
measures = simple.DTITensorMeasures(Input=phantom, ComputeFA=1)
tracking = simple.DTIFiberTracking(Input=phantom, SeedingMode=1, SeedSliceAxis=2)
fa_volume, affine = pt.image_volume(dtitest.fetch(measures), "FA")
tracked = pt.fibers_of(dtitest.fetch(tracking))[::2]
fibers = [f[::-1] if i % 3 == 1 else f for i, f in enumerate(tracked)]
check(len(fibers) > 300, "%d phantom fibers" % len(fibers))
check(all(pt.inside_voxel_box(f, affine, fa_volume.shape) for f in fibers),
      "every phantom fiber point inside the box of voxel centres")
linear = pt.linear_volume(fa_volume.shape, affine, [0.02, -0.03, 0.05], 0.5)
compare_with_dipy("phantom, linear field", fibers, linear, affine,
                  pt.sample(linear, affine, fibers), exact=True)

# The brain-like phantom's tracts from one slice, FA: a field that varies along and across.
brain = simple.DTIPhantom(Pattern=7, Dimensions=[48, 48, 48])
brain_fa, brain_affine = pt.image_volume(
    dtitest.fetch(simple.DTITensorMeasures(Input=brain, ComputeFA=1)), "FA")
brain_fibers = pt.fibers_of(dtitest.fetch(
    simple.DTIFiberTracking(Input=brain, SeedingMode=1, SeedSliceAxis=0)))
brain_fibers = [f[::-1] if i % 3 == 1 else f for i, f in enumerate(brain_fibers)]
check(len(brain_fibers) > 300, "%d brain-like phantom fibers" % len(brain_fibers))
phantom_fa = compare_with_dipy("brain-like phantom, FA", brain_fibers, brain_fa, brain_affine,
                               pt.sample(brain_fa, brain_affine, brain_fibers), exact=False)
check(phantom_fa < 0.05, "brain-like FA: within 5%% of afq_profile (%.2e)" % phantom_fa)

# FA by default (DTI Fiber Tracking's fibers), with nothing chosen.
default = simple.DTITractProfile(Input=tracking)
pt.table(default)
check(pt.field_value(default, "ProfiledArray") == "FA", "FA profiled by default")

# --- 2. The in-vivo .tck (MRtrix3 Tensor_Det), FA of its tensors (MRtrix3 order).
import nibabel

from dipy.reconst.dti import fractional_anisotropy

reader = simple.DTITractogramReader(FileName=os.path.join(data_dir, "invivo-tensordet.tck"))
tck = pt.fibers_of(dtitest.fetch(reader))
image = nibabel.load(os.path.join(data_dir, "invivo-dt.nii.gz"))
xx, yy, zz, xy, xz, yz = np.moveaxis(np.asarray(image.dataobj, dtype=float), -1, 0)
tensors = np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], axis=-1).reshape(xx.shape + (3, 3))
invivo_fa = np.nan_to_num(fractional_anisotropy(np.linalg.eigvalsh(tensors)))
inside = [f for f in tck if pt.inside_voxel_box(f, image.affine, invivo_fa.shape)]
check(len(inside) > 50, "%d of %d streamlines inside the voxel-centre box" %
      (len(inside), len(tck)))
linear = pt.linear_volume(invivo_fa.shape, image.affine, [0.01, 0.02, -0.015], 1.0)
compare_with_dipy(".tck, linear field", inside, linear, image.affine,
                  pt.sample(linear, image.affine, inside), exact=True)
invivo = compare_with_dipy(".tck, FA", tck, invivo_fa, image.affine,
                           pt.sample(invivo_fa, image.affine, tck), exact=False)
check(invivo < 0.05, "in-vivo FA: within 5%% of afq_profile (%.2e)" % invivo)

# --- 3. Known profile: straight fibers along x through v = 3 x + 2, every other reversed.
lines, values = [], []
for i in range(9):
    xs = np.concatenate([[0.0], np.sort(np.random.default_rng(i).uniform(0, 40, 7)), [40.0]])
    f = np.c_[xs, np.full_like(xs, 0.4 * (i % 3)), np.full_like(xs, 0.4 * (i // 3))]
    v = 3.0 * xs + 2.0
    lines.append(f[::-1] if i % 2 else f)
    values.append(v[::-1] if i % 2 else v)
known = profile_of(lines, {"V": values}, "V", NumberOfNodes=37)
t = pt.table(known)
check(len(t["Node"]) == 37 and np.array_equal(t["Node"], np.arange(37)), "37 nodes, 0 to 36")
check_close("linear field: Mean = 3 Position + 2", t["Mean"], 3.0 * t["Position"] + 2.0, 1e-10)
check_close("linear field: Position runs 0 to 40 mm evenly", t["Position"],
            np.linspace(0.0, 40.0, 37), 1e-10)
check_close("linear field: no spread", t["StandardDeviation"], 0.0, 1e-10)
check(pt.field_value(known, "FlippedFibers") == 4, "the 4 reversed fibers flipped back")
known.Orientation = 1
known.OrientTowards = [41.0, 0.0, 0.0]
t = pt.table(known)
check_close("towards (41, 0, 0): Mean = 3 (40 - Position) + 2", t["Mean"],
            3.0 * (40.0 - t["Position"]) + 2.0, 1e-10)
check(pt.field_value(known, "FlippedFibers") == 5, "towards the far end: the other 5 flipped")
core = pt.core_fiber(known)
check(core.GetNumberOfPoints() == 37 and core.GetNumberOfCells() == 1, "core fiber: 1 line")
check_close("core fiber's Mean = the table's", vtk_to_numpy(
    core.GetPointData().GetArray("Mean")), t["Mean"], 0.0)

# A flat bundle (every fiber in the plane z = 0, all starting at x = 0 and ending at x = 20):
# DIPY's gaussian_weights cannot invert the covariance; the filter uses the coordinates that
# vary at each node (x and y inside, y alone at the ends), checked with numpy here.
rng = np.random.default_rng(3)
flat = []
for i in range(12):
    xs = np.linspace(0.0, 20.0, 15)
    flat.append(np.c_[xs, 0.3 * np.sin(xs / 4.0 + i) + rng.normal(0, 0.5), np.zeros(15)])
flat_values = [f[:, 0] + 2.0 * f[:, 1] for f in flat]
try:
    pt.gaussian_weights(pt.Streamlines(flat), n_points=100)
    dipy_fails = False
except np.linalg.LinAlgError:
    dipy_fails = True
check(dipy_fails, "flat bundle: DIPY's gaussian_weights raises LinAlgError (singular)")
nodes = np.array([np.asarray(f) for f in pt.set_number_of_points(pt.Streamlines(flat), 100)])
distances = np.zeros(nodes.shape[:2])
for k in range(nodes.shape[1]):
    deltas = nodes[:, k] - nodes[:, k].mean(axis=0)
    varying = np.var(nodes[:, k], axis=0) > 0
    deltas = deltas[:, varying]
    upper = np.triu(deltas.T @ deltas / len(flat))
    distances[:, k] = np.sqrt(np.einsum("fi,ij,fj->f", deltas, np.linalg.inv(upper), deltas))
check(np.sum(np.var(nodes[:, 0], axis=0) > 0) == 1, "flat bundle: one coordinate varies at node 0")
flat_weights = (1.0 / distances) / np.sum(1.0 / distances, axis=0)
t = pt.table(profile_of(flat, {"V": flat_values}, "V"))
relative("flat bundle: Mean = 2D weights x values", t["Mean"], np.sum(
    flat_weights * (nodes[:, :, 0] + 2.0 * nodes[:, :, 1]), axis=0), 1e-9)

# --- 4. The Line Chart View hint, threads, state.
hints = known.SMProxy.GetHints()
views = [hints.GetNestedElement(i) for i in range(hints.GetNumberOfNestedElements())]
check(any(v.GetName() == "View" and v.GetAttribute("type") == "XYChartView" and
          v.GetAttribute("port") == "0" for v in views), "the table opens in a Line Chart View")
threaded = pt.table(default)
threads = vtkSMPTools.GetEstimatedNumberOfThreads()
vtkSMPTools.Initialize(1)
check(vtkSMPTools.GetEstimatedNumberOfThreads() == 1, "1 thread now, %d before" % threads)
default.NumberOfNodes = 99
default.NumberOfNodes = 100
serial = pt.table(default)
vtkSMPTools.Initialize(0)
check(all(np.array_equal(threaded[c], serial[c], equal_nan=True) for c in pt.COLUMNS),
      "the same bits on one thread as on several")

# In-memory fibers do not live through a state file: only the phantom's pipeline goes in.
for profile, source in made:
    simple.Delete(profile)
    simple.Delete(source)
simple.RenameSource("phantom", phantom)
simple.RenameSource("tracking", tracking)
state = simple.DTITractProfile(Input=tracking, Scalars=["POINTS", "FA"], NumberOfNodes=50,
                               Orientation=1, OrientTowards=[1.0, 2.0, 3.0])
simple.RenameSource("profile", state)
dtitest.check_state_round_trip({"phantom": phantom, "tracking": tracking, "profile": state},
                               os.path.join(out, "TractProfileState.pvsm"))
dtitest.finish()
