"""Illuminated Shadowed Lines, id shadow maps (Peeters et al. 2006, section 4.2), measured on
pixels: a line between the light and another darkens exactly the covered part of the far line
and never itself (nor the far line elsewhere, joints of 399 short segments included); the
shadow's place and width do not depend on the shadow map size, its edges get sharper; the
shadow line width factor and the shadow strength do what they say; a fiber that folds back
shadows itself; the map is redrawn only when something it depends on changes."""
import numpy as np

import dtitest
import linetest
from dtitest import check, check_close

simple = dtitest.load_plugin()

SIZE = 600
SCALE = 12.0                        # half the view height, world units
PIXEL = 2 * SCALE / SIZE            # world units per pixel
WIDTH = 6                           # line width, pixels
ALPHA = np.radians(30)              # light tilted from +z toward +x
HEIGHT = 5.0                        # the near line's height above the far line
KA, KD = 0.2, 0.8
LIT_FAR = KA + KD * np.sqrt(1 - np.sin(ALPHA) ** 2)  # far line along x: L.T = sin(alpha)
LIT_NEAR = KA + KD                                   # near line along y: L.T = 0

far = linetest.line((-10, 0, 0), (10, 0, 0), 400)
near = linetest.line((0, -10, HEIGHT), (0, 10, HEIGHT), 400)
two = linetest.polylines([far, near])
v = linetest.view((SIZE, SIZE))
linetest.camera(v, (0, 0, 100), parallel_scale=SCALE)
light = [np.sin(ALPHA), 0, np.cos(ALPHA)]
d = linetest.show_lines(two, v, LineWidth=WIDTH, Ambient=KA, Diffuse=KD, Specular=0.0,
                        EnableShadows=1, ShadowStrength=1.0, LightMode="Fixed in World",
                        LightDirection=light)

shadow_x = -HEIGHT * np.tan(ALPHA)               # where the near line's centre casts
shadow_width = WIDTH * PIXEL / np.cos(ALPHA)    # its shadow, cut along the far line
xs = (np.arange(SIZE) + 0.5 - SIZE / 2) * PIXEL  # world x of each column


def far_profile(image):
    """Brightness along the far line (the two pixel rows through y = 0)."""
    return image[SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=0)


def near_profile(image):
    """Brightness along the near line (the two pixel columns through x = 0)."""
    return image[:, SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=1)


def shadow_interval(profile, shadowed_level):
    """Centre and width (world units) of the dark run of the profile, and how many columns lie
    on its edges (between 25% and 75% of the way from shadowed to lit)."""
    level = 0.5 * (shadowed_level + LIT_FAR)
    dark = np.where((profile < level) & (np.abs(xs) > 0.5) & (np.abs(xs) < 9.5))[0]
    check(len(dark) > 0, "the far line has a shadow")
    check(np.all(np.diff(dark) == 1), "the shadow is one run of columns")
    centre = xs[dark].mean()
    width = len(dark) * PIXEL
    lo = shadowed_level + 0.25 * (LIT_FAR - shadowed_level)
    hi = shadowed_level + 0.75 * (LIT_FAR - shadowed_level)
    window = np.abs(xs - centre) < width
    edges = int(np.sum(window & (profile > lo) & (profile < hi)))
    return centre, width, edges


def check_shadow(image, name, expected_width=shadow_width, shadowed_level=KA):
    profile = far_profile(image)
    centre, width, edges = shadow_interval(profile, shadowed_level)
    print("%s: shadow at x = %.3f (expected %.3f), width %.3f (expected %.3f), %d edge columns"
          % (name, centre, shadow_x, width, expected_width, edges))
    check_close(name + ": the shadow is where the near line casts it", centre, shadow_x, PIXEL)
    check_close(name + ": the shadow is as wide as the near line's shadow", width,
                expected_width, 1.5 * PIXEL)
    outside = (np.abs(xs - shadow_x) > 0.5 * expected_width + 3 * PIXEL) & \
        (np.abs(xs) > 0.5) & (np.abs(xs) < 9.5)
    check_close(name + ": the far line is lit everywhere else (no self-shadow at its joints)",
                profile[outside], LIT_FAR, 0.02)
    inside = np.abs(xs - shadow_x) < 0.5 * expected_width - 1.5 * PIXEL
    check_close(name + ": the covered part is shadowed", profile[inside], shadowed_level, 0.03)
    rows = np.abs((SIZE / 2 - 0.5 - np.arange(SIZE)) * PIXEL) < 9.5
    check_close(name + ": the near line is never shadowed", near_profile(image)[rows],
                LIT_NEAR, 0.02)
    return centre, width, edges


results = {}
for size in (512, 2048, 8192):
    d.ShadowMapSize = size
    results[size] = check_shadow(linetest.capture(v, "IlluminatedLinesShadows_%d" % size),
                                 "map %d^2" % size)
centres = [r[0] for r in results.values()]
widths = [r[1] for r in results.values()]
check(max(centres) - min(centres) <= PIXEL, "the map size does not move the shadow")
check(max(widths) - min(widths) <= 1.5 * PIXEL, "the map size does not change its width")
check(results[8192][2] <= results[512][2],
      "a larger map gives sharper edges (%d edge columns at 8192^2, %d at 512^2)"
      % (results[8192][2], results[512][2]))

d.ShadowMapSize = 2048
d.ShadowLineWidthFactor = 2.0
check_shadow(linetest.capture(v, "IlluminatedLinesShadows_thick"), "width factor 2",
             expected_width=2 * shadow_width)
d.ShadowLineWidthFactor = 1.0
d.ShadowStrength = 0.5
check_shadow(linetest.capture(v, "IlluminatedLinesShadows_strength"), "strength 0.5",
             shadowed_level=KA + 0.5 * (LIT_FAR - KA))
d.ShadowStrength = 1.0

# One fiber folding back over itself: the same lines joined by a connecting segment. The
# near part (joined to the far part by one segment) is far from the far part along the fiber, so it still shadows it.
simple.Delete(d)
folded = linetest.polylines([np.concatenate([far, near])])
d = linetest.show_lines(folded, v, LineWidth=WIDTH, Ambient=KA, Diffuse=KD, Specular=0.0,
                        EnableShadows=1, ShadowStrength=1.0, LightMode="Fixed in World",
                        LightDirection=light)
image = linetest.capture(v, "IlluminatedLinesShadows_folded")
centre, width, _ = shadow_interval(far_profile(image), KA)
check_close("a folded fiber shadows its own distant part", centre, shadow_x, PIXEL)

# The shadow map is redrawn only when needed.
def renders():
    d.UpdatePropertyInformation()
    return d.GetProperty("ShadowMapRenderCount").GetData()


simple.Render(v)
before = renders()
simple.Render(v)
check(renders() == before, "a second render with nothing changed keeps the map")
camera = v.GetActiveCamera()
for _ in range(5):
    camera.Azimuth(10)
    simple.Render(v)
check(renders() == before, "orbiting the camera keeps the map of a world-fixed light")
d.LightMode = "Follow Camera"
simple.Render(v)
first = renders()
for _ in range(5):
    camera.Azimuth(10)
    simple.Render(v)
check(renders() == first + 5, "a camera-following light redraws the map at every camera move")
d.EnableShadows = 0
simple.Render(v)
check(renders() == first + 5, "shadows off: no shadow pass")

linetest.finish()
