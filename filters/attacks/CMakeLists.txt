set(classes
  vtkNoiseAttack
  vtkReorderAttack
  vtkSimilarityAttack
)
vtk_module_add_module(MeshMark::Attacks CLASSES ${classes})
vtk_module_link(MeshMark::Attacks PRIVATE meshmark_kernels)
