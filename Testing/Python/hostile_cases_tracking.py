"""Hostile cases of DTI Fiber Tracking: bad tensors, component counts, cell arrays, empty and
degenerate images and geometry, bad seed sources, and every numeric property and enumeration at
and beyond its range."""
import numpy as np

from hostile_context import GOOD, INF, NAN, sweep
from hostile_cases_sources import tensor_rows
from hostile_driver import Case

WORDS = ("tensor", "Tensors")


def track(context, source, **properties):
    settings = dict(MaximumLength=20.0)
    settings.update(properties)
    return context.simple.DTIFiberTracking(Input=source, **settings)


def tensor_cases():
    cases = []
    rows = tensor_rows()
    for label, row in rows.items():
        def build(c, r=row):
            values = np.tile(GOOD, (6 * 6 * 3, 1))
            values[::2] = r    # every other voxel bad
            return track(c, c.image(dims=(6, 6, 3), tensors=values))
        cases.append(Case("DTIFiberTracking.tensors=%s" % label, "DTIFiberTracking", build,
                          words=WORDS))
        cases.append(Case("DTIFiberTracking.tensors=%s everywhere" % label, "DTIFiberTracking",
                          lambda c, r=row: track(c, c.image(dims=(4, 4, 3), tensors=r)),
                          words=WORDS))
    cases.append(Case("DTIFiberTracking.6 components", "DTIFiberTracking",
                      lambda c: track(c, c.image(tensors=[1.7e-3, 3e-4, 3e-4, 0, 0, 0])),
                      expect="ok"))
    for count in (0, 1, 3, 7, 8, 12):
        cases.append(Case("DTIFiberTracking.%d components" % count, "DTIFiberTracking",
                          lambda c, n=count: track(c, c.image(tensors=np.full(n, 1e-3)),
                                                   Tensors=["POINTS", "T"]),
                          expect="error", words=("component",)))
    cases.append(Case("DTIFiberTracking.cell tensors only", "DTIFiberTracking",
                      lambda c: track(c, c.image(cell=True), Tensors=["CELLS", "T"]),
                      expect="error", words=("point",)))
    cases.append(Case("DTIFiberTracking.no tensors", "DTIFiberTracking",
                      lambda c: track(c, c.image(active=False), Tensors=["POINTS", "Nope"]),
                      expect="error", words=("Nope", "tensor")))
    return cases


def geometry_cases():
    cases = []
    images = {
        "empty image": dict(dims=(0, 0, 0)),
        "1x1x1": dict(dims=(1, 1, 1)),
        "1x7x1": dict(dims=(1, 7, 1)),
        "7x1x1 along e1": dict(dims=(7, 1, 1)),
        "2x2x1": dict(dims=(2, 2, 1)),
        "spacing 0": dict(spacing=(0, 1, 1)),
        "spacing negative": dict(spacing=(-1, 1, 1)),
        "spacing NaN": dict(spacing=(NAN, 1, 1)),
        "spacing Inf": dict(spacing=(INF, 1, 1)),
        "spacing 1e300": dict(spacing=(1e300, 1e300, 1e300)),
        "spacing 1e-300": dict(spacing=(1e-300, 1e-300, 1e-300)),
        "spacing 1e-120 1e120": dict(spacing=(1e-120, 1e120, 1)),
        "origin NaN": dict(origin=(NAN, 0, 0)),
        "origin -Inf": dict(origin=(0, -INF, 0)),
        "origin 1e300": dict(origin=(1e300, 0, 0)),
        "origin 1e17": dict(origin=(1e17, 0, 0)),
        "direction singular": dict(direction=[1, 0, 0, 1, 0, 0, 0, 0, 1]),
        "direction zero": dict(direction=np.zeros(9)),
        "direction NaN": dict(direction=[NAN, 0, 0, 0, 1, 0, 0, 0, 1]),
        "direction not orthogonal": dict(direction=[1, 0.5, 0, 0, 1, 0, 0, 0, 1]),
        "direction mirrored": dict(direction=[-1, 0, 0, 0, 1, 0, 0, 0, 1]),
    }
    for label, geometry in images.items():
        cases.append(Case("DTIFiberTracking.%s" % label, "DTIFiberTracking",
                          lambda c, g=geometry: track(c, c.image(**g)),
                          words=("spacing", "origin", "direction", "empty", "dimension",
                                 "voxel", "extent")))
    seeds = {
        "empty seed source": lambda c: c.poly([], tensors=None),
        "NaN seed point": lambda c: c.poly([[[NAN, 1, 1]], [[1, 1, 1]]], kind="verts",
                                           tensors=None),
        "Inf seed point": lambda c: c.poly([[[INF, 1, 1]]], kind="verts", tensors=None),
        "seed 1e300 away": lambda c: c.poly([[[1e300, 1, 1]]], kind="verts", tensors=None),
        "10000 seeds at one point": lambda c: c.poly([np.tile([1.0, 1.0, 1.0], (10000, 1))],
                                                     kind="verts", tensors=None),
        # The seeds carry active tensors of their own: the input's must still be tracked.
        "seed source with its own active tensors": lambda c: c.poly([[[1.0, 1, 1]]],
                                                                    kind="verts"),
        "seed image larger than the volume": lambda c: c.image(dims=(30, 30, 30),
                                                               origin=(-10, -10, -10)),
    }
    for label, build_seeds in seeds.items():
        cases.append(Case("DTIFiberTracking.%s" % label, "DTIFiberTracking",
                          lambda c, b=build_seeds: track(c, c.image(dims=(6, 6, 6)),
                                                         SeedSource=b(c)),
                          words=("seed", "Seed")))
    cases.append(Case("DTIFiberTracking.multiblock input", "DTIFiberTracking",
                      lambda c: track(c, c.multiblock([c.image_data()])),
                      words=("vtkImageData", "image", "input")))
    cases.append(Case("DTIFiberTracking.polydata input", "DTIFiberTracking",
                      lambda c: track(c, c.poly(c.straight())),
                      words=("vtkImageData", "image", "input")))
    return cases


RANGES = [  # property, lo, hi, integer
    ("SeedSliceIndex", -1, 7, True), ("SeedsPerVoxel", 1, 1000, True),
    ("RandomSeed", 0, None, True), ("StepSize", 1e-4, 10.0, False),
    ("MinimumStepSize", 1e-4, 10.0, False), ("MaximumStepSize", 1e-4, 100.0, False),
    ("Tolerance", 1e-12, 1.0, False), ("StoppingThreshold", 0.0, 1.0, False),
    ("MaximumAngle", 0.01, 90.0, False), ("MaximumLength", 1e-3, 1e4, False),
    ("MinimumLength", 0.0, 1e4, False), ("MaximumNumberOfSteps", 1, 1000000, True),
    ("NegativeEigenvalueTolerance", 0.0, 1.0, False),
]
ENUMS = [("SeedingMode", 1), ("SeedSliceAxis", 2), ("IntegrationMethod", 3), ("StepUnit", 1),
         ("StoppingMeasure", 1), ("TrackingDirection", 2), ("OutputPrecision", 1)]
ADAPTIVE = ("MinimumStepSize", "MaximumStepSize", "Tolerance")


def property_cases():
    cases = []
    for prop, lo, hi, integer in RANGES:
        extra = {"IntegrationMethod": 3} if prop in ADAPTIVE else {}
        if prop == "SeedSliceIndex":
            extra = {"SeedingMode": 1}
        if prop in ("MaximumLength", "MaximumNumberOfSteps", "StepSize"):
            extra = {"SeedingMode": 1, "SeedSliceIndex": 2}
        if prop == "SeedsPerVoxel":
            extra = {"SeedingMode": 1, "SeedSliceIndex": 2, "MaximumLength": 5.0}

        def build(c, v, p=prop, e=extra):
            settings = dict(MaximumLength=20.0)
            settings.update(e)
            settings[p] = v
            return c.tracked(**settings)
        cases += sweep("DTIFiberTracking", prop, lo, hi, build, integer=integer,
                       max_mb=1000)
    for prop, hi in ENUMS:
        cases += [case for case in sweep("DTIFiberTracking", prop, 0, hi,
                                         lambda c, v, p=prop: c.tracked(MaximumLength=20.0,
                                                                        **{p: v}),
                                         integer=True, enum=True)]
    for value in (-1, 2, 7):
        cases.append(Case("DTIFiberTracking.ComputeTensors=%d" % value, "DTIFiberTracking",
                          lambda c, v=value: c.tracked(ComputeTensors=v, ComputeE2=v,
                                                       ComputeArcLength=v),
                          words=("Compute",)))
    cases.append(Case("DTIFiberTracking.StepSize 10 voxels drops every fiber", "DTIFiberTracking",
                      lambda c: c.tracked(StepSize=10.0, MinimumLength=30.0),
                      expect="flagged", words=("fiber", "MinimumLength", "Minimum Length")))
    cases.append(Case("DTIFiberTracking.MinimumLength > 2 MaximumLength", "DTIFiberTracking",
                      lambda c: c.tracked(MaximumLength=5.0, MinimumLength=11.0),
                      expect="flagged", words=("MinimumLength", "Minimum Length")))
    cases.append(Case("DTIFiberTracking.MinimumStepSize > MaximumStepSize", "DTIFiberTracking",
                      lambda c: c.tracked(IntegrationMethod=3, MinimumStepSize=5.0,
                                          MaximumStepSize=0.1),
                      words=("StepSize", "Step Size")))
    cases.append(Case("DTIFiberTracking.mask of NaN", "DTIFiberTracking",
                      lambda c: track(c, c.producer(_with_mask(c, NAN)), MaskArray="M"),
                      words=("mask", "Mask")))
    cases.append(Case("DTIFiberTracking.mask with 3 components", "DTIFiberTracking",
                      lambda c: track(c, c.producer(_with_mask(c, 1.0, 3)),
                                      MaskArray="M"), words=("mask", "Mask")))
    return cases


def _with_mask(context, value, components=1):
    from hostile_context import vtk_array
    image = context.image_data()
    count = image.GetNumberOfPoints()
    image.GetPointData().AddArray(vtk_array("M", np.full((count, components), value)))
    return image


def cases():
    return tensor_cases() + geometry_cases() + property_cases()
