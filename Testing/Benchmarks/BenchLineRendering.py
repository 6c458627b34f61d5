"""Frame times of the "Illuminated Shadowed Lines" representation, after the paper's Table 2
(Peeters et al. 2006: 1024x768 viewport, 4096x3072 shadow map, fps of line lighting + shadows).

    pvpython Testing/Benchmarks/BenchLineRendering.py --plugin <DTIFibers.so> [--frames 12]
        [--segments 9000,50000,250000,1000000] [--viewport 1024x768] [--map 4096]
        [--map-sweep 1024,2048,4096|none] [--repeat 3] [--markdown out.md]

For each dataset (a dense bundle of helices with the given number of line segments) it orbits
the camera (Azimuth steps of 360/frames degrees) and times each rendered frame for: flat
shading, line lighting, lighting + shadows with the light following the camera (the shadow map
is redrawn every frame), and lighting + shadows with a light fixed in the world (the map is
drawn once and then reused), beside ParaView's own Surface representation of the same lines in
the same view and run (the first column: what a user gets without this representation). The
median over frames and repetitions is reported, with how many shadow maps each orbit drew, and
the median CPU time per frame of the whole process (all of llvmpipe's threads): on a shared
machine the wall time grows with the other jobs' load, the CPU time much less. The same script
runs unchanged on a GPU machine (where the CPU time is not the cost).
"""
import argparse
import builtins
import statistics
import time

from paraview import simple

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--frames", type=int, default=12)
parser.add_argument("--segments", default="9000,50000,250000,1000000")
parser.add_argument("--viewport", default="1024x768")
parser.add_argument("--map", type=int, default=4096)
parser.add_argument("--map-sweep", default="1024,2048,4096")
parser.add_argument("--repeat", type=int, default=3)
parser.add_argument("--modes", default="surface,flat,lit,follow,fixed",
                    help="which of surface (ParaView's Surface), flat, lit, follow, fixed to time")
parser.add_argument("--markdown", default="")
args, _ = parser.parse_known_args()
simple.LoadPlugin(args.plugin, remote=False, ns=vars(simple))
width, height = (int(x) for x in args.viewport.split("x"))

# A bundle of helices (100 segments each), built with numpy inside the source.
SCRIPT = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
fibers, points = %d, 101
rng = np.random.default_rng(1)
t = np.linspace(0, 4 * np.pi, points)
r = 6 + 2.4 * (rng.random(fibers) - 0.5)
dz = 8 * (rng.random(fibers) - 0.5)
phase = 2 * np.pi * rng.random(fibers)
x = r[:, None] * np.cos(t[None, :] + phase[:, None])
y = r[:, None] * np.sin(t[None, :] + phase[:, None])
z = 1.3 * t[None, :] + dz[:, None]
xyz = np.ascontiguousarray(np.stack([x, y, z], axis=2).reshape(-1, 3), dtype=np.float32)
pts = vtkPoints(); pts.SetData(numpy_to_vtk(xyz, deep=1))
offsets = np.arange(0, fibers * points + 1, points, dtype=np.int64)
cells = vtkCellArray()
cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=1),
              numpy_to_vtkIdTypeArray(np.arange(fibers * points, dtype=np.int64), deep=1))
out = self.GetPolyDataOutput(); out.SetPoints(pts); out.SetLines(cells)
"""


def orbit(view, display, frames, cpu=None):
    """Frame times (s) of one orbit, and how many shadow maps it drew; the CPU time of each
    frame is appended to `cpu`."""
    camera = view.GetActiveCamera()
    simple.Render(view)  # warm up: buffers, shaders, first map
    simple.Render(view)
    display.UpdatePropertyInformation()
    maps_before = display.GetProperty("ShadowMapRenderCount").GetData()
    times = []
    for _ in range(frames):
        camera.Azimuth(360.0 / frames)
        start, start_cpu = time.perf_counter(), time.process_time()
        simple.Render(view)
        times.append(time.perf_counter() - start)
        if cpu is not None:
            cpu.append(time.process_time() - start_cpu)
    display.UpdatePropertyInformation()
    return times, display.GetProperty("ShadowMapRenderCount").GetData() - maps_before


MODES = [
    # What a user would otherwise use: ParaView's own Surface representation of the same lines.
    ("ParaView Surface", dict(Representation="Surface")),
    ("flat", dict(LineLighting=0, EnableShadows=0)),
    ("lit", dict(LineLighting=1, EnableShadows=0)),
    ("lit + shadows, light follows camera", dict(LineLighting=1, EnableShadows=1,
                                                 LightMode="Follow Camera")),
    ("lit + shadows, light fixed in world", dict(LineLighting=1, EnableShadows=1,
                                                 LightMode="Fixed in World",
                                                 LightDirection=[1, 1, 2])),
]

MODE_KEYS = dict(zip([name for name, _ in MODES], ["surface", "flat", "lit", "follow", "fixed"]))
rows = []
view = simple.CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
for segments in (int(s) for s in args.segments.split(",")):
    # builtins: in a builtin session ParaView runs ProgrammableSource scripts in this module's
    # namespace, whose numpy_interface imports shadow names such as max and source.
    fibers = builtins.max(1, builtins.round(segments / 100))
    bench_source = simple.ProgrammableSource(OutputDataSetType="vtkPolyData", Script=SCRIPT % fibers)
    display = simple.Show(bench_source, view)
    display.SetRepresentationType("Illuminated Shadowed Lines")
    display.Ambient, display.Diffuse, display.Specular = 0.15, 0.75, 0.3
    display.LineWidth = 1
    display.ShadowMapSize = args.map
    simple.ResetCamera(view)
    view.GetActiveCamera().Elevation(25)
    # The modes take turns (one orbit each, then the next round), so that a change of the
    # machine's load during the run falls on every mode alike.
    modes = [(name, settings) for name, settings in MODES if MODE_KEYS[name] in args.modes.split(",")]
    samples = {name: ([], [], [0]) for name, _ in modes}
    for _ in range(args.repeat):
        for name, settings in modes:
            display.SetRepresentationType(settings.get("Representation",
                                                       "Illuminated Shadowed Lines"))
            for key, value in settings.items():
                if key != "Representation":
                    setattr(display, key, value)
            times, drawn = orbit(view, display, args.frames, samples[name][1])
            samples[name][0].extend(times)
            samples[name][2][0] += drawn
    for name, settings in modes:
        times, cpu, maps = samples[name]
        median = statistics.median(times)
        rows.append((fibers * 100, name, args.map if settings.get("EnableShadows") else 0,
                     median, maps[0] / args.repeat, statistics.median(cpu)))
        print("%8d segments  %-38s map %5s  %8.1f ms  %7.2f fps  cpu %8.1f ms  maps/orbit %.0f" % (
            fibers * 100, name, rows[-1][2] or "-", 1e3 * median, 1 / median, 1e3 * rows[-1][5],
            maps[0] / args.repeat), flush=True)
    last = (display, bench_source)
    if segments != int(args.segments.split(",")[-1]):
        simple.Hide(bench_source, view)
        simple.Delete(bench_source)

# Cost of the redrawn shadow map per map size (largest dataset, camera-following light).
display = last[0]
display.SetRepresentationType("Illuminated Shadowed Lines")
display.LineLighting, display.EnableShadows, display.LightMode = 1, 1, "Follow Camera"
sweep = []
for size in (int(s) for s in args.map_sweep.split(",") if s and s != "none"):
    display.ShadowMapSize = size
    samples = []
    for _ in range(args.repeat):
        samples += orbit(view, display, args.frames)[0]
    sweep.append((size, statistics.median(samples)))
    print("map sweep %5d^2: %8.1f ms" % (size, 1e3 * sweep[-1][1]), flush=True)

if args.markdown:
    with open(args.markdown, "w") as f:
        f.write("| segments | mode | shadow map | median frame (ms) | fps | / Surface | CPU per frame (ms) | CPU / Surface | shadow maps drawn per orbit of %d frames |\n" % args.frames)
        f.write("|---:|---|---:|---:|---:|---:|---:|---:|---:|\n")
        surface = {r[0]: r for r in rows if r[1] == "ParaView Surface"}
        for segments, name, size, median, maps, cpu in rows:
            base = surface.get(segments)
            ratio = ("%.2f" % (median / base[3])) if base else "-"
            cpu_ratio = ("%.2f" % (cpu / base[5])) if base else "-"
            f.write("| %d | %s | %s | %.1f | %.2f | %s | %.1f | %s | %.0f |\n" % (
                segments, name, ("%d^2" % size) if size else "-", 1e3 * median, 1 / median, ratio,
                1e3 * cpu, cpu_ratio, maps))
        f.write("\n| shadow map (camera-following light, %d segments) | median frame (ms) |\n"
                % rows[-1][0])
        f.write("|---:|---:|\n")
        for size, median in sweep:
            f.write("| %d^2 | %.1f |\n" % (size, 1e3 * median))
    print("wrote", args.markdown)
for v in list(simple.GetViews()):
    simple.Delete(v)
