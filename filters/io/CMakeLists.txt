# Every vtk*.h here is a class of the module (a new filter needs no edit).
meshmark_module_classes(classes)
vtk_module_add_module(MeshMark::IO
  CLASSES ${classes}
  HEADERS MeshMarkPolyDataAccess.h MeshMarkParallel.h
  SOURCES MeshMarkPolyDataAccess.cxx MeshMarkParallel.cxx)
# Public: MeshMarkPolyDataAccess.h speaks the kernels' mesh types.
vtk_module_link(MeshMark::IO PUBLIC meshmark_kernels)
