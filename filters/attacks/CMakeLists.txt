set(classes
  vtkClusterAttack
  vtkCropAttack
  vtkMeshMarkAttack
  vtkNoiseAttack
  vtkQuantizeAttack
  vtkRemeshAttack
  vtkReorderAttack
  vtkSimilarityAttack
  vtkSimplifyAttack
  vtkSincSmoothAttack
  vtkSmoothAttack
  vtkSubdivideAttack
)
vtk_module_add_module(MeshMark::Attacks CLASSES ${classes})
vtk_module_link(MeshMark::Attacks PRIVATE meshmark_kernels meshmark_cgal)
