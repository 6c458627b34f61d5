# DTIFibers::Filters: thin VTK algorithms over the VTK-free core in Filters/Core.
vtk_module_add_module(DTIFibers::Filters
  CLASSES
    vtkDTIPhantomSource
    vtkDTITensorMeasures
  PRIVATE_CLASSES
    vtkDTITensorArrays)
vtk_module_link(DTIFibers::Filters PRIVATE DTICore)
