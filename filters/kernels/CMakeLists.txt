# Pure C++/Eigen kernels shared by the methods: no VTK, testable on their
# own. One folder per concern (docs/layout.md): mesh and topology,
# geometry, formats, crypto and payload, the descriptions, the attacks, and
# the CGAL wrappers (their own libraries below). Every *.cpp of every folder
# but cgal/ is in the library. Each method's own kernel is in its folder,
# filters/<method>/kernel (cmake/MeshMarkKernels.cmake).
file(GLOB kernel_entries LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(MESHMARK_KERNEL_FOLDERS "")
foreach(entry IN LISTS kernel_entries)
  get_filename_component(folder ${entry} NAME)
  if(IS_DIRECTORY ${entry} AND NOT folder STREQUAL "cgal")
    list(APPEND MESHMARK_KERNEL_FOLDERS ${folder})
  endif()
endforeach()
set(kernel_sources "")
set(kernel_include_dirs "")
foreach(folder IN LISTS MESHMARK_KERNEL_FOLDERS)
  file(GLOB folder_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  list(APPEND kernel_sources ${folder_sources})
  list(APPEND kernel_include_dirs $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${folder}>)
endforeach()
add_library(meshmark_kernels STATIC ${kernel_sources})
# Headers are included by name ("mesh_topology.h"): every folder is on the path.
target_include_directories(meshmark_kernels PUBLIC ${kernel_include_dirs})
target_link_libraries(meshmark_kernels
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::SODIUM ZLIB::ZLIB ${FEC_LIBRARY} nlohmann_json::nlohmann_json)
target_include_directories(meshmark_kernels PRIVATE ${FEC_INCLUDE_DIR})
set_target_properties(meshmark_kernels PROPERTIES POSITION_INDEPENDENT_CODE ON)

# CGAL is a heavy header library: one translation unit, its own library.
find_package(CGAL REQUIRED)
add_library(meshmark_cgal STATIC cgal/cgal_mesh_ops.cpp cgal/cgal_simplify.cpp cgal/cgal_remesh.cpp)
target_include_directories(meshmark_cgal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cgal>)
target_link_libraries(meshmark_cgal PUBLIC meshmark_kernels PRIVATE CGAL::CGAL)
set_target_properties(meshmark_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Reference geodesics (exact and heat method) for tests and benchmarks only.
option(MESHMARK_BUILD_REFERENCE_GEODESICS "Build CGAL's reference geodesics (tests, benchmarks)" ON)
if(MESHMARK_BUILD_REFERENCE_GEODESICS)
  add_library(meshmark_cgal_geodesics STATIC cgal/cgal_geodesics.cpp)
  target_include_directories(meshmark_cgal_geodesics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cgal>)
  target_link_libraries(meshmark_cgal_geodesics PUBLIC meshmark_kernels PRIVATE CGAL::CGAL Eigen3::Eigen)
  target_compile_definitions(meshmark_cgal_geodesics PRIVATE CGAL_EIGEN3_ENABLED)
  # Under the sanitizers, UBSan's bool check stops the tests inside CGAL 5.5:
  # Eigen_sparse_matrix's default constructor leaves m_is_symmetric
  # uninitialised, and the heat method's update_kronecker_delta() swaps such
  # a matrix (Surface_mesh_geodesic_distances_3.h:263), loading the bool; the
  # value lands in a temporary that is destroyed. This library is the heat
  # method the tests and the geodesic benchmark compare the fast marching
  # with (not part of meshmark), so the check is off here alone.
  if(MESHMARK_SANITIZE)
    target_compile_options(meshmark_cgal_geodesics PRIVATE -fno-sanitize=bool)
  endif()
endif()
