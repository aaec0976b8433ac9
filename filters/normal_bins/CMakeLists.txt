# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::NormalBins
  CLASSES ${classes}
  PRIVATE_HEADERS normal_bins_params.h
  SOURCES normal_bins_params.cxx)
vtk_module_link(MeshMark::NormalBins PRIVATE meshmark_normal_bins_kernel)
