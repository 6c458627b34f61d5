"""The Fig. 4 example script runs and its curls follow Eq. 10 on the tracked fibers: the
displacement never exceeds A l2 / (l1 + l2 + l3) of the local tensor and reaches it on every
fiber; in (a) and (b) the curls grow from bottom (cl = 1) to top, in (c) they keep one size while
their plane turns from horizontal (left) to vertical (right). The pictures are not empty."""
import os
import runpy
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import dtitest
from dtitest import check, point_array

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(dtitest.args().output_dir, "ExampleFig4")
script = os.path.join(root, "scripts", "examples", "fig4_spiral_curls.py")
# Run the example as a user would, in this pvpython process (a failure raises and fails here).
sys.argv = [script, "--plugin", dtitest.args().plugin, "--output-dir", out]
example = runpy.run_path(script, run_name="__main__")
A = example["AMPLITUDE"]

for (pattern, name, _), curl in zip(example["PANELS"], example["curls"]):
    data = dtitest.fetch(curl)
    check(data.GetNumberOfCells() == 9, "(%s) one curl per seed: %d" % ("abc"[pattern],
                                                                       data.GetNumberOfCells()))
    d = point_array(data, "Displacement")
    points = vtk_to_numpy(data.GetPoints().GetData())
    tensors = dtitest.tensors33(point_array(data, "Tensors"))
    eigenvalues = np.linalg.eigvalsh(tensors)  # ascending: l3, l2, l1
    a2 = A * eigenvalues[:, 1] / eigenvalues.sum(axis=1)
    size = np.linalg.norm(d, axis=1)
    check(np.all(size <= a2 + 1e-3), "(%s) |d| <= A l2 / trace everywhere (worst excess %.2g mm)"
          % ("abc"[pattern], np.max(size - a2)))
    offsets = vtk_to_numpy(data.GetLines().GetOffsetsArray())
    fibers = [slice(offsets[i], offsets[i + 1]) for i in range(len(offsets) - 1)]
    heights = np.array([np.median(points[f, 1]) for f in fibers])
    reach = np.array([size[f].max() / a2[f].max() for f in fibers])
    amplitude = np.array([size[f].max() for f in fibers])
    check(np.all(reach > 0.95), "(%s) every curl reaches its envelope (lowest %.3f)"
          % ("abc"[pattern], reach.min()))
    order = np.argsort(heights)
    if pattern in (0, 1):
        check(np.all(np.diff(amplitude[order]) > 0) and amplitude[order][-1] > 3 * amplitude[order][0],
              "(%s) the curls grow from bottom to top: %s mm"
              % ("abc"[pattern], " ".join("%.2f" % v for v in amplitude[order])))
    else:
        check(np.ptp(amplitude) < 0.05 * amplitude.max(),
              "(c) all curls are one size (%.2f to %.2f mm)" % (amplitude.min(), amplitude.max()))
        # Share of the displacement along y on the left and on the right quarter.
        left, right = points[:, 0] < -16, points[:, 0] > 16
        share_y = [np.sum(d[m, 1] ** 2) / np.sum(d[m, 1] ** 2 + d[m, 2] ** 2) for m in (left, right)]
        check(abs(share_y[0] - share_y[1]) > 0.6,
              "(c) the curls' plane turns: %.0f%% of the displacement along y on the left, %.0f%% "
              "on the right" % (100 * share_y[0], 100 * share_y[1]))

    reader = vtkPNGReader()
    reader.SetFileName(os.path.join(out, name))
    reader.Update()
    rgb = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
    drawn = np.mean(rgb.max(axis=1) > 60)  # the background is 0.06 grey (~15)
    check(0.01 < drawn < 0.5, "%s shows the curls on %.1f%% of its pixels" % (name, 100 * drawn))
dtitest.finish()
