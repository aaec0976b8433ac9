# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::Geodesic
  CLASSES ${classes}
  PRIVATE_HEADERS geodesic_params.h geodesic_source.h
  SOURCES geodesic_params.cxx geodesic_source.cxx)
vtk_module_link(MeshMark::Geodesic PRIVATE meshmark_geodesic_kernel)
