set(classes
  vtkMSDM2
  vtkMeshComparisonFilter
  vtkSurfaceDistance
)
vtk_module_add_module(MeshMark::Metrics CLASSES ${classes})
vtk_module_link(MeshMark::Metrics PRIVATE meshmark_kernels)
