# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::SurfacePrivate
  CLASSES ${classes})
vtk_module_link(MeshMark::SurfacePrivate PRIVATE meshmark_surface_private_kernel)
