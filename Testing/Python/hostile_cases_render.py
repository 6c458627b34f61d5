"""Hostile cases of the Illuminated Shadowed Lines representation, rendered offscreen in a
render view: empty input, one point, NaN and huge points, cells that are not lines, composite
and image inputs, and every display property at and beyond its range (ShadowMapSize extremes
included)."""
import numpy as np

from hostile_context import INF, NAN, sweep
from hostile_driver import Case


def fibers(context, count=4):
    return context.poly(context.straight(count, 10, 10.0), tensors=None)


def render(context, source=None, **properties):
    return context.render(source if source is not None else fibers(context), **properties)


def input_cases():
    line = np.array([[0.0, 0, 0], [1, 0, 0], [2, 1, 0]])
    inputs = {
        "empty polydata": lambda c: c.poly([], tensors=None),
        "one point": lambda c: c.poly([[[1.0, 2, 3]]], tensors=None),
        "two identical points": lambda c: c.poly([[[1.0, 2, 3], [1.0, 2, 3]]], tensors=None),
        "all fibers zero length": lambda c: c.poly([np.tile([1.0, 1, 1], (5, 1))] * 3,
                                                   tensors=None),
        "NaN point": lambda c: c.poly([[[0.0, 0, 0], [NAN, 0, 0], [2, 0, 0]]], tensors=None),
        "only NaN points": lambda c: c.poly([np.full((4, 3), NAN)], tensors=None),
        "Inf point": lambda c: c.poly([[[0.0, 0, 0], [INF, 0, 0], [2, 0, 0]]], tensors=None),
        "coordinates 1e300": lambda c: c.poly([line * 1e300], tensors=None),
        "coordinates 1e30": lambda c: c.poly([line + 1e30], tensors=None),
        "coordinates 1e-300": lambda c: c.poly([line * 1e-300], tensors=None),
        "fibers 1e-300 and 1e300 apart": lambda c: c.poly([line * 1e-300, line * 1e300],
                                                          tensors=None),
        "vertices only": lambda c: c.poly(c.straight(2), kind="verts", tensors=None),
        "polygons only": lambda c: c.poly(c.straight(2), kind="polys", tensors=None),
        "image data": lambda c: c.image(),
        "empty image": lambda c: c.image(dims=(0, 0, 0)),
        "multiblock with None and empty blocks": lambda c: c.multiblock(
            [c.poly_data(c.straight(2), tensors=None), None, c.poly_data([], tensors=None)]),
        "empty multiblock": lambda c: c.multiblock([]),
        "100000 one-point fibers": lambda c: c.poly(list(np.random.RandomState(0).rand(
            100000, 1, 3)), tensors=None),
        "tracked fibers": lambda c: c.tracked(MaximumLength=20.0),
        "spiral curls": lambda c: c.simple.DTISpiralCurl(Input=c.tracked(MaximumLength=20.0)),
    }
    cases = []
    for label, build in inputs.items():
        cases.append(Case("Representation.input %s" % label, "Representation",
                          lambda c, b=build: render(c, b(c)),
                          words=("point", "line", "finite", "NaN", "coordinates", "bounds")))
        if label in ("NaN point", "empty polydata", "coordinates 1e300", "one point"):
            cases.append(Case("Representation.input %s, tangent colours" % label,
                              "Representation",
                              lambda c, b=build: render(c, b(c), TangentColoring=1,
                                                        LightMode=1),
                              words=("point", "line", "finite", "NaN", "coordinates")))
    cases.append(Case("Representation.colour by a NaN array", "Representation",
                      lambda c: _colour_by_nan(c), words=("color", "array", "NaN")))
    return cases


def _colour_by_nan(context):
    data = context.poly_data(context.straight(2), tensors=None,
                             extra={"S": np.full(20, NAN)})
    source = context.producer(data)
    view = context.view()
    display = context.simple.Show(source, view)
    display.SetRepresentationType("Illuminated Shadowed Lines")
    context.simple.ColorBy(display, ("POINTS", "S"))
    context.simple.Render(view)
    return None


RANGES = [  # property, lo, hi, integer
    ("ShadowMapSize", 256, 16384, True), ("ShadowLineWidthFactor", 0.1, 16.0, False),
    ("ShadowStrength", 0.0, 1.0, False), ("LightAzimuth", -90.0, 90.0, False),
    ("LightElevation", -90.0, 90.0, False), ("LineWidth", 1.0, 64.0, False),
    ("SpecularPower", 0.0, 100.0, False), ("Opacity", 0.0, 1.0, False),
    ("Ambient", 0.0, 1.0, False), ("Diffuse", 0.0, 1.0, False), ("Specular", 0.0, 1.0, False),
]
ENUMS = [("LightMode", 1), ("EnableShadows", 1), ("LineLighting", 1), ("TangentColoring", 1)]


def property_cases():
    cases = []
    for prop, lo, hi, integer in RANGES:
        extra = {"LightMode": 0} if prop.startswith("Light") else {}
        if prop in ("Specular", "SpecularPower"):
            extra = {"Specular": 1.0}

        def build(c, v, p=prop, e=extra):
            settings = dict(e)
            settings[p] = v
            return render(c, **settings)
        words = (prop, "shadow map") if prop == "ShadowMapSize" else (prop,)
        cases += [case for case in sweep("Representation", prop, lo, hi, build, integer=integer,
                                         words=words, max_mb=1200)
                  if not (prop == "ShadowMapSize" and case.name.endswith("=-2147483648"))]
    for prop, hi in ENUMS:
        cases += sweep("Representation", prop, 0, hi, lambda c, v, p=prop: render(c, **{p: v}),
                       integer=True, enum=prop == "LightMode")
    vectors = {
        "LightDirection": ([0, 0, 0], [NAN, 0, 0], [INF, 1, 1], [1e300, 1e300, 1e300],
                           [1e-300, 0, 0]),
        "DiffuseColor": ([-1, 2, NAN], [INF, 0, 0], [0, 0, 0], [1, 1, 1], [2, -1, 0.5]),
        "AmbientColor": ([0, 0, 0], [1, 1, 1], [NAN, 0, 0]),
        "SpecularColor": ([0, 0, 0], [1e300, 1, 1]),
        "Scale": ([0, 0, 0], [NAN, 1, 1], [1e300, 1, 1]),
        "Position": ([NAN, 0, 0], [1e300, 0, 0]),
        "Orientation": ([NAN, 0, 0], [1e300, 0, 0]),
        "UserTransform": ([0] * 16, [NAN] * 16),
    }
    for prop, values in vectors.items():
        for value in values:
            settings = {prop: value}
            if prop == "LightDirection":
                settings["LightMode"] = 1
            cases.append(Case("Representation.%s=%r" % (prop, value), "Representation",
                              lambda c, s=settings: render(c, **s), words=(prop,)))
    cases.append(Case("Representation.shadows off, lighting off, tangent colours",
                      "Representation",
                      lambda c: render(c, EnableShadows=0, LineLighting=0, TangentColoring=1)))
    cases.append(Case("Representation.ShadowMapSize 16384, LineWidth 64, 1e300 points",
                      "Representation",
                      lambda c: render(c, c.poly([np.array([[0.0, 0, 0], [1, 1, 1]]) * 1e300],
                                                 tensors=None),
                                       ShadowMapSize=16384, LineWidth=64),
                      words=("point", "coordinates", "ShadowMapSize"), max_mb=2000))
    return cases


def cases():
    return input_cases() + property_cases()
