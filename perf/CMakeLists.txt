# SPDX-License-Identifier: GPL-3.0-or-later
# The speed benchmarks (Google Benchmark; experiments/speed.sh runs them and
# writes experiments/results/speed/). Here the reference every method is measured
# against (reading, sanitizing and writing a mesh: speed_bench) and the
# registry's part of a copy (registry_bench); each method's own benchmark
# lives in its folder, filters/<method>/<method>_bench.cpp, and is built
# here as <method>_bench.
find_package(benchmark REQUIRED)

# meshmark_add_benchmark(NAME SOURCE LIBS...): a benchmark executable in bin/,
# with perf/bench_meshes.h, every MeshMark VTK module it links initialised.
function(meshmark_add_benchmark name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark meshmark_allocator)
  meshmark_autoinit(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()

meshmark_add_benchmark(speed_bench speed_bench.cpp MeshMark::IO MeshMark::Core VTK::CommonCore
  VTK::CommonDataModel)
meshmark_add_benchmark(registry_bench registry_bench.cpp meshmark_batch)
meshmark_add_benchmark(trace_bench trace_bench.cpp meshmark_batch meshmark_decoys MeshMark::IO ${MESHMARK_VTK_MODULES} VTK::IOXML)
foreach(method IN LISTS MESHMARK_METHODS)
  set(source ${MESHMARK_ROOT}/filters/${method}/${method}_bench.cpp)
  if(EXISTS ${source})
    meshmark_add_benchmark(${method}_bench ${source} meshmark_methods meshmark_cgal_geodesics
      ${MESHMARK_VTK_MODULES} VTK::CommonCore VTK::CommonDataModel)
  endif()
endforeach()
# Not a benchmark: grows a real registry with synthetic models for the
# tracing experiments (experiments/trace-large.sh).
add_library(meshmark_decoys STATIC decoys.cpp)
target_include_directories(meshmark_decoys PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_decoys PUBLIC meshmark_batch PRIVATE meshmark_surface_private_kernel MeshMark::IO Eigen3::Eigen VTK::CommonDataModel)
add_executable(synthetic_registry synthetic_registry.cpp)
target_link_libraries(synthetic_registry PRIVATE meshmark_decoys MeshMark::IO)
set_target_properties(synthetic_registry PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
