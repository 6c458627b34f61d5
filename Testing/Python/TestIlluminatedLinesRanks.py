"""Illuminated Shadowed Lines on a data-parallel render: under `mpiexec -n 2 pvbatch`
the shadow map holds every rank's lines, so a line on rank 1 shadows a line on rank 0 and the
2-rank picture equals the 1-rank one. The scene (illuminated_lines_ranks.py) puts the far line
on rank 0 and the near line above it on rank 1; each rank's map alone (before the view-wide map) left
the far line unshadowed on 2 ranks. Runs OpenMPI's mpiexec (as root it needs
OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1, set here for the child
processes; --oversubscribe for 2 ranks on fewer cores)."""
import os
import shutil
import subprocess

import numpy as np

import dtitest
import linetest
from dtitest import check, check_close

SIZE = 600
PIXEL = 24.0 / SIZE
KA, KD = 0.2, 0.8
LIT_FAR = KA + KD * np.cos(np.radians(30))
SHADOW_X = -5.0 * np.tan(np.radians(30))
SHADOW_WIDTH = 6 * PIXEL / np.cos(np.radians(30))

mpiexec = shutil.which("mpiexec")
pvbatch = shutil.which("pvbatch") or "/usr/bin/pvbatch"
check(mpiexec is not None, "mpiexec is installed")
scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "illuminated_lines_ranks.py")
# pvpython may itself be an MPI singleton: its OMPI_/PMIX_ variables would make the child
# mpiexec take itself for a nested launch.
environment = {key: value for key, value in os.environ.items()
               if not key.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}
environment.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def render(ranks):
    """The scene's picture on `ranks` processes."""
    path = os.path.join(dtitest.args().output_dir, "IlluminatedLinesRanks_%d.png" % ranks)
    if os.path.exists(path):
        os.remove(path)
    command = [mpiexec, "--oversubscribe", "-x", "DISPLAY"]
    if "XAUTHORITY" in os.environ:
        command += ["-x", "XAUTHORITY"]
    command += ["-n", str(ranks), pvbatch, "--symmetric", scene, dtitest.args().plugin, path]
    run = subprocess.run(command, env=environment, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, timeout=300)
    print(run.stdout[-3000:])
    check(run.returncode == 0, "mpiexec -n %d pvbatch ran (exit %d)" % (ranks, run.returncode))
    check(os.path.exists(path), "%d ranks: the picture was saved" % ranks)
    return linetest.read_png(path)


def far_shadow(image, name):
    """Dark columns on the far line (rows through y = 0) and their centre (world x)."""
    xs = (np.arange(SIZE) + 0.5 - SIZE / 2) * PIXEL
    profile = image[SIZE // 2 - 1:SIZE // 2 + 1].mean(axis=2).mean(axis=0)
    on_line = (np.abs(xs) > 0.5) & (np.abs(xs) < 9.5)
    dark = np.where((profile < 0.5 * (KA + LIT_FAR)) & on_line)[0]
    print("%s: %d dark columns centred at x = %s" % (
        name, len(dark), "%.3f" % xs[dark].mean() if len(dark) else "-"))
    check_close(name + ": the near line shadows the far line, as wide as its shadow",
                len(dark) * PIXEL, SHADOW_WIDTH, 1.5 * PIXEL)
    # 2 px: the map spans the off-screen lines too (each rank's bounds must cover the view), so
    # its texels are about a pixel wide here.
    check_close(name + ": where the near line casts it", xs[dark].mean(), SHADOW_X, 2 * PIXEL)
    return dark


one = render(1)
two = render(2)
check((one.max(axis=2) > 0.1).sum() > 5000, "1 rank: both lines are drawn")
dark_one = far_shadow(one, "1 rank")
dark_two = far_shadow(two, "2 ranks")
check(np.array_equal(dark_one, dark_two), "the shadow covers the same columns on 1 and 2 ranks")
difference = np.abs(one - two).max(axis=2)
print("1 vs 2 ranks: mean difference %.5f, %.3f%% pixels off by more than 0.25"
      % (difference.mean(), 100 * np.mean(difference > 0.25)))
check(difference.mean() <= 0.02 and np.mean(difference > 0.25) <= 0.01,
      "the 2-rank picture equals the 1-rank one (the image tests' threshold)")
dtitest.finish()
