"""DTI Spiral Curl writes a new output into the memory of its previous one (vtkDTIRecycledArrays.h)
only where nobody else can see it: the results are bit for bit a fresh filter's, arrays that a
variable, another array sharing their memory (ShallowCopy) or another data object still hold
keep their values, and arrays that nobody holds any more are in fact taken again (the speed-up
this exists for)."""
import numpy as np

import curlfibers
import dtitest
from dtitest import check
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkCommonDataModel import vtkPolyData

simple = dtitest.load_plugin()

# 200 random-walk fibers of 1 mm steps (every segment resampled), tensors and a scalar array.
rng = np.random.default_rng(3)
fibers = [np.cumsum(rng.normal(0, 0.6, size=(40, 3)), axis=0) for _ in range(200)]
noise = rng.normal(0, 0.3e-3, size=(8000, 3, 3))
tensors = (np.diag([1.7e-3, 0.5e-3, 0.3e-3]) + noise + noise.transpose(0, 2, 1)).reshape(-1, 9)
data = curlfibers.polylines(fibers, {"T": tensors, "S": rng.uniform(size=8000)})
tensor_array = data.GetPointData().GetArray("T")
source = curlfibers.producer(data)


def curl(**properties):
    settings = dict(Tensors=["POINTS", "T"], ComputeDisplacement=1)
    settings.update(properties)
    proxy = simple.DTISpiralCurl(Input=source, **settings)
    return proxy, proxy.GetClientSideObject()


def arrays_of(output):
    """{name: the array's address} of the output's points, point arrays and lines (addresses
    only: a Python reference would itself keep the array from being taken again)."""
    found = {"points": output.GetPoints().GetData().__this__,
             "connectivity": output.GetLines().GetConnectivityArray().__this__}
    for i in range(output.GetPointData().GetNumberOfArrays()):
        found[output.GetPointData().GetArrayName(i)] = output.GetPointData().GetArray(i).__this__
    return found


def values_of(output):
    """Copies of the output's points, point arrays and connectivity."""
    found = {"points": vtk_to_numpy(output.GetPoints().GetData()).copy(),
             "connectivity": vtk_to_numpy(output.GetLines().GetConnectivityArray()).copy()}
    for i in range(output.GetPointData().GetNumberOfArrays()):
        found[output.GetPointData().GetArrayName(i)] = vtk_to_numpy(
            output.GetPointData().GetArray(i)).copy()
    return found


def fresh(**properties):
    """The output of a new filter (nothing to recycle) with these properties."""
    algorithm = curl(**properties)[1]
    algorithm.Update()
    return values_of(algorithm.GetOutput())


def same_values(a, b):
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def input_changed(scale):
    vtk_to_numpy(tensor_array)[:] = tensors * scale
    tensor_array.Modified()
    source.GetClientSideObject().Modified()


for cache in (1, 0):
    input_changed(1.0)
    proxy, algorithm = curl(CacheAnalysis=cache, RandomSeed=1)
    algorithm.Update()
    before = arrays_of(algorithm.GetOutput())
    check(len(before) == 5, "cache %d: points, T, S, Displacement, connectivity: %s"
          % (cache, sorted(before)))

    # 1. Nobody else holds the output: a new input goes into the same arrays, and the result is
    # bit for bit a fresh filter's.
    input_changed(2.0)
    proxy.RandomSeed = 2  # (pushed to the filter at once)
    algorithm.Update()
    after = arrays_of(algorithm.GetOutput())
    # (Points and Displacement, both 3 doubles a vertex, may trade arrays.)
    check(set(after.values()) == set(before.values()),
          "cache %d: a new input is written into the previous output's arrays" % cache)
    check(same_values(values_of(algorithm.GetOutput()), fresh(RandomSeed=2, CacheAnalysis=cache)),
          "cache %d: recycled arrays give a fresh filter's output bit for bit" % cache)
    # A new seed only (the cached synthesis when the analysis is kept): the points again.
    proxy.RandomSeed = 3
    algorithm.Update()
    check(set(arrays_of(algorithm.GetOutput()).values()) == set(before.values()),
          "cache %d: a new seed is written into the previous arrays" % cache)
    check(same_values(values_of(algorithm.GetOutput()), fresh(RandomSeed=3, CacheAnalysis=cache)),
          "cache %d: ... and equals a fresh filter's output" % cache)

    # 2. Held by a Python variable, by arrays sharing their memory (ShallowCopy), then by
    # another data object: those keep their values through new executions.
    output = algorithm.GetOutput()
    held_points = output.GetPoints().GetData()
    shared_tensors = vtkDoubleArray()
    shared_tensors.ShallowCopy(output.GetPointData().GetArray("T"))
    shared_connectivity = output.GetLines().GetConnectivityArray().NewInstance()
    shared_connectivity.ShallowCopy(output.GetLines().GetConnectivityArray())
    del output
    expected = {"points": vtk_to_numpy(held_points).copy(),
                "T": vtk_to_numpy(shared_tensors).copy(),
                "connectivity": vtk_to_numpy(shared_connectivity).copy()}
    copy = None
    for seed, scale in ((4, 3.0), (5, 3.0), (6, 4.0), (7, 4.0)):
        if seed == 6:
            copy = vtkPolyData()
            copy.ShallowCopy(algorithm.GetOutput())
            expected["copy"] = values_of(copy)
        input_changed(scale)
        proxy.RandomSeed = seed
        algorithm.Update()
        now = values_of(algorithm.GetOutput())
        check(not np.array_equal(now["points"], expected["points"]), "cache %d: new curls" % cache)
        check(np.array_equal(vtk_to_numpy(held_points), expected["points"]),
              "cache %d: points held by a variable keep their values" % cache)
        check(np.array_equal(vtk_to_numpy(shared_tensors), expected["T"]),
              "cache %d: an array sharing the memory of the carried tensors keeps it" % cache)
        check(np.array_equal(vtk_to_numpy(shared_connectivity), expected["connectivity"]),
              "cache %d: an array sharing the connectivity's memory keeps it" % cache)
        if copy is not None:
            check(same_values(values_of(copy), expected["copy"]),
                  "cache %d: a shallow copy of a previous output keeps all of it" % cache)
        check(same_values(now, fresh(RandomSeed=seed, CacheAnalysis=cache)),
              "cache %d: the new output is a fresh filter's bit for bit" % cache)
    check(held_points.__this__ not in arrays_of(algorithm.GetOutput()).values(),
          "cache %d: held points are not the output's any more" % cache)
dtitest.finish()
