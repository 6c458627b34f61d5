"""Illuminated Shadowed Lines on a phantom bundle of helices, compared with baselines that were
looked at: no lighting, line lighting, lighting + shadows (the paper's Fig. 1 a-c), tangent
colouring (Fig. 2) and colouring by a point array through the lookup table. Beside the
baselines, checks that cannot be fooled by one: each step changes the picture the way it
should (lighting varies the brightness of a solid-coloured bundle, shadows only darken,
tangent colours follow |T|)."""
import numpy as np

import dtitest
import linetest
from dtitest import check

simple = dtitest.load_plugin()

bundle = linetest.polylines(linetest.helix_bundle())
v = linetest.view((400, 400), parallel=False)
v.Background = [0.1, 0.1, 0.15]
linetest.camera(v, (30, -32, 38), focal=(0, 0, 6), up=(0, 0, 1))
v.CameraViewAngle = 30
d = linetest.show_lines(bundle, v, LineWidth=3, Ambient=0.15, Diffuse=0.75, Specular=0.4,
                        SpecularPower=20, EnableShadows=0, LineLighting=0)
d.AmbientColor = d.DiffuseColor = [1.0, 0.85, 0.55]


def grey(image):
    return image.mean(axis=2)


flat = linetest.capture(v, "IlluminatedLines_flat")
linetest.compare_baseline(flat, "IlluminatedLines_flat")
d.LineLighting = 1
lit = linetest.capture(v, "IlluminatedLines_lit")
linetest.compare_baseline(lit, "IlluminatedLines_lit")
d.EnableShadows = 1
d.ShadowStrength = 0.7
shadowed = linetest.capture(v, "IlluminatedLines_shadowed")
linetest.compare_baseline(shadowed, "IlluminatedLines_shadowed")

lines = grey(flat) > 0.3
check(lines.mean() > 0.05, "the bundle covers %.0f%% of the view" % (100 * lines.mean()))
flat_values = grey(flat)[lines]
lit_values = grey(lit)[lines]
check(np.std(flat_values) < 0.05, "unlit: one flat colour (std %.3f)" % np.std(flat_values))
check(np.std(lit_values) > 2 * np.std(flat_values) + 0.05,
      "lit: the brightness varies with the tangent (std %.3f)" % np.std(lit_values))
same_coverage = np.mean(lines == (grey(shadowed) > 0.12))
check(same_coverage > 0.97, "shadows do not move or remove lines (%.1f%% of pixels agree)"
      % (100 * same_coverage))
darker = grey(shadowed)[lines] - lit_values
check(np.mean(darker < -0.1) > 0.05,
      "shadows darken part of the bundle (%.0f%% of its pixels)" % (100 * np.mean(darker < -0.1)))
check(np.percentile(darker, 99) < 0.02, "shadows never brighten")

d.EnableShadows = 0
d.TangentColoring = 1
tangent = linetest.capture(v, "IlluminatedLines_tangent")
linetest.compare_baseline(tangent, "IlluminatedLines_tangent")
# Helices around z climb slowly: the tangents are mostly in the x-y plane, so blue (z) is
# the weakest channel on average.
channels = tangent[lines].mean(axis=0)
check(channels[2] < channels[0] and channels[2] < channels[1],
      "tangent colouring: |T_z| (blue) is the smallest on helices around z (%s)" % channels)
d.TangentColoring = 0

simple.ColorBy(d, ("POINTS", "ArcLength"))
lut = simple.GetColorTransferFunction("ArcLength")
lut.ApplyPreset("Viridis (matplotlib)", True)
lut.RescaleTransferFunction(0.0, 60.0)
scalars = linetest.capture(v, "IlluminatedLines_scalars")
linetest.compare_baseline(scalars, "IlluminatedLines_scalars")
check(np.std(scalars[lines], axis=0).max() > 0.1, "colouring by ArcLength varies the colour")

linetest.finish()
