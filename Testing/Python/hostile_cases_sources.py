"""Hostile cases of DTI Phantom (every numeric property at and beyond its range, the enumeration
out of range) and DTI Tensor Measures (bad tensors, component counts, cell arrays, empty and
degenerate images, composite and polygonal inputs)."""
import numpy as np

from hostile_context import GOOD, INF, ISO, NAN, sweep
from hostile_driver import Case

MEASURES = ("Eigenvalues", "E1", "E2", "E3", "FA", "RA", "Cl", "Cp", "Cs",
            "NormalizedEigenvalues", "MeanDiffusivity", "DirectionColor", "TensorStatus")
ALL_ON = {"Compute" + name: 1 for name in MEASURES}


def phantom_cases():
    cases = []
    scalars = [("MeanDiffusivity", 0.0, 3e-3, "Mean Diffusivity"),
               ("MinimumLinearity", 0.0, 0.99, "Minimum Linearity"),
               ("HelixPitch", 1e-3, 1000.0, "Helix Pitch"),
               ("BackgroundDiffusivity", 0.0, 3e-3, "Background Diffusivity"),
               ("NoiseLevel", 0.0, 1.0, "Noise Level")]
    pattern_of = {"HelixPitch": 4, "BackgroundDiffusivity": 6, "NoiseLevel": 0}
    for prop, lo, hi, label in scalars:
        pattern = pattern_of.get(prop, 0)
        cases += sweep("DTIPhantom", prop, lo, hi,
                       lambda c, v, p=prop, pat=pattern: c.phantom(Pattern=pat, Background=1,
                                                                   **{p: v}),
                       words=(prop, label))
    cases += sweep("DTIPhantom", "NoiseSeed", 0, None,
                   lambda c, v: c.phantom(NoiseLevel=0.1, NoiseSeed=v), integer=True)
    cases += sweep("DTIPhantom", "Pattern", 0, 7, lambda c, v: c.phantom(Pattern=v),
                   integer=True, enum=True)
    for i in range(3):
        def dims(c, v, i=i):
            d = [8, 8, 4]
            d[i] = v
            return c.phantom(Dimensions=d)
        cases += sweep("DTIPhantom", "Dimensions", 1, 1024, dims, integer=True, component=i)

        def spacing(c, v, i=i):
            s = [2.0, 2.0, 2.0]
            s[i] = v
            return c.phantom(Spacing=s)
        if i == 1:
            cases += sweep("DTIPhantom", "Spacing", 1e-6, None, spacing, component=i)
    for i in (0, 2):
        def bundle(c, v, i=i):
            e = [1.7e-3, 0.5e-3, 0.3e-3]
            e[i] = v
            return c.phantom(Pattern=5, BundleEigenvalues=e)
        cases += sweep("DTIPhantom", "BundleEigenvalues", 0.0, 3e-3, bundle, component=i,
                       words=("BundleEigenvalues", "Bundle Eigenvalues"))
    for value in ([0, 0, 0], [NAN, 1, 0], [INF, 0, 0], [1e300, 1e300, 0], [1e-300, 0, 0]):
        cases.append(Case("DTIPhantom.BundleDirection=%r" % value, "DTIPhantom",
                          lambda c, v=value: c.phantom(Pattern=5, BundleDirection=v),
                          expect="either", words=("BundleDirection", "Bundle Direction")))
    cases.append(Case("DTIPhantom.Background=7", "DTIPhantom",
                      lambda c: c.phantom(Background=7), words=("Background",)))
    cases.append(Case("DTIPhantom.Dimensions=1024^3", "DTIPhantom",
                      lambda c: c.phantom(Dimensions=[1024, 1024, 1024]), expect="error",
                      words=("Dimensions",)))
    # 1024 x 1024 x 95 voxels is under the documented 1e8 but 7 GB of tensors: more than the
    # child's address space allows, so the memory budget must refuse it.
    cases.append(Case("DTIPhantom.Dimensions=1024x1024x95 (7 GB)", "DTIPhantom",
                      lambda c: c.phantom(Dimensions=[1024, 1024, 95]), expect="error",
                      words=("memory", "GiB", "Dimensions")))
    cases.append(Case("DTIPhantom.Dimensions=1024x1024x2 brain-like noisy", "DTIPhantom",
                      lambda c: c.phantom(Pattern=7, Dimensions=[1024, 1024, 2], NoiseLevel=1),
                      max_mb=1200))
    cases.append(Case("DTIPhantom.Dimensions=1x1x1 brain-like", "DTIPhantom",
                      lambda c: c.phantom(Pattern=7, Dimensions=[1, 1, 1])))
    return cases


def measures(context, source, **properties):
    settings = dict(ALL_ON)
    settings.update(properties)
    return context.simple.DTITensorMeasures(Input=source, **settings)


def tensor_rows():
    """Named bad tensors (9 components, row-major)."""
    good = GOOD
    return {
        "NaN": np.where(np.arange(9) == 4, NAN, good),
        "all NaN": np.full(9, NAN),
        "Inf": np.where(np.arange(9) == 1, INF, good),
        "-Inf": np.where(np.arange(9) == 8, -INF, good),
        "zero": np.zeros(9),
        "negative-definite": -good,
        "indefinite": np.diag([2e-3, 1e-3, -0.5e-3]).ravel(),
        "huge 1e300": good * 1e303,
        "huge 1e308 off-diagonal": np.array([1, 1e308, 0, 1e308, 1, 0, 0, 0, 1.0]),
        "tiny 1e-300": good * 1e-297,
        "denormal 1e-320": np.full(9, 1e-320),
        "isotropic": ISO,
        "asymmetric": np.array([1e-3, 5e-4, 0, -5e-4, 1e-3, 0, 0, 0, 1e-3]),
        "rank one": np.outer([1, 2, 3], [1, 2, 3]).ravel() * 1e-4,
        "equal eigenvalues 1e-3 and tiny noise": ISO + 1e-19,
        "max double": np.full(9, 1.7976931348623157e308),
    }


def measures_cases():
    cases = []
    rows = tensor_rows()
    for label, row in rows.items():
        cases.append(Case("DTITensorMeasures.tensors=%s" % label, "DTITensorMeasures",
                          lambda c, r=row: measures(c, c.image(dims=(2, 2, 1), tensors=r)),
                          words=("T", "tensor"), produced=MEASURES, nonfinite_ok=("T",)))
    mixed = np.array(list(rows.values()))
    cases.append(Case("DTITensorMeasures.tensors=all bad ones side by side", "DTITensorMeasures",
                      lambda c: measures(c, c.image(dims=(len(mixed), 1, 1), tensors=mixed)),
                      words=("tensor",), produced=MEASURES, nonfinite_ok=("T",)))
    six = np.array([1.7e-3, 0.3e-3, 0.3e-3, NAN, 0, 0])
    cases.append(Case("DTITensorMeasures.6 components with NaN", "DTITensorMeasures",
                      lambda c: measures(c, c.image(tensors=six)), words=("tensor",),
                      produced=MEASURES, nonfinite_ok=("T",)))
    cases.append(Case("DTITensorMeasures.6 components", "DTITensorMeasures",
                      lambda c: measures(c, c.image(tensors=[1.7e-3, 3e-4, 3e-4, 0, 0, 0])),
                      expect="ok", produced=MEASURES))
    for count in (0, 1, 3, 4, 5, 7, 8, 10, 18):
        cases.append(Case("DTITensorMeasures.%d components" % count, "DTITensorMeasures",
                          lambda c, n=count: measures(c, c.image(tensors=np.full(n, 1e-3)),
                                                      Tensors=["POINTS", "T"]),
                          expect="error", words=("component",), produced=MEASURES))
    cases.append(Case("DTITensorMeasures.cell tensors", "DTITensorMeasures",
                      lambda c: measures(c, c.image(cell=True), Tensors=["CELLS", "T"]),
                      produced=MEASURES))
    cases.append(Case("DTITensorMeasures.cell tensors on an empty image", "DTITensorMeasures",
                      lambda c: measures(c, c.image(dims=(0, 0, 0), cell=True),
                                         Tensors=["CELLS", "T"]), words=("T", "tensor")))
    cases.append(Case("DTITensorMeasures.integer tensors", "DTITensorMeasures",
                      lambda c: measures(c, c.producer(_int_tensors(c)), Tensors=["POINTS", "T"]),
                      words=("T", "tensor", "type"), produced=MEASURES))
    for dims in ((0, 0, 0), (1, 1, 1), (1, 5, 1), (1, 1, 1000)):
        cases.append(Case("DTITensorMeasures.image %dx%dx%d" % dims, "DTITensorMeasures",
                          lambda c, d=dims: measures(c, c.image(dims=d)), words=("T", "tensor")))
    for label, geometry in (("spacing 0", dict(spacing=(0, 0, 0))),
                            ("spacing NaN", dict(spacing=(NAN, 1, 1))),
                            ("origin Inf", dict(origin=(INF, 0, 0))),
                            ("direction NaN", dict(direction=np.full(9, NAN))),
                            ("direction singular", dict(direction=np.zeros(9)))):
        cases.append(Case("DTITensorMeasures.%s" % label, "DTITensorMeasures",
                          lambda c, g=geometry: measures(c, c.image(**g)), produced=MEASURES,
                          words=("spacing", "origin", "direction"), nonfinite_ok=("geometry",)))
    cases.append(Case("DTITensorMeasures.no tensors selected, none active", "DTITensorMeasures",
                      lambda c: measures(c, c.image(active=False)), words=("tensor",),
                      produced=MEASURES))
    cases.append(Case("DTITensorMeasures.missing array name", "DTITensorMeasures",
                      lambda c: measures(c, c.image(), Tensors=["POINTS", "Nope"]),
                      words=("Nope", "tensor"), produced=MEASURES))
    cases.append(Case("DTITensorMeasures.field array selected", "DTITensorMeasures",
                      lambda c: measures(c, c.producer(_field_array(c)), Tensors=["FIELD", "T"]),
                      words=("field", "tensor"), produced=MEASURES))
    cases.append(Case("DTITensorMeasures.polydata with NaN points", "DTITensorMeasures",
                      lambda c: measures(c, c.poly([[[NAN, 0, 0], [1, 1, 1]]])),
                      produced=MEASURES, nonfinite_ok=("geometry",)))
    cases.append(Case("DTITensorMeasures.multiblock with an empty block", "DTITensorMeasures",
                      lambda c: measures(c, c.multiblock([c.image_data(), None,
                                                          c.image_data(dims=(0, 0, 0))])),
                      words=("tensor", "vtkDataSet", "composite")))
    # Valid phantoms (l3 = 0 exactly) must not warn: with 1024 rows the eigen-solver's l3 came
    # out as -1.3e-17 next to l1 = 2.1e-3, beyond the old 8-ulp tolerance.
    for pattern, dims in ((0, [32, 1024, 1]), (2, [1024, 32, 1]), (0, [64, 4096, 1])):
        cases.append(Case("DTITensorMeasures.Pattern %d %dx%dx%d phantom, no warning"
                          % ((pattern,) + tuple(dims)), "DTITensorMeasures",
                          lambda c, p=pattern, d=dims: measures(c, c.phantom(Pattern=p,
                                                                             Dimensions=d)),
                          expect="quiet", produced=MEASURES))
    cases.append(Case("DTITensorMeasures.all off", "DTITensorMeasures",
                      lambda c: c.simple.DTITensorMeasures(
                          Input=c.image(), **{k: 0 for k in ALL_ON})))
    for value in (2, -1, 255):
        cases.append(Case("DTITensorMeasures.ComputeFA=%d" % value, "DTITensorMeasures",
                          lambda c, v=value: measures(c, c.image(), ComputeFA=v),
                          words=("ComputeFA",), produced=MEASURES))
    return cases


def _int_tensors(context):
    image = context.image_data()
    array = image.GetPointData().GetArray("T")
    from vtkmodules.vtkCommonCore import vtkIntArray
    ints = vtkIntArray()
    ints.DeepCopy(array)
    ints.SetName("T")
    image.GetPointData().RemoveArray("T")
    image.GetPointData().AddArray(ints)
    return image


def _field_array(context):
    image = context.image_data(active=False)
    image.GetFieldData().AddArray(image.GetPointData().GetArray("T"))
    image.GetPointData().RemoveArray("T")
    return image


def cases():
    return phantom_cases() + measures_cases()
