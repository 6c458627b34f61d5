"""Illuminated Shadowed Lines, one shadow map per view and light: two datasets in
one view shadow each other and not themselves, measured on pixels as in
TestIlluminatedLinesShadows (a line along x, a line along y 5 mm above it, light 30 degrees from
the view axis), with the two lines in separate sources. The lines are placed so that the near
line's segment over the shadow has the same fiber id (0) and segment id (200) as the far line's
shadowed segment: without ids made unique across the datasets the far line would take the near
line for itself and stay lit. The map is drawn once per change of either dataset or the light;
a hidden dataset casts nothing; each dataset keeps its own light."""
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
SHADOW_X = -HEIGHT * np.tan(ALPHA)                   # where the near line's centre casts
SHADOW_WIDTH = WIDTH * PIXEL / np.cos(ALPHA)

# 400 segments each; the far line's vertex 200 lies at SHADOW_X, the near line's at y = 0.
far_points = linetest.line((SHADOW_X - 10, 0, 0), (SHADOW_X + 10, 0, 0), 401)
near_points = linetest.line((0, -10, HEIGHT), (0, 10, HEIGHT), 401)
far_source = linetest.polylines([far_points])
near_source = linetest.polylines([near_points])
v = linetest.view((SIZE, SIZE))
linetest.camera(v, (0, 0, 100), parallel_scale=SCALE)
light = [np.sin(ALPHA), 0, np.cos(ALPHA)]
style = dict(LineWidth=WIDTH, Ambient=KA, Diffuse=KD, Specular=0.0, EnableShadows=1,
             ShadowStrength=1.0, LightMode="Fixed in World", LightDirection=light)
far = linetest.show_lines(far_source, v, **style)
near = linetest.show_lines(near_source, v, **style)

xs = (np.arange(SIZE) + 0.5 - SIZE / 2) * PIXEL  # world x of each column


def span(crossing=0.0):
    """Columns on the far line, away from where the near line crosses it on screen."""
    return (np.abs(xs - SHADOW_X) < 9.0) & (np.abs(xs - crossing) > 0.5)


rows = np.abs((SIZE / 2 - 0.5 - np.arange(SIZE)) * PIXEL) < 9.5


def profiles(image, shift=0.0):
    """Brightness along the far line (rows through y = 0) and the near line (the columns
    through x = shift)."""
    far_line = image[SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=0)
    column = SIZE // 2 + int(round(shift / PIXEL))
    near_line = image[:, column - 1:column + 1].mean(axis=2).mean(axis=1)
    return far_line, near_line


def dark_columns(profile, crossing):
    """Columns of the far line darker than halfway between shadowed and lit, and their centre."""
    dark = np.where((profile < 0.5 * (KA + LIT_FAR)) & span(crossing))[0]
    return len(dark), (xs[dark].mean() if len(dark) else float("nan"))


def check_shadowed(name, shift=0.0):
    """The far line shadowed by the near one, shifted by `shift` along x."""
    centre = SHADOW_X + shift
    far_line, near_line = profiles(linetest.capture(v, "IlluminatedLinesViewShadows_" + name),
                                   shift)
    count, where = dark_columns(far_line, shift)
    print("%s: %d dark columns on the far line, centred at x = %.3f (expected %.3f)"
          % (name, count, where, centre))
    check_close(name + ": the near dataset shadows the far one, as wide as its shadow",
                count * PIXEL, SHADOW_WIDTH, 1.5 * PIXEL)
    check_close(name + ": the shadow is where the near line casts it", where, centre, PIXEL)
    outside = span(shift) & (np.abs(xs - centre) > 0.5 * SHADOW_WIDTH + 3 * PIXEL)
    check_close(name + ": the far line is lit everywhere else (no self-shadow)",
                far_line[outside], LIT_FAR, 0.02)
    check_close(name + ": the near line is never shadowed", near_line[rows], LIT_NEAR, 0.02)


def check_unshadowed(name):
    far_line, near_line = profiles(linetest.capture(v, "IlluminatedLinesViewShadows_" + name))
    check_close(name + ": the far line is lit along its whole length", far_line[span()], LIT_FAR,
                0.02)
    return near_line


def renders(display):
    display.UpdatePropertyInformation()
    return display.GetProperty("ShadowMapRenderCount").GetData()


check_shadowed("two_datasets")

# Each alone: a dataset does not shadow itself.
simple.Hide(near_source, v)
check_unshadowed("far_alone")
simple.Show(near_source, v)
simple.Hide(far_source, v)
_, near_line = profiles(linetest.capture(v, "IlluminatedLinesViewShadows_near_alone"))
check_close("near alone: lit along its whole length", near_line[rows], LIT_NEAR, 0.02)
simple.Show(far_source, v)
check_shadowed("shown_again")

# One map per change of either dataset: moving the near one redraws it once, seen by both, and
# the shadow moves with it (the far dataset, drawn first, sees the near one's new place).
simple.Render(v)
before = (renders(far), renders(near))
simple.Render(v)
check((renders(far), renders(near)) == before, "nothing changed: no map is redrawn")
near.Position = [2.0, 0, 0]
check_shadowed("near_moved", shift=2.0)
after = (renders(far), renders(near))
check(after == (before[0] + 1, before[1] + 1),
      "moving one dataset redraws the shared map once (%s -> %s)" % (before, after))
camera = v.GetActiveCamera()
for _ in range(3):
    camera.Azimuth(10)
    simple.Render(v)
check((renders(far), renders(near)) == after, "orbiting keeps the map of a world-fixed light")
camera.Azimuth(-30)
near.Position = [0, 0, 0]

# A dataset without shadows neither casts nor receives.
near.EnableShadows = 0
check_unshadowed("near_without_shadows")
near.EnableShadows = 1
check_shadowed("near_shadows_again")

# Each dataset keeps its own light: lit from straight above, the near line's own map has the
# far line below it (no shadow on the near line), and the far line keeps its light and shadow.
near.LightDirection = [0, 0, 1]
check_shadowed("near_other_light")

linetest.finish()
