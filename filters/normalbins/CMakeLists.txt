set(classes
  vtkNormalBinEmbed
  vtkNormalBinExtract
  vtkNormalBinning
  vtkNormalConsistency
)
vtk_module_add_module(MeshMark::NormalBins
  CLASSES ${classes})
vtk_module_link(MeshMark::NormalBins PRIVATE meshmark_kernels)
