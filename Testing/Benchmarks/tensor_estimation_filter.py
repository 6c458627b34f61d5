"""DTI Tensor Estimation as a user runs it: a fresh filter's UpdatePipeline() at its defaults
(OLS and WLS) on 100k synthetic voxels (31 volumes: one b = 0, 30 directions at b = 1000, one
prolate tensor, Gaussian noise), best of 3; compare with the core's `build/bin/BenchTensorFit`.

    xvfb-run -a /usr/bin/pvpython Testing/Benchmarks/tensor_estimation_filter.py [DTIFibers.so]
"""
import time, numpy as np
from paraview import simple, servermanager
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkDoubleArray
import sys
PLUGIN = sys.argv[1] if len(sys.argv) > 1 else 'build/lib/paraview-5.11/plugins/DTIFibers/DTIFibers.so'
simple.LoadPlugin(PLUGIN, remote=False, ns=vars(simple))
n=(100,100,10); V=n[0]*n[1]*n[2]
rng=np.random.default_rng(1)
g=rng.standard_normal((30,3)); g/=np.linalg.norm(g,axis=1)[:,None]
b=np.r_[0,np.full(30,1000.0)]; G=np.r_[[[1,0,0]],g]
D=np.diag([1.7e-3,0.3e-3,0.3e-3])
S=1000*np.exp(-b*np.einsum('ij,jk,ik->i',G,D,G))
sig=np.tile(S,(V,1))+rng.normal(0,50,(V,31))
img=vtkImageData(); img.SetDimensions(*n)
a=numpy_to_vtk(np.ascontiguousarray(sig.astype(np.float32)),deep=1); a.SetName("ImageScalars"); img.GetPointData().SetScalars(a)
bv=vtkDoubleArray(); bv.SetName("DWIBValues"); [bv.InsertNextValue(x) for x in b]; img.GetFieldData().AddArray(bv)
gr=vtkDoubleArray(); gr.SetName("DWIGradients"); gr.SetNumberOfComponents(3); [gr.InsertNextTuple3(*x) for x in G]; img.GetFieldData().AddArray(gr)
src=simple.TrivialProducer(); src.GetClientSideObject().SetOutput(img)
for m in ["OLS","WLS"]:
    best=1e9
    for r in range(3):
        f=simple.DTITensorEstimation(Input=src, DWIArray=['POINTS','ImageScalars'], FitMethod=m)
        t=time.perf_counter(); f.UpdatePipeline(); best=min(best,time.perf_counter()-t)
        simple.Delete(f)
    print(m, "filter at defaults: %.3g voxels/s (%d voxels, 31 volumes)" % (V/best, V))
