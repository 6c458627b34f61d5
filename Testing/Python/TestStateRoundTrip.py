"""Every property of the plugin's proxies, set away from its default, survives a .pvsm state
file round trip (SaveState, ResetSession, LoadState)."""
import os

import dtitest
from dtitest import check

simple = dtitest.load_plugin()

phantom = simple.DTIPhantom(
    Pattern="Helix", Dimensions=[12, 10, 6], Spacing=[1.5, 2.0, 2.5], MeanDiffusivity=0.8e-3,
    BundleEigenvalues=[1.6e-3, 0.6e-3, 0.2e-3], MinimumLinearity=0.05, HelixPitch=25.0,
    BundleDirection=[1, 1, 0], Background=1, BackgroundDiffusivity=0.9e-3, NoiseLevel=0.02,
    NoiseSeed=11)
simple.RenameSource("phantom", phantom)
measures = simple.DTITensorMeasures(
    Input=phantom, ComputeEigenvalues=1, ComputeE1=1, ComputeE2=0, ComputeE3=1, ComputeFA=0,
    ComputeRA=1, ComputeCl=1, ComputeCp=0, ComputeCs=1, ComputeNormalizedEigenvalues=1,
    ComputeMeanDiffusivity=1, ComputeDirectionColor=1, ComputeTensorStatus=1)
simple.RenameSource("measures", measures)
measures.UpdatePipeline()

defaults = dtitest.property_values(simple.DTIPhantom())
changed = [k for k, v in dtitest.property_values(phantom).items() if defaults.get(k) != v]
check(len(changed) >= 12, "the test phantom differs from the defaults in %d properties" % len(changed))

dtitest.check_state_round_trip({"phantom": phantom, "measures": measures},
                               os.path.join(dtitest.args().output_dir, "StateRoundTrip.pvsm"))
dtitest.finish()
