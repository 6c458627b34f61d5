"""DTI Fiber Tracking on SlicerDMRI's helix (Testing/Data/nrrd/helix-DTI.nhdr, a copy of
/work/shared/data/slicer-helix) through the DTI NRRD Reader: the fibers follow the helix.

The helix: the bundle's voxels (the file's Mask) lie around the z axis at radius 50 mm, two turns
from z = -100 to 100 mm (pitch 100 mm); the test fits these numbers to the voxel positions first
(independent of the tensors), then checks, for every integrator, seeding every Mask voxel:
- the fibers' tangents against the exact helix tangent (and no worse than the voxels' own e1);
- every fiber point stays in the bundle's tube around the helix (radius and height);
- long fibers wind around the axis: the angle they sweep matches their length;
- the ends: only LeftMask, LowAnisotropy or LeftVolume (never invalid tensors, undefined
  directions or curvature stops), most on LeftMask;
and that the same tangent check fails when the measurement frame is ignored."""
import numpy as np

import dtitest
import nrrdtest
from dtitest import check
from vtkmodules.util.numpy_support import vtk_to_numpy

simple = dtitest.load_plugin()

REASONS = ["Seed", "LowAnisotropy", "HighCurvature", "MaximumLength", "MaximumSteps",
           "LeftVolume", "LeftMask", "InvalidTensor", "UndefinedDirection"]
RADIUS, PITCH, Z0 = 50.0, 100.0, -100.0  # the helix z = Z0 + PITCH theta / (2 pi)
RISE = PITCH / (2 * np.pi)                # mm of z per radian
ARC_PER_RADIAN = np.hypot(RADIUS, RISE)   # mm of helix per radian around the axis


def helix_tangent(p):
    """Unit tangent of the helix family (axis z, rise RISE per radian) through points p."""
    theta = np.arctan2(p[:, 1], p[:, 0])
    r = np.hypot(p[:, 0], p[:, 1])
    t = np.stack([-np.sin(theta) * r, np.cos(theta) * r, np.full(len(p), RISE)], axis=1)
    return t / np.linalg.norm(t, axis=1)[:, None]


def height_offset(p):
    """z of p minus the helix's z at p's azimuth (the nearest turn), mm."""
    theta = np.arctan2(p[:, 1], p[:, 0])
    d = (p[:, 2] - Z0 - RISE * theta) / PITCH
    return (d - np.round(d)) * PITCH


# --- The helix, from the Mask voxels' positions alone. ---
image, errors = nrrdtest.read(nrrdtest.HELIX)
check("ERROR" not in errors, "helix loads without errors")
inside = nrrdtest.array(image, "Mask") > 0.5
voxels = nrrdtest.world_points(image)[inside]
radius = np.hypot(voxels[:, 0], voxels[:, 1])
order = np.argsort(voxels[:, 2])
theta = np.unwrap(np.arctan2(voxels[order, 1], voxels[order, 0]))
rise, z0 = np.polyfit(theta, voxels[order, 2], 1)
print("Mask voxels: radius %.2f +- %.2f mm, z = %.2f + %.3f theta (pitch %.2f mm), %.2f turns"
      % (radius.mean(), radius.std(), z0, rise, 2 * np.pi * rise, np.ptp(theta) / (2 * np.pi)))
check(abs(radius.mean() - RADIUS) < 2.0 and radius.std() < 6.0,
      "the bundle lies at radius %.1f mm (expected %g) around the z axis" % (radius.mean(), RADIUS))
check(abs(2 * np.pi * rise - PITCH) < 3.0 and abs(z0 - Z0) < 3.0,
      "pitch %.1f mm (expected %g), start z %.1f (expected %g)" % (2 * np.pi * rise, PITCH, z0, Z0))
check(abs(np.ptp(theta) / (2 * np.pi) - 2.0) < 0.1, "two turns")
voxel_e1 = nrrdtest.e1(nrrdtest.array(image, "Tensors").reshape(-1, 3, 3)[inside])
voxel_cos = np.abs(np.sum(voxel_e1 * helix_tangent(voxels), axis=1))
print("voxels' own e1 against the helix tangent: mean |cos| %.4f" % voxel_cos.mean())


def track(method, apply_frame=1):
    reader = simple.DTINrrdReader(FileName=nrrdtest.HELIX, ApplyMeasurementFrame=apply_frame)
    tracking = simple.DTIFiberTracking(Input=reader, MaskArray="Mask", SeedingMode="Volume",
                                       IntegrationMethod=method, StepUnit="Millimetres",
                                       StepSize=1.0, Tolerance=1e-4)
    out = dtitest.fetch(tracking)
    points = vtk_to_numpy(out.GetPoints().GetData())
    offsets = vtk_to_numpy(out.GetLines().GetOffsetsArray())
    lines = [points[a:b] for a, b in zip(offsets[:-1], offsets[1:])]
    cells = out.GetCellData()
    return (lines, vtk_to_numpy(cells.GetArray("Length")),
            vtk_to_numpy(cells.GetArray("TerminationReason")))


def tangent_cosines(lines):
    cosines = []
    for p in lines:
        if len(p) >= 3:
            t = np.gradient(p, axis=0)
            t /= np.linalg.norm(t, axis=1)[:, None]
            cosines.append(np.abs(np.sum(t * helix_tangent(p), axis=1)))
    return np.concatenate(cosines)


for method in ("Euler", "Runge-Kutta 2", "Runge-Kutta 4", "Runge-Kutta 4-5 (adaptive)"):
    lines, length, reasons = track(method)
    points = np.concatenate(lines)
    check(len(lines) == int(inside.sum()), "%s: one fiber per Mask voxel (%d)" % (method, len(lines)))
    check(np.all(np.isfinite(points)), "%s: no NaN" % method)
    cosines = tangent_cosines(lines)
    print("%s: %d fibers, mean length %.1f mm (max %.1f), tangent against the helix: mean |cos| "
          "%.4f, 5th percentile %.4f" % (method, len(lines), length.mean(), length.max(),
                                         cosines.mean(), np.percentile(cosines, 5)))
    check(cosines.mean() > 0.95 and np.percentile(cosines, 5) > 0.9,
          "%s: the fibers' tangents follow the helix (mean |cos| %.3f > 0.95)"
          % (method, cosines.mean()))
    check(cosines.mean() >= voxel_cos.mean() - 0.01,
          "%s: the fibers follow the helix no worse than the voxels' e1 do" % method)
    r = np.hypot(points[:, 0], points[:, 1])
    dz = np.abs(height_offset(points))
    print("  radius %.1f .. %.1f mm, height off the helix max %.1f mm" % (r.min(), r.max(), dz.max()))
    check(r.min() > RADIUS - 12.0 and r.max() < RADIUS + 12.0 and dz.max() < 16.0,
          "%s: every point stays in the bundle's tube (radius 50 +- 12 mm, height +- 16 mm: "
          "about one voxel beyond the Mask's extent)" % method)
    long = [(p, l) for p, l in zip(lines, length) if l > 30.0]
    check(len(long) > 50, "%s: %d fibers longer than 30 mm" % (method, len(long)))
    ratios = []
    for p, l in long:
        swept = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
        ratios.append(abs(swept[-1] - swept[0]) * ARC_PER_RADIAN / l)
    print("  long fibers: helix arc of the angle swept / fiber length %.3f .. %.3f"
          % (min(ratios), max(ratios)))
    check(min(ratios) > 0.8 and max(ratios) < 1.02,
          "%s: long fibers wind around the axis as the helix does (swept angle x %.1f mm per "
          "radian within 0.8-1.02 of their length)" % (method, ARC_PER_RADIAN))
    names = sorted(set(REASONS[k] for k in reasons.ravel()))
    print("  end reasons:", {n: int(np.sum(reasons == REASONS.index(n))) for n in names})
    check(set(names) <= {"LeftMask", "LowAnisotropy", "LeftVolume"},
          "%s: fibers end on leaving the Mask, low FA or the volume only (%s)" % (method, names))
    check(np.mean(reasons == REASONS.index("LeftMask")) > 0.6,
          "%s: most ends are the Mask's boundary" % method)

# The same tangent test fails with the measurement frame ignored: it is not satisfied by chance.
lines, length, reasons = track("Runge-Kutta 4", apply_frame=0)
wrong = tangent_cosines(lines)
print("frame ignored: mean |cos| %.4f, mean length %.1f mm" % (wrong.mean(), length.mean()))
check(wrong.mean() < 0.6, "with the measurement frame ignored the fibers do not follow the helix")

dtitest.finish()
