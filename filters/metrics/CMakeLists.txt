# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::Metrics
  CLASSES ${classes}
  PRIVATE_HEADERS closest_points.h metrics_params.h
  SOURCES closest_points.cxx metrics_params.cxx)
vtk_module_link(MeshMark::Metrics PRIVATE meshmark_kernels)
