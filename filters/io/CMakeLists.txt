# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::IO
  CLASSES ${classes}
  # Not installed: they speak the kernels' types (TriMesh, ParallelFor).
  PRIVATE_HEADERS domain_check.h polydata_access.h smp_parallel.h
  SOURCES domain_check.cxx polydata_access.cxx smp_parallel.cxx)
# Public: polydata_access.h speaks the kernels' mesh types.
vtk_module_link(MeshMark::IO PUBLIC meshmark_kernels)
