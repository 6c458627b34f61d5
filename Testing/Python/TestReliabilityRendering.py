"""Illuminated Shadowed Lines on degenerate input and absurd parameters:

- a zero-length fiber (all points identical) draws nothing on screen and casts no shadow,
  while a short real segment and a segment seen end-on from the light (a point in the map,
  but a real line) still do;
- ShadowMapSize 0 or negative is not ignored silently: a warning says what is used instead
  (the smallest map of the property's range), once per value set, and the map is redrawn at
  that size; sizes inside the range give no warning.
"""
import numpy as np

import dtitest
import linetest
from dtitest import CapturedErrors, check

simple = dtitest.load_plugin()

SIZE = 400
SCALE = 11.0  # half the view height in mm: 400 / 22 = 18.2 pixels per mm
LOWER = linetest.line([-10, 0, 0], [10, 0, 0], 101)
CASTERS = {
    "nothing": [],
    "a zero-length fiber": [np.array([[0.0, 0, 3], [0.0, 0, 3]])],
    "a zero-length fiber of 4 points": [np.array([[0.0, 0, 3]] * 4)],
    "a 0.5 mm segment": [np.array([[0.0, 0, 3], [0.5, 0, 3]])],
    "a 0.5 mm segment end-on to the light": [np.array([[0.0, 0, 3], [0.5, 0, 3.5]])],
}


def render(name, casters):
    v = linetest.view((SIZE, SIZE))
    source = linetest.polylines([LOWER] + casters)
    d = linetest.show_lines(source, v, Ambient=0.1, LineWidth=6, LightMode="Fixed in World",
                            LightDirection=[1, 0, 1], ShadowStrength=1.0, EnableShadows=1)
    linetest.camera(v, [0, 0, 50], parallel_scale=SCALE)
    image = linetest.capture(v, "ReliabilityRendering_" + name.replace(" ", "_"))
    simple.Delete(d)
    simple.Delete(v)
    simple.Delete(source)
    return image.max(axis=2) * 255.0


def shadowed_pixels(gray):
    """Dark pixels on the lower fiber where a caster at x in [0, 0.5], z = 3 casts its shadow
    along the light (x - 3 in [-3, -2.5]): columns for x in [-6, -0.5], left of every caster
    as drawn on screen."""
    c0 = int(linetest.world_to_pixel(v_probe, -6.0, 0)[0])
    c1 = int(linetest.world_to_pixel(v_probe, -0.5, 0)[0])
    rows = gray[SIZE // 2 - 2: SIZE // 2 + 3, c0:c1].max(axis=0)
    return int(np.count_nonzero(rows < 0.6 * rows.max())), rows.max()


v_probe = linetest.view((SIZE, SIZE))
linetest.camera(v_probe, [0, 0, 50], parallel_scale=SCALE)
results = {}
for name, casters in CASTERS.items():
    gray = render(name, casters)
    dark, lit = shadowed_pixels(gray)
    outside = gray.copy()
    outside[SIZE // 2 - 10: SIZE // 2 + 10] = 0
    results[name] = (dark, lit, int(np.count_nonzero(outside > 8)))
    print("    %-40s dark pixels in the shadow window: %3d (lit %.0f), drawn elsewhere: %d"
          % (name, dark, lit, results[name][2]))
simple.Delete(v_probe)

check(results["nothing"][0] == 0, "no caster: the lower fiber is lit along the window")
check(results["nothing"][1] > 100, "the lower fiber is drawn and lit (%.0f)" % results["nothing"][1])
for name in ("a zero-length fiber", "a zero-length fiber of 4 points"):
    check(results[name][0] == 0, "%s casts no shadow (%d dark pixels)" % (name, results[name][0]))
    check(results[name][2] == 0, "%s draws nothing on screen" % name)
for name in ("a 0.5 mm segment", "a 0.5 mm segment end-on to the light"):
    check(results[name][0] >= 3, "%s still casts a shadow (%d dark pixels)"
          % (name, results[name][0]))

# --- ShadowMapSize out of range -----------------------------------------------------------------
ph = simple.DTIPhantom(Pattern="Helix", Dimensions=[24, 24, 12])
tracking = simple.DTIFiberTracking(Input=ph, SeedingMode=1)
v = linetest.view((400, 300))
d = simple.Show(tracking, v)
d.SetRepresentationType("Illuminated Shadowed Lines")
simple.ResetCamera(v)


def map_renders():
    d.SMProxy.UpdatePropertyInformation()
    return d.SMProxy.GetProperty("ShadowMapRenderCount").GetElement(0)


counts = {}
for size in (2048, 16, 0, -5, 512):
    with CapturedErrors() as log:
        d.ShadowMapSize = size
        simple.Render(v)
    counts[size] = (map_renders(), log.text)
    print("    ShadowMapSize %5d -> ShadowMapRenderCount %d" % (size, counts[size][0]))
for size in (16, 0, -5):
    check("ShadowMapSize %d" % size in counts[size][1] and "using 256" in counts[size][1],
          "ShadowMapSize %d: a warning says 256 is used (got %r)" % (size, counts[size][1][:200]))
for size in (2048, 512):
    check("ShadowMapSize" not in counts[size][1], "ShadowMapSize %d: no warning" % size)
check(counts[16][0] > counts[2048][0], "a map is drawn at 256 after 2048 (count %d -> %d)"
      % (counts[2048][0], counts[16][0]))
check(counts[512][0] > counts[-5][0], "512 after the clamped sizes redraws the map")
with CapturedErrors() as log:
    simple.Render(v)
    simple.Render(v)
check("ShadowMapSize" not in log.text, "the warning is given once, not at every render")

linetest.finish()
