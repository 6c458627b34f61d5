"""Illuminated Shadowed Lines, line lighting: the rendered brightness along a curved line is
Eq. 2 of Peeters et al. 2006 with L.N and V.R from Eqs. 3-4, pixel by pixel; the camera-following
light and the world-fixed light agree when they point the same way; flat lines are flat; the
lines write depth, so a surface in front hides them and one behind does not."""
import numpy as np

import dtitest
import linetest
from dtitest import check, check_close

simple = dtitest.load_plugin()

R = 10.0
KA, KD, KS, N = 0.1, 0.5, 0.4, 10.0
circle = linetest.polylines([np.stack([R * np.cos(t), R * np.sin(t), 0 * t], axis=1)
                             for t in [np.linspace(0, 2 * np.pi, 361)]])
v = linetest.view((500, 500))
d = linetest.show_lines(circle, v, LineWidth=7, Ambient=KA, Diffuse=KD, Specular=KS,
                        SpecularPower=N, EnableShadows=0, LightMode="Fixed in World",
                        LightDirection=[1, 0, 1])


def expected(theta, view_dir, light):
    """Eq. 2 with Eqs. 3-4 for the circle's tangent at angle theta (white material)."""
    t = np.stack([-np.sin(theta), np.cos(theta), 0 * theta], axis=1)
    lt = t @ light
    vt = t @ view_dir
    ln = np.sqrt(np.maximum(0, 1 - lt ** 2))
    vr = ln * np.sqrt(np.maximum(0, 1 - vt ** 2)) - lt * vt
    return KA + KD * ln + KS * np.maximum(vr, 0) ** N


def measure(image, theta, screen_x, screen_y):
    """Median grey level of the 3x3 pixels at each sample of the line's centre."""
    h, w, _ = image.shape
    scale = v.CameraParallelScale
    values = []
    for xs, ys in zip(screen_x, screen_y):
        col = int(round(xs / (2 * scale) * h + w / 2.0 - 0.5))
        row = int(round(h / 2.0 - ys / (2 * scale) * h - 0.5))
        values.append(np.median(image[row - 1:row + 2, col - 1:col + 2].mean(axis=2)))
    return np.array(values)


theta = np.radians(np.arange(0, 360, 5) + 2.5)
light = np.array([1.0, 0.0, 1.0]) / np.sqrt(2)
for alpha in (0.0, 50.0):
    a = np.radians(alpha)
    view_dir = np.array([0.0, -np.sin(a), np.cos(a)])
    linetest.camera(v, 100 * view_dir, up=(0, np.cos(a), np.sin(a)), parallel_scale=12)
    image = linetest.capture(v, "IlluminatedLinesLighting_%d" % alpha)
    predicted = expected(theta, view_dir, light)
    measured = measure(image, theta, R * np.cos(theta), R * np.sin(theta) * np.cos(a))
    print("view tilted %2d deg: brightness %.3f..%.3f predicted, %.3f..%.3f measured" % (
        alpha, predicted.min(), predicted.max(), measured.min(), measured.max()))
    check(predicted.max() - predicted.min() > 0.3,
          "the prediction varies along the circle (the test can fail)")
    check_close("view tilted %d deg: brightness along the circle = Eqs. 2-4" % alpha,
                measured, predicted, 0.025)

# The camera-following light, 45 degrees to the right of a top-down view, is the same light.
linetest.camera(v, (0, 0, 100), up=(0, 1, 0), parallel_scale=12)
fixed = linetest.capture(v, "IlluminatedLinesLighting_fixed")
d.LightMode = "Follow Camera"
d.LightAzimuth = 45
d.LightElevation = 0
following = linetest.capture(v, "IlluminatedLinesLighting_following")
check_close("camera-following light at azimuth 45 = world-fixed light (1, 0, 1)",
            following, fixed, 2.5 / 255)

# Flat lines: ka + kd everywhere on the line.
d.LineLighting = 0
flat = linetest.capture(v, "IlluminatedLinesLighting_flat")
on_line = flat.mean(axis=2) > 0.05
check(on_line.sum() > 2000, "the flat circle covers pixels")
check_close("unlit lines are flat: ka + kd", flat.mean(axis=2)[on_line].mean(), KA + KD, 1.5 / 255)
check(np.percentile(flat.mean(axis=2)[on_line], 5) > KA + KD - 0.02,
      "unlit lines: no pixel darker than ka + kd (but antialiased edges)")
d.LineLighting = 1

# Depth: a red square at z = 0 in front of a circle at z = -1 hides it, a circle at z = +1
# is drawn over it.
simple.Delete(d)
both = linetest.polylines([np.stack([R * np.cos(t), R * np.sin(t), z + 0 * t], axis=1)
                           for t, z in [(np.linspace(0, np.pi, 181), -1.0),
                                        (np.linspace(np.pi, 2 * np.pi, 181), 1.0)]])
d = linetest.show_lines(both, v, LineWidth=7, Ambient=0.2, Diffuse=0.8, EnableShadows=0)
plane = simple.Plane(Origin=[-11, -11, 0], Point1=[11, -11, 0], Point2=[-11, 11, 0])
pd = simple.Show(plane, v)
pd.ColorArrayName = ['POINTS', '']
pd.AmbientColor = pd.DiffuseColor = [1, 0, 0]
pd.Ambient, pd.Diffuse = 1.0, 0.0
image = linetest.capture(v, "IlluminatedLinesLighting_depth")
h, w, _ = image.shape
top = image[int(round(h / 2 - R / 24 * h)), w // 2]      # (0, 10): upper half, z = -1
bottom = image[int(round(h / 2 + R / 24 * h)), w // 2]   # (0, -10): lower half, z = +1
check_close("a line behind the surface is hidden", top, [1, 0, 0], 2 / 255)
check(bottom[1] > 0.5 and bottom[2] > 0.5, "a line in front of the surface is drawn over it")

linetest.finish()
