"""DTI Spiral Curl in a ParaView state file: every property (non-default values) survives save and
load, and the reloaded pipeline (DTI Phantom -> DTI Fiber Tracking -> DTI Spiral Curl) gives the
same curls."""
import os

import numpy as np

import dtitest
from dtitest import check
from vtkmodules.util.numpy_support import vtk_to_numpy

simple = dtitest.load_plugin()

SETTINGS = dict(Amplitude=3.5, Frequency=0.75, RandomPhase=1, RandomSeed=42, SamplesPerTurn=24,
                AmplitudeMapping=1, CpRange=[0.1, 0.6], ComputeDisplacement=1, CacheAnalysis=0)

phantom = simple.DTIPhantom(Pattern=0, MinimumLinearity=0.2)
tracking = simple.DTIFiberTracking(Input=phantom, SeedingMode=1, SeedSliceAxis=0, ComputeTensors=1)
curl = simple.DTISpiralCurl(Input=tracking, Tensors=["POINTS", "Tensors"], **SETTINGS)
simple.RenameSource("curls", curl)
before = vtk_to_numpy(dtitest.fetch(curl).GetPoints().GetData()).copy()
path = os.path.join(dtitest.args().output_dir, "SpiralCurlState.pvsm")
simple.SaveState(path)

simple.ResetSession()
simple = dtitest.load_plugin()
simple.LoadState(path)
loaded = simple.FindSource("curls")
check(loaded is not None, "the curl proxy is back after LoadState")
for name, value in SETTINGS.items():
    prop = loaded.SMProxy.GetProperty(name)  # raw values (enumerations as numbers)
    got = [prop.GetElement(i) for i in range(prop.GetNumberOfElements())]
    check(np.allclose(got, value), "%s = %s survives the state file" % (name, value))
check(list(loaded.Tensors) == ["POINTS", "Tensors"], "the tensor array selection survives")
after = vtk_to_numpy(dtitest.fetch(loaded).GetPoints().GetData())
check(np.array_equal(before, after), "the reloaded pipeline gives the same curls (%d points)"
      % len(after))

dtitest.finish()
