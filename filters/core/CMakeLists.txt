set(classes
  vtkChoEmbed
  vtkChoExtract
  vtkMeshMarkEmbedFilter
  vtkMeshMarkExtractFilter
  vtkMeshSanitize
)
vtk_module_add_module(MeshMark::Core
  CLASSES ${classes}
  HEADERS MeshMarkArrayNames.h)
vtk_module_link(MeshMark::Core PRIVATE meshmark_kernels)
