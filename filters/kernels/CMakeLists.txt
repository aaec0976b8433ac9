# Pure C++/Eigen kernels: no VTK, testable on their own.
# Every *.cpp here but the CGAL wrappers (a new kernel needs no edit).
file(GLOB kernel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER kernel_sources EXCLUDE REGEX "/cgal_[^/]*[.]cpp$")
add_library(meshmark_kernels STATIC ${kernel_sources})
target_include_directories(meshmark_kernels PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(meshmark_kernels
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::SODIUM ZLIB::ZLIB ${FEC_LIBRARY} ${MESHMARK_NLOPT_TARGET} nlohmann_json::nlohmann_json)
target_include_directories(meshmark_kernels PRIVATE ${FEC_INCLUDE_DIR})
set_target_properties(meshmark_kernels PROPERTIES POSITION_INDEPENDENT_CODE ON)

# CGAL is a heavy header library: one translation unit, its own library.
find_package(CGAL REQUIRED)
add_library(meshmark_cgal STATIC cgal_mesh_ops.cpp cgal_simplify.cpp cgal_remesh.cpp)
target_link_libraries(meshmark_cgal PUBLIC meshmark_kernels PRIVATE CGAL::CGAL)
set_target_properties(meshmark_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Reference geodesics (exact and heat method) for tests and benchmarks only.
option(MESHMARK_BUILD_REFERENCE_GEODESICS "Build CGAL's reference geodesics (tests, benchmarks)" ON)
if(MESHMARK_BUILD_REFERENCE_GEODESICS)
  add_library(meshmark_cgal_geodesics STATIC cgal_geodesics.cpp)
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
