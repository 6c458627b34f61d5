# DTIFibers::Filters: thin VTK algorithms over the VTK-free core in Filters/Core.
vtk_module_add_module(DTIFibers::Filters
  CLASSES
    vtkDTIPhantomSource
    vtkDTITensorMeasures
    vtkDTIFiberTracking
    vtkDTINrrdReader
    vtkDTITractogramReader
    vtkDTITractogramWriter
    vtkDTINiftiReader
    vtkDTISpiralCurl
    vtkDTITensorEstimation
    vtkDTITractProfile
    vtkDTIFiberSelection
  PRIVATE_HEADERS
    vtkDTIParallel.h
    vtkDTIMemoryBudget.h
    vtkDTINrrdReaderConvert.h
    vtkDTINiftiReaderValues.h
    vtkDTITractProfileOutput.h
    vtkDTIFiberSelectionRegions.h
    vtkDTIFiberSelectionCopy.h
  SOURCES
    vtkDTISpiralCurlChecks.cxx
    vtkDTITractProfileOutput.cxx
    vtkDTIFiberSelectionRegions.cxx # implicit functions and label images as dti::Region
    vtkDTIFiberSelectionCopy.cxx # kept fibers' tuples copied in parallel runs
    vtkDTIParallel.cxx # selects the threaded SMP backend when the library loads
  PRIVATE_CLASSES
    vtkDTITensorArrays
    vtkDTIArrayMemory
    vtkDTIFiberOutput
    vtkDTINrrdReaderChecks)
# vtkDTIFiberTracking's second translation unit and private header.
vtk_module_sources(DTIFibers::Filters
  PRIVATE
    vtkDTIFiberTrackingResults.cxx
    vtkDTIFiberTrackingRegions.cxx
    vtkDTIFiberSeeds.h)
vtk_module_link(DTIFibers::Filters PRIVATE DTICore)
# vtkDTINrrdReader parses NRRD with Teem's nrrd library (Debian libteem-dev). Found by hand:
# Debian's TeemConfig.cmake imports the library from the package's own build folder.
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_library(TEEM_LIBRARY NAMES teem REQUIRED)
vtk_module_include(DTIFibers::Filters PRIVATE "${TEEM_INCLUDE_DIR}")
vtk_module_link(DTIFibers::Filters PRIVATE "${TEEM_LIBRARY}")
