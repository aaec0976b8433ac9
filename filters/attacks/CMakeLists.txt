# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::Attacks
  CLASSES ${classes}
  PRIVATE_HEADERS attacks_params.h level_series.h
  SOURCES attacks_params.cxx level_series.cxx)
vtk_module_link(MeshMark::Attacks PRIVATE meshmark_kernels meshmark_cgal)
