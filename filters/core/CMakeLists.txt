# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::Core
  CLASSES ${classes}
  PRIVATE_HEADERS core_params.h method_domains.h private_record.h
  SOURCES core_params.cxx method_domains.cxx)
vtk_module_link(MeshMark::Core PRIVATE meshmark_methods)
