set(classes
  vtkFastMarchingGeodesic
  vtkGeodesicEmbed
  vtkGeodesicExtract
  vtkGeodesicSource
  vtkGeodesicStrips
  vtkMomentAlignment
)
vtk_module_add_module(MeshMark::Geodesic
  CLASSES ${classes}
  PRIVATE_HEADERS MeshMarkGeodesicSource.h
  SOURCES MeshMarkGeodesicSource.cxx)
vtk_module_link(MeshMark::Geodesic PRIVATE meshmark_kernels)
