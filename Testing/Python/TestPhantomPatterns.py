"""DTI Phantom: each pattern, built through its proxy, matches its documented formula
(docs/phantom.md), measured with DTI Tensor Measures."""
import numpy as np

import dtitest
from dtitest import check, check_close, point_array, point_coordinates

simple = dtitest.load_plugin()

ALL = dict(ComputeEigenvalues=1, ComputeE1=1, ComputeE2=1, ComputeE3=1, ComputeFA=1,
           ComputeCl=1, ComputeCp=1, ComputeCs=1, ComputeNormalizedEigenvalues=1,
           ComputeMeanDiffusivity=1)


def build(**properties):
    source = simple.DTIPhantom(**properties)
    measures = simple.DTITensorMeasures(Input=source, **ALL)
    data = dtitest.fetch(measures)
    return data, point_coordinates(data)


def normalized(x, axis):
    lo, hi = x[:, axis].min(), x[:, axis].max()
    return (x[:, axis] - lo) / (hi - lo)


# Geometry: centred box, realistic units, the active tensors.
data, x = build(Pattern=0, Dimensions=[9, 17, 5], Spacing=[2.0, 1.5, 3.0])
check(data.GetDimensions() == (9, 17, 5), "dimensions are as requested")
check_close("origin centres the box", data.GetOrigin(), [-8.0, -12.0, -6.0], 1e-12)
check(data.GetPointData().GetTensors().GetName() == "Tensors", "'Tensors' is the active tensor")
check(data.GetPointData().GetTensors().GetNumberOfComponents() == 9, "9 components")
tensors = point_array(data, "Tensors").reshape(-1, 3, 3)
check_close("tensors symmetric", tensors, np.transpose(tensors, (0, 2, 1)), 0.0)
check_close("trace = 3 MD = 2.1e-3 mm^2/s", np.trace(tensors, axis1=1, axis2=2), 2.1e-3, 1e-15)

# Fig. 4(a): bottom to top cl 1 -> 0, cp 0 -> 1, cs = 0; e1 = x, e2 = y.
v = normalized(x, 1)
check_close("Fig. 4(a) cl = 1 - v", point_array(data, "Cl"), 1 - v, 1e-9)
check_close("Fig. 4(a) cp = v", point_array(data, "Cp"), v, 1e-9)
check_close("Fig. 4(a) cs = 0", point_array(data, "Cs"), 0, 1e-9)
e1 = point_array(data, "E1")
defined = v < 0.99  # at cp = 1 e1 is not defined (l1 = l2)
check_close("Fig. 4(a) |e1 . x| = 1 where cl > 0", np.abs(e1[defined, 0]), 1, 1e-9)
e3 = point_array(data, "E3")
check_close("Fig. 4(a) |e3 . z| = 1 (plane of planar diffusion is x-y)",
            np.abs(e3[v > 0.01, 2]), 1, 1e-9)

# MinimumLinearity keeps e1 defined: cl = m + (1 - m)(1 - v).
data, x = build(Pattern=0, Dimensions=[4, 11, 3], MinimumLinearity=0.2)
v = normalized(x, 1)
check_close("Fig. 4(a) with m = 0.2: cl", point_array(data, "Cl"), 0.2 + 0.8 * (1 - v), 1e-9)
check_close("Fig. 4(a) with m = 0.2: cp", point_array(data, "Cp"), 0.8 * v, 1e-9)

# Fig. 4(b): cl 1 -> 0, cs 0 -> 1, cp = 0.
data, x = build(Pattern=1, Dimensions=[4, 11, 3])
v = normalized(x, 1)
check_close("Fig. 4(b) cl = 1 - v", point_array(data, "Cl"), 1 - v, 1e-9)
check_close("Fig. 4(b) cs = v", point_array(data, "Cs"), v, 1e-9)
check_close("Fig. 4(b) cp = 0", point_array(data, "Cp"), 0, 1e-9)
ln = point_array(data, "NormalizedEigenvalues")
check_close("Fig. 4(b) ln2 = ln3 (no preferred direction around e1)", ln[:, 1], ln[:, 2], 1e-9)

# Fig. 4(c): cp = 1; the plane's normal e3 turns from z (left) to -y or y (right).
data, x = build(Pattern=2, Dimensions=[13, 4, 3])
u = normalized(x, 0)
theta = 0.5 * np.pi * u
check_close("Fig. 4(c) cp = 1", point_array(data, "Cp"), 1, 1e-9)
e3 = point_array(data, "E3")
normal = np.stack([np.zeros_like(theta), -np.sin(theta), np.cos(theta)], axis=1)
check_close("Fig. 4(c) plane normal e3 = (0, -sin t, cos t), t = pi/2 u",
            np.abs(np.sum(e3 * normal, axis=1)), 1, 1e-9)

# Circles: e1 is azimuthal around z inside the annulus.
data, x = build(Pattern=3, Dimensions=[21, 21, 3])
r = np.hypot(x[:, 0], x[:, 1])
R = 0.5 * min(np.ptp(x[:, 0]), np.ptp(x[:, 1]))
inside = (r >= 0.2 * R) & (r <= 0.9 * R)
phi_hat = np.stack([-x[:, 1], x[:, 0], np.zeros_like(r)], axis=1) / np.maximum(r, 1e-12)[:, None]
e1 = point_array(data, "E1")
check_close("Circles |e1 . phi| = 1", np.abs(np.sum(e1 * phi_hat, axis=1))[inside], 1, 1e-9)
check_close("Circles eigenvalues = bundle eigenvalues",
            point_array(data, "Eigenvalues")[inside], [[1.7e-3, 0.5e-3, 0.3e-3]], 1e-15)

# Helix: e1 = normalize(r phi + c z), c = pitch / (2 pi).
data, x = build(Pattern=4, Dimensions=[21, 21, 5], HelixPitch=30.0)
r = np.hypot(x[:, 0], x[:, 1])
inside = (r >= 0.2 * R) & (r <= 0.9 * R)
c = 30.0 / (2 * np.pi)
tangent = np.stack([-x[:, 1], x[:, 0], np.full_like(r, c)], axis=1)
tangent /= np.linalg.norm(tangent, axis=1)[:, None]
e1 = point_array(data, "E1")
check_close("Helix |e1 . tangent| = 1", np.abs(np.sum(e1 * tangent, axis=1))[inside], 1, 1e-9)

# Oblique bundle: e1 = normalize(BundleDirection) everywhere without background.
data, x = build(Pattern=5, Dimensions=[7, 7, 7], BundleDirection=[1, -2, 2])
e1 = point_array(data, "E1")
check_close("Oblique |e1 . d| = 1", np.abs(e1 @ (np.array([1, -2, 2]) / 3.0)), 1, 1e-9)

# Oblique bundle with background: isotropic (FA = 0) outside the cylinder.
data, x = build(Pattern=5, Dimensions=[15, 15, 15], Background=1, BackgroundDiffusivity=1e-3)
fa = point_array(data, "FA")
md = point_array(data, "MeanDiffusivity")
check(np.any(fa < 1e-12) and np.any(fa > 0.5), "background: isotropic and bundle voxels both there")
check_close("background MD = BackgroundDiffusivity", md[fa < 1e-12], 1e-3, 1e-15)

# Crossing: the overlap at the centre is planar, the arms linear.
data, x = build(Pattern=6, Dimensions=[21, 21, 5])
cl, cp = point_array(data, "Cl"), point_array(data, "Cp")
centre = np.argmin(np.linalg.norm(x, axis=1))
check(cp[centre] > cl[centre], "crossing centre: cp %.2f > cl %.2f" % (cp[centre], cl[centre]))
arm = np.argmin(np.linalg.norm(x - np.array([0.7 * x[:, 0].max(), 0, 0]), axis=1))
check(cl[arm] > cp[arm], "crossing arm: cl %.2f > cp %.2f" % (cl[arm], cp[arm]))

# Brain-like: dense enough for performance work.
data, x = build(Pattern=7, Dimensions=[48, 48, 24])
fa = point_array(data, "FA")
check(np.mean(fa > 0.4) >= 0.4, "brain-like: %.0f%% of voxels have FA > 0.4" % (100 * np.mean(fa > 0.4)))

# Noise: deterministic per seed, different across seeds, centred.
a = point_array(dtitest.fetch(simple.DTIPhantom(Pattern=5, NoiseLevel=0.1, NoiseSeed=7)), "Tensors")
b = point_array(dtitest.fetch(simple.DTIPhantom(Pattern=5, NoiseLevel=0.1, NoiseSeed=7)), "Tensors")
c = point_array(dtitest.fetch(simple.DTIPhantom(Pattern=5, NoiseLevel=0.1, NoiseSeed=8)), "Tensors")
clean = point_array(dtitest.fetch(simple.DTIPhantom(Pattern=5)), "Tensors")
check(np.array_equal(a, b), "same noise seed, identical volume")
check(not np.array_equal(a, c), "different noise seed, different volume")
sigma = np.std((a - clean)[:, 0])
check(abs(sigma / (0.1 * 0.7e-3) - 1) < 0.1, "noise std %.3g ~ 0.1 x MD (diagonal)" % sigma)

dtitest.finish()
