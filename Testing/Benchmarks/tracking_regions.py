"""Regions of interest during tracking against selecting afterwards: DTI Fiber Tracking with
an ExcludeRegion (or IncludeRegion) against DTI Fiber Tracking without regions followed by DTI
Fiber Selection with the same region, on the Brain-like phantom with volume seeding, each a
fresh pipeline timed through UpdatePipeline(), best of --rounds, rounds interleaved.

    pvpython Testing/Benchmarks/tracking_regions.py --plugin build/.../DTIFibers.so [--rounds 3]

Prints a Markdown table for docs/bundles.md (seconds, fibers kept, seeds per second).
"""
import argparse
import time

from paraview import simple

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--rounds", type=int, default=3)
parser.add_argument("--dimensions", type=int, nargs=3, default=[96, 112, 96])
args = parser.parse_args()
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))

phantom = simple.DTIPhantom(Pattern="Brain-like", Dimensions=args.dimensions)
phantom.UpdatePipeline()
b = phantom.GetDataInformation().GetBounds()
size = [b[1] - b[0], b[3] - b[2], b[5] - b[4]]
centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
seeds = phantom.GetDataInformation().GetNumberOfPoints()
has_selection = hasattr(simple, "DTIFiberSelection")


def set_region(proxy, kind):
    """'most': a box over the middle 80 % of the volume (rejects most fibers);
    'small': a sphere of 6 mm at the centre (keeps few)."""
    if kind == "most":
        proxy.UseReferenceBounds = 0
        proxy.Position = [centre[i] - 0.4 * size[i] for i in range(3)]
        proxy.Length = [0.8 * s for s in size]
    else:
        proxy.Center, proxy.Radius = centre, 6.0


def timed(build):
    start = time.perf_counter()
    last = build()
    last.UpdatePipeline()
    seconds = time.perf_counter() - start
    fibers = last.GetDataInformation().GetNumberOfCells()
    for proxy in reversed(list(simple.GetSources().values())):
        if proxy is not phantom:
            simple.Delete(proxy)
    return seconds, fibers


def tracking(**regions):
    def build():
        t = simple.DTIFiberTracking(Input=phantom, **{k: v[0] for k, v in regions.items()})
        for name, (shape, kind) in regions.items():
            set_region(getattr(t, name), kind)
        return t
    return build


def tracking_then_selection(**regions):
    def build():
        t = simple.DTIFiberTracking(Input=phantom)
        s = simple.DTIFiberSelection(Input=t, **{k: v[0] for k, v in regions.items()})
        for name, (shape, kind) in regions.items():
            set_region(getattr(s, name), kind)
        return s
    return build


cases = [("no regions", tracking())]
for label, regions in (("exclude box (80 % of the volume)", {"ExcludeRegion": ("Box", "most")}),
                       ("include sphere (6 mm)", {"IncludeRegion": ("Sphere", "small")})):
    cases.append(("tracking, " + label, tracking(**regions)))
    if has_selection:
        cases.append(("tracking, then DTI Fiber Selection, " + label,
                      tracking_then_selection(**regions)))
best = {}
for _ in range(args.rounds):
    for name, build in cases:
        seconds, fibers = timed(build)
        if name not in best or seconds < best[name][0]:
            best[name] = (seconds, fibers)
print("Brain-like phantom %s voxels, volume seeding (%d seeds), defaults otherwise; best of %d"
      % ("x".join(map(str, args.dimensions)), seeds, args.rounds))
print()
print("| pipeline | seconds | fibers kept | seeds/s |")
print("|---|---|---|---|")
for name, _ in cases:
    seconds, fibers = best[name]
    print("| %s | %.3f | %d | %.3g |" % (name, seconds, fibers, seeds / seconds))
if not has_selection:
    print("\n(DTI Fiber Selection is not in this build: only the tracking rows.)")
