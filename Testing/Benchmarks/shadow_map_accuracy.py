"""Accuracy against cost of the shadow map size (ShadowMapSize) of Illuminated Shadowed Lines.

    pvpython --dr Testing/Benchmarks/shadow_map_accuracy.py --plugin <DTIFibers.so>
        [--output-dir D] [--sizes 256,512,...,8192] [--segments 250000] [--frames 7]
        [--plot docs/shadow-map-accuracy.png]

Accuracy, on the scene of Python.IlluminatedLinesShadows: a far line along x, a near line along
y 5 mm above it, both 6 px wide, the light 30 degrees from +z toward +x, a parallel view of
600 x 600 px at 0.04 mm per pixel. Along the far line the brightness falls where the near line
covers it from the light; the shadow's edges are where that profile crosses halfway between
shadowed and lit (interpolated between pixel columns), which gives its centre and width against
the exact ones (x = -5 tan 30 mm, 6 px / cos 30); the edge blur is the distance between the 25%
and 75% crossings, averaged over both edges. Self-shadowing is the largest darkening of the far
line away from the shadow and of the near line anywhere (both must be 0).
Cost: the map's memory (8 bytes of ids and 4 of depth per texel) and the frame time with the map
redrawn at every frame (light following the camera, orbiting), on a bundle of helices of
--segments segments in a 1024 x 768 view, median of --frames frames, next to the same frames
without shadows.
Prints a Markdown table; with --plot, writes a plot of edge blur and frame time against size.
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import curlfibers  # noqa: E402
import dtitest  # noqa: E402
import linetest  # noqa: E402

if "--output-dir" not in sys.argv:  # the rendered images (dtitest reads --plugin too)
    sys.argv += ["--output-dir", tempfile.mkdtemp(prefix="shadow-map-accuracy-")]
parser = argparse.ArgumentParser()
parser.add_argument("--sizes", default="256,512,1024,2048,4096,8192")
parser.add_argument("--segments", type=int, default=250000)
parser.add_argument("--frames", type=int, default=7)
parser.add_argument("--plot", help="PNG to write")
args, _ = parser.parse_known_args()
simple = dtitest.load_plugin()
sizes = [int(s) for s in args.sizes.split(",")]

SIZE, SCALE, WIDTH = 600, 12.0, 6
PIXEL = 2 * SCALE / SIZE
ALPHA, HEIGHT = np.radians(30), 5.0
KA, KD = 0.2, 0.8
LIGHT = [np.sin(ALPHA), 0, np.cos(ALPHA)]
LIT_FAR = KA + KD * np.cos(ALPHA)
LIT_NEAR = KA + KD
SHADOW_X = -HEIGHT * np.tan(ALPHA)
SHADOW_WIDTH = WIDTH * PIXEL / np.cos(ALPHA)
# The map spans the data's bounding sphere with a 2% margin (vtkDTIIlluminatedLinesMapper):
# bounds [-10, 10] x [-10, 10] x [0, 5] here.
MAP_SPAN = 2 * 1.02 * 0.5 * np.sqrt(20 ** 2 + 20 ** 2 + HEIGHT ** 2)
xs = (np.arange(SIZE) + 0.5 - SIZE / 2) * PIXEL


def crossings(profile, level):
    """World x of the first falling and the last rising crossing of `level` around the shadow,
    linearly interpolated between columns."""
    window = np.where(np.abs(xs - SHADOW_X) < 3 * SHADOW_WIDTH)[0]
    p, x = profile[window], xs[window]
    below = p < level
    if not below.any() or below[0] or below[-1]:
        raise RuntimeError("no shadow inside the window around x = %.2f mm at level %.3f: the "
                           "measurement does not apply" % (SHADOW_X, level))
    fall = np.argmax(below)                         # first column below the level
    rise = len(below) - 1 - np.argmax(below[::-1])  # last column below it

    def between(i, j):
        return x[i] + (level - p[i]) * (x[j] - x[i]) / (p[j] - p[i])

    return between(fall - 1, fall), between(rise, rise + 1)


def accuracy(image):
    far = image[SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=0)
    near = image[:, SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=1)
    left, right = crossings(far, KA + 0.5 * (LIT_FAR - KA))
    l25, r25 = crossings(far, KA + 0.25 * (LIT_FAR - KA))
    l75, r75 = crossings(far, KA + 0.75 * (LIT_FAR - KA))
    blur = 0.5 * ((l25 - l75) + (r75 - r25)) / PIXEL  # the 25% level is the darker one
    away = (np.abs(xs - SHADOW_X) > 0.5 * SHADOW_WIDTH + 3 * PIXEL) & (np.abs(xs) > 0.5) & \
        (np.abs(xs) < 9.5)
    rows = np.abs((SIZE / 2 - 0.5 - np.arange(SIZE)) * PIXEL) < 9.5
    # (np.max: a ProgrammableSource's script runs in this namespace and rebinds max and min.)
    self_shadow = float(np.max([LIT_FAR - far[away].min(), LIT_NEAR - near[rows].min(), 0.0]))
    return ((0.5 * (left + right) - SHADOW_X) / PIXEL, ((right - left) - SHADOW_WIDTH) / PIXEL,
            blur, self_shadow)


def frame_ms(view, display, shadows):
    display.EnableShadows = shadows
    camera = view.GetActiveCamera()
    simple.Render(view)
    times = []
    for _ in range(args.frames):
        camera.Azimuth(360.0 / args.frames)
        start = time.perf_counter()
        simple.Render(view)
        times.append(time.perf_counter() - start)
    return 1e3 * float(np.median(times))


# Accuracy scene.
two = linetest.polylines([linetest.line((-10, 0, 0), (10, 0, 0), 400),
                          linetest.line((0, -10, HEIGHT), (0, 10, HEIGHT), 400)])
v = linetest.view((SIZE, SIZE))
linetest.camera(v, (0, 0, 100), parallel_scale=SCALE)
d = linetest.show_lines(two, v, LineWidth=WIDTH, Ambient=KA, Diffuse=KD, Specular=0.0,
                        EnableShadows=1, ShadowStrength=1.0, LightMode="Fixed in World",
                        LightDirection=LIGHT)
measured = {}
for size in sizes:
    d.ShadowMapSize = size
    measured[size] = accuracy(linetest.capture(v, "ShadowMapAccuracy_%d" % size))
simple.Delete(d)
simple.Delete(v)

# Cost scene: a dense bundle of helices, 100 segments per fiber.
fibers = linetest.helix_bundle(fibers=int(np.maximum(1, args.segments // 100)), points=101,
                               spread=3.0)
bundle = curlfibers.producer(curlfibers.polylines(fibers))
v = linetest.view((1024, 768), parallel=False)
d = linetest.show_lines(bundle, v, LineWidth=1, LightMode="Follow Camera", EnableShadows=0)
simple.ResetCamera(v)
lit = frame_ms(v, d, 0)
cost = {}
for size in sizes:
    d.ShadowMapSize = size
    cost[size] = frame_ms(v, d, 1)

print("Shadow map size against accuracy (%d x %d px view, %.3f mm per px, lines %d px wide) and "
      "cost (%d segments, 1024 x 768, map redrawn every frame; without shadows %.1f ms per frame)"
      % (SIZE, SIZE, PIXEL, WIDTH, 100 * len(fibers), lit))
print("| map | memory (MB) | texels per view pixel | centre error (px) | width error (px) | "
      "edge blur, 25-75% (px) | self-shadowing | frame (ms) | frame / unshadowed |")
print("|---|---|---|---|---|---|---|---|---|")
for size in sizes:
    centre, width, blur, self_shadow = measured[size]
    print("| %d^2 | %.1f | %.2f | %+.2f | %+.2f | %.2f | %.3f | %.1f | %.2f |" % (
        size, size * size * 12 / 1e6, PIXEL / (MAP_SPAN / size), centre, width, blur,
        self_shadow, cost[size], cost[size] / lit))

if args.plot:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    ax.loglog(sizes, [measured[s][2] for s in sizes], "o-", label="edge blur, 25-75% (px)")
    ax.loglog(sizes, [np.abs(measured[s][0]) for s in sizes], "s-", label="|centre error| (px)")
    ax.set_xticks(sizes)
    ax.set_xticklabels([str(s) for s in sizes])
    ax.set_xlabel("ShadowMapSize (texels per side)")
    ax.set_ylabel("pixels of the 600 x 600 view")
    ax.grid(True, which="both", alpha=0.3)
    right = ax.twinx()
    right.semilogx(sizes, [cost[s] / lit for s in sizes], "^--", color="tab:red",
                   label="frame time / unshadowed")
    right.set_xticks(sizes)
    right.set_xticklabels([str(s) for s in sizes])
    right.set_ylabel("frame time with the map redrawn / without shadows", color="tab:red")
    lines = ax.get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], loc="upper center")
    ax.set_title("Illuminated Shadowed Lines: shadow map size against accuracy and cost\n"
                 "%d segments, llvmpipe, %s" % (100 * len(fibers),
                                                time.strftime("%Y-%m-%d %H:%M UTC",
                                                              time.gmtime())))
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    print("wrote", args.plot)
