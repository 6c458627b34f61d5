"""Illuminated Shadowed Lines: a state file from before the view-wide shadow map
still loads. Testing/Data/states/IlluminatedLinesTwoDatasets.pvsm holds two line datasets in one
view (a line along x, a line along y 5 mm above it, light 30 degrees from the view axis, as in
TestIlluminatedLinesViewShadows) with the property names of the representation's XML before
commit 5f587d1 (make_illuminated_lines_state.py beside it checks that against git). Loaded, it
restores every setting without a warning or an error, and the two datasets, which the old build
drew with a map each and no shadow between them, now shadow each other through the view's map."""
import os

import numpy as np

import dtitest
import linetest
from dtitest import CapturedErrors, check, check_close

simple = dtitest.load_plugin()

STATE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "states",
                     "IlluminatedLinesTwoDatasets.pvsm")
SIZE = 600
SCALE = 12.0
PIXEL = 2 * SCALE / SIZE
WIDTH = 6
ALPHA = np.radians(30)
HEIGHT = 5.0
KA, KD = 0.2, 0.8
LIT_FAR = KA + KD * np.cos(ALPHA)   # the far line along x: |L x T| = cos(alpha)
LIT_NEAR = KA + KD                  # the near line along y: L.T = 0
SHADOW_X = -HEIGHT * np.tan(ALPHA)
SHADOW_WIDTH = WIDTH * PIXEL / np.cos(ALPHA)
SAVED = dict(LineWidth=6.0, Ambient=KA, Diffuse=KD, Specular=0.0, EnableShadows=1,
             ShadowMapSize=1024, ShadowStrength=1.0, LightMode="Fixed in World",
             LightDirection=[np.sin(ALPHA), 0.0, np.cos(ALPHA)])

simple._DisableFirstRenderCameraReset()
with CapturedErrors() as messages:
    simple.LoadState(STATE)
    v = simple.GetActiveViewOrCreate("RenderView")
    v.UseFXAA = 0  # a general setting, not part of the state
    image = linetest.capture(v, "IlluminatedLinesOldState")
check(messages.text.strip() == "",
      "the old state loads and renders without warnings or errors (%r)" % messages.text[:300])
check(list(v.ViewSize) == [SIZE, SIZE], "the view size is restored (%s)" % list(v.ViewSize))

displays = {}
for name in ("FarLine", "NearLine"):
    source = simple.FindSource(name)
    check(source is not None, "the state's source %s is there" % name)
    displays[name] = simple.GetDisplayProperties(source, v)
    check(displays[name].Representation == linetest.REPRESENTATION,
          "%s is shown as %s" % (name, displays[name].Representation))
    for prop, value in SAVED.items():
        restored = displays[name].GetPropertyValue(prop)
        if isinstance(value, str):
            check(restored == value, "%s.%s restored (%s)" % (name, prop, restored))
        else:
            check_close("%s.%s restored" % (name, prop), restored, value, 1e-6)

xs = (np.arange(SIZE) + 0.5 - SIZE / 2) * PIXEL
span = (np.abs(xs - SHADOW_X) < 9.0) & (np.abs(xs) > 0.5)  # on the far line, off the crossing
far_line = image[SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=0)
dark = np.where((far_line < 0.5 * (KA + LIT_FAR)) & span)[0]
print("%d dark columns on the far line, centred at x = %.3f (expected %.3f, %.1f columns)"
      % (len(dark), xs[dark].mean() if len(dark) else float("nan"), SHADOW_X,
         SHADOW_WIDTH / PIXEL))
check_close("the near dataset shadows the far one, as wide as its shadow", len(dark) * PIXEL,
            SHADOW_WIDTH, 1.5 * PIXEL)
check_close("the shadow is where the near line casts it", xs[dark].mean(), SHADOW_X, PIXEL)
outside = span & (np.abs(xs - SHADOW_X) > 0.5 * SHADOW_WIDTH + 3 * PIXEL)
check_close("the far line is lit everywhere else", far_line[outside], LIT_FAR, 0.02)
rows = np.abs((SIZE / 2 - 0.5 - np.arange(SIZE)) * PIXEL) < 9.5
near_line = image[:, SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=1)
check_close("the near line is never shadowed", near_line[rows], LIT_NEAR, 0.02)

# The restored properties still drive the picture: shadows off on the near line, no shadow.
displays["NearLine"].EnableShadows = 0
far_line = linetest.capture(v, "IlluminatedLinesOldState_near_off")[SIZE // 2 - 1:SIZE // 2 + 1]
check_close("with the near line's shadows off the far line is lit along its length",
            far_line.mean(axis=2).mean(axis=0)[span], LIT_FAR, 0.02)
linetest.finish()
