find_package(benchmark REQUIRED)
add_executable(speed_bench speed_bench.cpp)
target_link_libraries(speed_bench PRIVATE MeshMark::IO MeshMark::Core MeshMark::Cho VTK::CommonCore
  VTK::CommonDataModel benchmark::benchmark meshmark_allocator)
vtk_module_autoinit(TARGETS speed_bench MODULES MeshMark::IO MeshMark::Core VTK::IOXML
  VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
set_target_properties(speed_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(geodesic_bench geodesic_bench.cpp)
target_link_libraries(geodesic_bench PRIVATE meshmark_methods meshmark_cgal_geodesics MeshMark::IO
  MeshMark::Core MeshMark::Geodesic VTK::CommonCore VTK::CommonDataModel benchmark::benchmark meshmark_allocator)
vtk_module_autoinit(TARGETS geodesic_bench MODULES MeshMark::IO MeshMark::Core MeshMark::Geodesic
  VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
set_target_properties(geodesic_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(normal_bins_bench normal_bins_bench.cpp)
target_link_libraries(normal_bins_bench PRIVATE meshmark_methods MeshMark::IO MeshMark::Core
  MeshMark::SurfacePrivate
  MeshMark::NormalBins VTK::CommonCore VTK::CommonDataModel benchmark::benchmark meshmark_allocator)
vtk_module_autoinit(TARGETS normal_bins_bench MODULES MeshMark::IO MeshMark::Core
  MeshMark::NormalBins VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
set_target_properties(normal_bins_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(registry_bench registry_bench.cpp)
target_link_libraries(registry_bench PRIVATE meshmark_batch benchmark::benchmark)
set_target_properties(registry_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
