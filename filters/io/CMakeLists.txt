set(classes
  vtkMeshMarkErrorObserver
  vtkMeshMarkOutputWindow
  vtkMeshMarkReader
  vtkMeshMarkWriter
)
vtk_module_add_module(MeshMark::IO CLASSES ${classes})
vtk_module_link(MeshMark::IO PRIVATE meshmark_kernels)
