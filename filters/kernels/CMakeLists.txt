# Pure C++/Eigen kernels shared by the methods: no VTK, testable on their
# own. One folder per concern (docs/layout.md), each its own library
# (meshmark_kernel_<area>) that links the areas it uses and no other, so
# that a dependency between areas is declared here; headers are included
# with their area ("geometry/registration.h"), and scripts/check-includes.py
# (a test) refuses an include the declarations do not allow and any cycle.
# Each method's own kernel is in its folder, filters/<method>/kernel
# (cmake/MeshMarkKernels.cmake); meshmark_kernels links every area.
#
#   mesh         containers, topology, clean-up, parallel_for, vec3
#   formats      parsers and writers, atomic output, file policies, text  -> mesh (and Draco,
#                for .drc and glTF's KHR_draco_mesh_compression; lib3mf for 3MF)
#   crypto       keyed randomness, payload coding, detection, codewords   -> formats
#   geometry     normals, moments, BVH, sampling, registration, MSDM2     -> crypto mesh
#   records      the owners' signed records                               -> geometry crypto formats mesh
#   description  the method and parameter descriptions                    (none)
#   attacks      the attacks' geometry                                    -> geometry crypto formats mesh
#   cgal         the CGAL wrappers (below)                                -> geometry mesh
function(meshmark_kernel_area area)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DEPENDS;LIBS")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  set(target meshmark_kernel_${area})
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
  set(deps "")
  foreach(d IN LISTS arg_DEPENDS)
    list(APPEND deps meshmark_kernel_${d})
  endforeach()
  target_link_libraries(${target} PUBLIC Eigen3::Eigen ${deps} PRIVATE ${arg_LIBS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(MESHMARK_KERNEL_AREAS ${MESHMARK_KERNEL_AREAS} ${target} PARENT_SCOPE)
endfunction()

set(MESHMARK_KERNEL_AREAS "")
meshmark_kernel_area(mesh)
meshmark_kernel_area(formats DEPENDS mesh LIBS ZLIB::ZLIB nlohmann_json::nlohmann_json draco::draco
  MeshMark::lib3mf)
meshmark_kernel_area(crypto DEPENDS formats LIBS PkgConfig::SODIUM ${FEC_LIBRARY}
  nlohmann_json::nlohmann_json)
target_include_directories(meshmark_kernel_crypto PRIVATE ${FEC_INCLUDE_DIR})
meshmark_kernel_area(geometry DEPENDS crypto mesh)
meshmark_kernel_area(records DEPENDS geometry crypto formats mesh LIBS nlohmann_json::nlohmann_json)
meshmark_kernel_area(description)
meshmark_kernel_area(attacks DEPENDS geometry crypto formats mesh LIBS meshoptimizer::meshoptimizer)
# Every shared area, for what uses them all (the methods' kernels, the
# command).
add_library(meshmark_kernels INTERFACE)
target_link_libraries(meshmark_kernels INTERFACE ${MESHMARK_KERNEL_AREAS})
set(MESHMARK_KERNEL_AREAS ${MESHMARK_KERNEL_AREAS} PARENT_SCOPE)

# CGAL is a heavy header library: one package per translation unit
# (simplification, subdivision, remeshing, the reference geodesics), in
# libraries of their own.
find_package(CGAL REQUIRED)
add_library(meshmark_cgal STATIC cgal/cgal_mesh_ops.cpp cgal/cgal_simplify.cpp cgal/cgal_remesh.cpp)
target_include_directories(meshmark_cgal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(meshmark_cgal PUBLIC meshmark_kernel_geometry meshmark_kernel_mesh
  PRIVATE CGAL::CGAL)
set_target_properties(meshmark_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Reference geodesics (exact and heat method) for tests and benchmarks only.
option(MESHMARK_BUILD_REFERENCE_GEODESICS "Build CGAL's reference geodesics (tests, benchmarks)" ON)
if(MESHMARK_BUILD_REFERENCE_GEODESICS)
  add_library(meshmark_cgal_geodesics STATIC cgal/cgal_geodesics.cpp)
  target_include_directories(meshmark_cgal_geodesics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
  target_link_libraries(meshmark_cgal_geodesics PUBLIC meshmark_kernel_geometry meshmark_kernel_mesh
    PRIVATE CGAL::CGAL Eigen3::Eigen)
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
