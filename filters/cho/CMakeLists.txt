# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::Cho
  CLASSES ${classes})
vtk_module_link(MeshMark::Cho PRIVATE meshmark_cho_kernel)
