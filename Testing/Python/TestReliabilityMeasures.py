"""DTI Tensor Measures on valid default pipelines and hostile selections:

- the paper's own phantoms (Fig. 4(a), Fig. 4(c)) with default measures give no warning: an
  eigenvalue that is 0 in exact arithmetic and -1e-20 after rounding is 0 (the tolerance of
  Filters/Core/DTIMeasures.h), while a real negative eigenvalue, however small against the
  rounding of the others, still warns and is marked TensorStatus = 1;
- the Tensors selection never defaults to a field array of another source (an empty tracking
  output that was the active source), and a field-array selection falls back to the active
  tensors with a warning instead of failing.
"""
import numpy as np

import dtitest
from dtitest import CapturedErrors, check, point_array
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkImageData

simple = dtitest.load_plugin()

# --- item 3: no warning on the paper's default pipelines ---------------------------------------
for pattern, label in ((0, "Fig. 4(a)"), (2, "Fig. 4(c)")):
    phantom = simple.DTIPhantom(Pattern=pattern)
    with CapturedErrors() as log:
        data = dtitest.fetch(simple.DTITensorMeasures(Input=phantom))
    check("negative eigenvalues" not in log.text and "Warning" not in log.text,
          "%s + default measures: no warning (got %r)" % (label, log.text[:300]))
    with CapturedErrors() as log:
        data = dtitest.fetch(simple.DTITensorMeasures(
            Input=phantom, ComputeTensorStatus=1, ComputeEigenvalues=1))
    status = point_array(data, "TensorStatus")
    lam = point_array(data, "Eigenvalues")
    trace = lam.sum(axis=1)
    check(np.count_nonzero(status == 1) == 0,
          "%s: no tensor marked negative (%d of %d; smallest l3 %.3g, l3/trace down to %.3g)"
          % (label, np.count_nonzero(status == 1), status.size, lam[:, 2].min(),
             (lam[:, 2] / trace).min()))
    check(np.all(lam[:, 2] > -1e-12 * trace), "%s: every l3 is 0 up to rounding" % label)

# --- a real negative eigenvalue still warns, however small; rounding-sized ones do not --------
cases = [
    ("rounding-sized l3 = -1e-20", np.diag([2e-3, 1e-3, -1e-20]), 0),
    ("exact zero l3", np.diag([2e-3, 1e-3, 0.0]), 0),
    ("small real negative l3 = -1e-12", np.diag([2e-3, 1e-3, -1e-12]), 1),
    ("clearly negative l3 = -0.5e-3", np.diag([2e-3, 1e-3, -0.5e-3]), 1),
    ("rotated rounding-sized l3", None, 0),
]
rows = []
for name, tensor, _ in cases:
    if tensor is None:
        # A rotated planar tensor: its l3 is 0 in exact arithmetic, rounding makes it +-1e-20.
        c, s = np.cos(0.3), np.sin(0.3)
        r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
        tensor = r @ np.diag([1.7e-3, 1.7e-3, 0.0]) @ r.T
    rows.append(tensor.ravel())
image = vtkImageData()
image.SetDimensions(len(rows), 1, 1)
array = numpy_to_vtk(np.ascontiguousarray(rows, dtype=float), deep=1)
array.SetName("T")
image.GetPointData().AddArray(array)
producer = simple.TrivialProducer()
producer.GetClientSideObject().SetOutput(image)
with CapturedErrors() as log:
    data = dtitest.fetch(simple.DTITensorMeasures(
        Input=producer, Tensors=["POINTS", "T"], ComputeTensorStatus=1, ComputeEigenvalues=1))
status = point_array(data, "TensorStatus")
for (name, _, expected), got in zip(cases, status):
    check(got == expected, "%s: TensorStatus %d (expected %d)" % (name, got, expected))
check("2 of 5 tensors" in log.text and "negative eigenvalues" in log.text,
      "the two real negative eigenvalues are counted in a warning")

# --- item 6: the Tensors default never picks another source's field array -------------------
ph = simple.DTIPhantom(Pattern="Oblique Bundle", Dimensions=[16, 16, 8])
tracking = simple.DTIFiberTracking(Input=ph, StoppingThreshold=1.0)  # legal, 0 fibers
tracking.UpdatePipeline()
simple.SetActiveSource(tracking)
check(simple.GetActiveSource() == tracking, "the empty tracking output is the active source")
with CapturedErrors() as log:
    measures = simple.DTITensorMeasures(Input=ph)
    selection = list(measures.Tensors)
    data = dtitest.fetch(measures)
check(selection[0] != "FIELD" and "NumberOfSeeds" not in selection,
      "Tensors does not default to a field array (got %s)" % selection)
check(data.GetPointData().GetArray("FA") is not None and "ERROR" not in log.text,
      "measures on the phantom compute FA (log: %r)" % log.text[:300])

# A field-array selection (an older state, a script) falls back to the active tensors.
with CapturedErrors() as log:
    data = dtitest.fetch(simple.DTITensorMeasures(Input=ph, Tensors=["FIELD", "NumberOfSeeds"]))
check(data.GetPointData().GetArray("FA") is not None,
      "a field-array selection falls back to the active tensors: FA present")
check("field array" in log.text and "ERROR" not in log.text,
      "the fallback is said in a warning (log: %r)" % log.text[:300])

# A point array that does not exist is still an error (no silent substitute).
with CapturedErrors() as log:
    data = dtitest.fetch(simple.DTITensorMeasures(Input=ph, Tensors=["POINTS", "NoSuchArray"]))
check(data.GetPointData().GetArray("FA") is None and "no tensor array" in log.text,
      "a missing named point array is an error, not a substitute")

dtitest.finish()
