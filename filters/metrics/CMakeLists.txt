set(classes
  vtkMSDM2
  vtkMeshComparisonFilter
  vtkSurfaceDistance
)
vtk_module_add_module(MeshMark::Metrics
  CLASSES ${classes}
  PRIVATE_HEADERS MeshMarkClosestPoints.h
  SOURCES MeshMarkClosestPoints.cxx)
vtk_module_link(MeshMark::Metrics PRIVATE meshmark_kernels)
