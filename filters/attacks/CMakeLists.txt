# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::Attacks
  CLASSES ${classes}
  PRIVATE_HEADERS MeshMarkLevelSeries.h
  SOURCES MeshMarkLevelSeries.cxx)
vtk_module_link(MeshMark::Attacks PRIVATE meshmark_kernels meshmark_cgal)
