"""Hostile cases of DTI Tract Profile: degenerate fibers (empty, one point, identical and
duplicate points, NaN and huge points), bad values (NaN, Inf, 1e300), wrong arrays and cells,
composite input, and every numeric property and enumeration at and beyond its range. The
checked output is the core fiber (port 1, through Merge Blocks), which carries every column of
the profile's table as a point array: finite there means finite in the table."""
import numpy as np

from hostile_context import INF, NAN, sweep
from hostile_driver import Case

WORDS = ("fiber", "point", "array", "Scalars", "NumberOfNodes", "Orientation", "OrientTowards",
         "vtkPolyData")
PROXY = "DTITractProfile"


def profile(context, source, **properties):
    """The profile of `source`; returned: its core fiber (port 1) as a dataset to inspect."""
    settings = dict(Scalars=["POINTS", "V"])
    settings.update(properties)
    simple = context.simple
    tract = simple.DTITractProfile(Input=source, **settings)
    return simple.MergeBlocks(Input=simple.OutputPort(tract, 1))


def fibers_with_values(context, fibers, values=None, kind="lines"):
    """Polylines with the point array V (default: each point's x)."""
    fibers = [np.asarray(f, dtype=float).reshape(-1, 3) for f in fibers]
    if values is None:
        values = np.concatenate([f[:, 0] for f in fibers]) if fibers else np.zeros(0)
    return context.poly(fibers, tensors=None, kind=kind, extra={"V": np.asarray(values, float)})


def fiber_cases():
    line = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    fibers = {
        "no fibers": [],
        "one point": [[[1.0, 2, 3]]],
        "two identical points": [[[1.0, 2, 3], [1.0, 2, 3]]],
        "duplicate points inside": [[[0.0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0]]],
        "all points identical, 100 of them": [np.tile([5.0, 5, 5], (100, 1))],
        "NaN point": [[[0.0, 0, 0], [NAN, 0, 0], [2, 0, 0]]],
        "Inf point": [[[0.0, 0, 0], [INF, 0, 0], [2, 0, 0]]],
        "coordinates 1e300": [line * 1e300, line * 1e300 + 1e300],
        "coordinates 1e30": [line + 1e30, line + 2e30],
        "coordinates 1e-300 apart": [line * 1e-300, line * 1e-300 + 1e-300],
        "one fiber 1e6 long": [[[0.0, 0, 0], [1e6, 0, 0]]],
        "back and forth": [[[0.0, 0, 0], [1, 0, 0], [0, 0, 0], [1, 0, 0]]],
        "a good and an empty fiber": [line, np.zeros((0, 3))],
        "identical fibers": [line, line, line],
        "fibers at +-1e308": [line + 1.7e308 - 3, line - 1.7e308],
    }
    cases = []
    for label, data in fibers.items():
        cases.append(Case("%s.%s" % (PROXY, label), PROXY,
                          lambda c, f=data: profile(c, fibers_with_values(c, f)), words=WORDS))
    straight = [np.c_[np.linspace(0, 10, 6), np.full(6, y), np.zeros(6)] for y in (0, 1, 2)]
    for label, value in (("NaN", NAN), ("Inf", INF), ("-Inf", -INF), ("1e300", 1e300),
                         ("-1.7e308", -1.7e308), ("1e-300", 1e-300)):
        every = np.full(18, value)
        some = np.r_[np.arange(17.0), value]
        for which, values in (("every", every), ("one", some)):
            cases.append(Case("%s.values=%s at %s point" % (PROXY, label, which), PROXY,
                              lambda c, v=values: profile(c, fibers_with_values(c, straight, v)),
                              words=WORDS))
    cases += array_cases(straight)
    return cases


def array_cases(straight):
    cases = []
    for count in (0, 2, 3, 9):
        def build(c, n=count):
            data = c.poly_data(straight, tensors=None,
                               extra={"V": np.ones((18, n)) if n else np.ones((18, 0))})
            return profile(c, c.producer(data))
        cases.append(Case("%s.%d components" % (PROXY, count), PROXY, build, expect="error",
                          words=("component", "array")))
    cases.append(Case("%s.missing array" % PROXY, PROXY,
                      lambda c: profile(c, fibers_with_values(c, straight), Scalars=["POINTS",
                                                                                     "Nope"]),
                      expect="error", words=("Nope",)))
    cases.append(Case("%s.nothing chosen, no FA" % PROXY, PROXY,
                      lambda c: profile(c, fibers_with_values(c, straight), Scalars=["POINTS",
                                                                                     ""]),
                      expect="error", words=("FA",)))
    for kind in ("verts", "polys"):
        cases.append(Case("%s.%s instead of lines" % (PROXY, kind), PROXY,
                          lambda c, k=kind: profile(c, fibers_with_values(c, straight, kind=k)),
                          expect="error", words=("no fibers",)))
    # ParaView runs a polydata filter block by block on a multiblock input (an empty block is
    # an input without fibers: its error is that of "no fibers").
    with_values = dict(tensors=None, extra={"V": np.arange(18.0)})
    cases.append(Case("%s.multiblock of fibers and None" % PROXY, PROXY,
                      lambda c: profile(c, c.multiblock([c.poly_data(straight, **with_values),
                                                         None])), expect="ok"))
    cases.append(Case("%s.on tracked fibers" % PROXY, PROXY,
                      lambda c: profile(c, c.tracked(MaximumLength=20.0), Scalars=["POINTS",
                                                                                   "FA"]),
                      expect="ok"))
    cases.append(Case("%s.on an empty tracking output" % PROXY, PROXY,
                      lambda c: profile(c, c.tracked(StoppingThreshold=1.0), Scalars=["POINTS",
                                                                                      "FA"]),
                      words=WORDS))
    return cases


def property_cases():
    straight = [np.c_[np.linspace(0, 10, 6), np.full(6, y), np.zeros(6)] for y in (0, 1, 2)]
    cases = sweep(PROXY, "NumberOfNodes", 2, 10000,
                  lambda c, v: profile(c, fibers_with_values(c, straight), NumberOfNodes=v),
                  integer=True, words=("NumberOfNodes",))
    cases += sweep(PROXY, "Orientation", 0, 1,
                   lambda c, v: profile(c, fibers_with_values(c, straight), Orientation=v),
                   integer=True, enum=True, words=("Orientation",))
    for i in range(3):
        def towards(c, v, i=i):
            point = [0.0, 0.0, 0.0]
            point[i] = v
            return profile(c, fibers_with_values(c, straight), Orientation=1,
                           OrientTowards=point)
        cases += sweep(PROXY, "OrientTowards", -1e6, 1e6, towards, component=i,
                       words=("OrientTowards",))
    return cases


def cases():
    return fiber_cases() + property_cases()
