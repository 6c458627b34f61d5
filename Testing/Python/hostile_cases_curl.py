"""Hostile cases of DTI Spiral Curl: degenerate fibers (empty, one point, identical and
duplicate points, NaN and huge points), bad tensors, wrong cells (vertices, polygons), composite
inputs, and every numeric property and enumeration at and beyond its range."""
import numpy as np

from hostile_context import GOOD, INF, NAN, sweep
from hostile_cases_sources import tensor_rows
from hostile_driver import Case

WORDS = ("fiber", "point", "tensor", "Tensors", "line")


def curl(context, source, **properties):
    settings = dict(ComputeDisplacement=1)
    settings.update(properties)
    return context.simple.DTISpiralCurl(Input=source, **settings)


def fiber_cases():
    cases = []
    line = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    fibers = {
        "no fibers": [],
        "one point": [[[1.0, 2, 3]]],
        "two identical points": [[[1.0, 2, 3], [1.0, 2, 3]]],
        "duplicate points inside": [[[0.0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0]]],
        "all points identical, 100 of them": [np.tile([5.0, 5, 5], (100, 1))],
        "NaN point": [[[0.0, 0, 0], [NAN, 0, 0], [2, 0, 0]]],
        "Inf point": [[[0.0, 0, 0], [INF, 0, 0], [2, 0, 0]]],
        "coordinates 1e300": [line * 1e300],
        "coordinates 1e30": [line + 1e30],
        "coordinates 1e-300 apart": [line * 1e-300],
        "one fiber 1e6 long": [[[0.0, 0, 0], [1e6, 0, 0]]],
        "back and forth": [[[0.0, 0, 0], [1, 0, 0], [0, 0, 0], [1, 0, 0]]],
        "a good and an empty fiber": [line, np.zeros((0, 3))],
    }
    for label, data in fibers.items():
        # 1e6 mm at 16 samples per 2 pi mm: 2.5e6 vertices, ~1 GB (the output's size, not a leak)
        cases.append(Case("DTISpiralCurl.%s" % label, "DTISpiralCurl",
                          lambda c, f=data: curl(c, c.poly(f)), words=WORDS,
                          max_mb=1500 if "1e6" in label else 600))
    for label, row in tensor_rows().items():
        cases.append(Case("DTISpiralCurl.tensors=%s" % label, "DTISpiralCurl",
                          lambda c, r=row: curl(c, c.poly(c.straight(2), tensors=r)),
                          words=WORDS, nonfinite_ok=("Tensors",)))
    six = [1.7e-3, 3e-4, 3e-4, 0, 0, 0]
    cases.append(Case("DTISpiralCurl.6 components", "DTISpiralCurl",
                      lambda c: curl(c, c.poly(c.straight(2), tensors=six)), expect="ok"))
    for count in (1, 3, 7):
        cases.append(Case("DTISpiralCurl.%d components" % count, "DTISpiralCurl",
                          lambda c, n=count: curl(c, c.poly(c.straight(2),
                                                            tensors=np.full(n, 1e-3)),
                                                  Tensors=["POINTS", "Tensors"]),
                          expect="error", words=("component",)))
    cases.append(Case("DTISpiralCurl.cell tensors", "DTISpiralCurl",
                      lambda c: curl(c, c.producer(_cell_tensors(c)), Tensors=["CELLS", "CT"]),
                      expect="error", words=("point", "Cell Data to Point Data")))
    cases.append(Case("DTISpiralCurl.no tensors", "DTISpiralCurl",
                      lambda c: curl(c, c.poly(c.straight(2), tensors=None)),
                      expect="error", words=("tensor",)))
    for kind in ("verts", "polys"):
        cases.append(Case("DTISpiralCurl.%s instead of lines" % kind, "DTISpiralCurl",
                          lambda c, k=kind: curl(c, c.poly(c.straight(2), kind=k)),
                          words=WORDS + ("cell",)))
    cases.append(Case("DTISpiralCurl.multiblock with empty and None blocks", "DTISpiralCurl",
                      lambda c: curl(c, c.multiblock([c.poly_data(c.straight(2)), None,
                                                      c.poly_data([])])), words=WORDS))
    cases.append(Case("DTISpiralCurl.multiblock of image data", "DTISpiralCurl",
                      lambda c: curl(c, c.multiblock([c.image_data()])),
                      words=WORDS + ("vtkPolyData", "block")))
    cases.append(Case("DTISpiralCurl.on tracked fibers", "DTISpiralCurl",
                      lambda c: curl(c, c.tracked(MaximumLength=20.0)), expect="ok"))
    cases.append(Case("DTISpiralCurl.on an empty tracking output", "DTISpiralCurl",
                      lambda c: curl(c, c.tracked(StoppingThreshold=1.0)), words=WORDS))
    return cases


def property_cases():
    cases = []
    for prop, lo, hi, integer in (("Amplitude", 0.0, 1e6, False), ("Frequency", 0.01, 1e6, False),
                                  ("SamplesPerTurn", 3, 1000, True),
                                  ("RandomSeed", None, None, True)):
        def build(c, v, p=prop):
            return curl(c, c.poly(c.straight(2, 5, 5.0)), **{p: v})
        cases += sweep("DTISpiralCurl", prop, lo if lo is not None else 0,
                       hi if hi is not None else 2 ** 31 - 1, build, integer=integer,
                       words=(prop, "vertices", "memory"))
    cases += sweep("DTISpiralCurl", "AmplitudeMapping", 0, 1,
                   lambda c, v: curl(c, c.poly(c.straight(2)), AmplitudeMapping=v), integer=True,
                   enum=True)
    for i in (0, 1):
        def cp(c, v, i=i):
            value = [0.2, 0.8]
            value[i] = v
            return curl(c, c.poly(c.straight(2)), AmplitudeMapping=1, CpRange=value)
        cases += sweep("DTISpiralCurl", "CpRange", 0.0, 1.0, cp, component=i,
                       words=("CpRange", "Cp Range"))
    cases.append(Case("DTISpiralCurl.CpRange reversed", "DTISpiralCurl",
                      lambda c: curl(c, c.poly(c.straight(2)), AmplitudeMapping=1,
                                     CpRange=[0.8, 0.2]), words=("CpRange", "Cp Range")))
    cases.append(Case("DTISpiralCurl.Frequency 1e4 SamplesPerTurn 1000", "DTISpiralCurl",
                      lambda c: curl(c, c.poly([[[0.0, 0, 0], [100, 0, 0]]]), Frequency=1e4,
                                     SamplesPerTurn=1000),
                      expect="error", words=("Frequency", "memory", "vertices")))
    for prop in ("RandomPhase", "CacheAnalysis", "ComputeDisplacement"):
        for value in (-1, 2):
            cases.append(Case("DTISpiralCurl.%s=%d" % (prop, value), "DTISpiralCurl",
                              lambda c, p=prop, v=value: curl(c, c.poly(c.straight(2)),
                                                              **{p: v}), words=(prop,)))
    return cases


def _cell_tensors(context):
    from hostile_context import vtk_array
    data = context.poly_data(context.straight(2), tensors=None)
    data.GetCellData().AddArray(vtk_array("CT", np.tile(GOOD, (2, 1))))
    data.GetCellData().SetActiveTensors("CT")
    return data


def cases():
    return fiber_cases() + property_cases()
