# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(MeshMark VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Release builds must not change floating-point results between runs:
# no -ffast-math, and FMA contraction off so results do not depend on it.
add_compile_options(-ffp-contract=off)

# ccache unless a launcher is given (-DCMAKE_CXX_COMPILER_LAUNCHER=...).
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# The whole project under AddressSanitizer and UBSan (scripts/asan.sh);
# with clang it also builds the pipeline fuzz target (fuzz/fuzz_pipeline.cpp).
option(MESHMARK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MESHMARK_SANITIZE)
  set(MESHMARK_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_compile_options(${MESHMARK_SANITIZER_FLAGS})
  add_link_options(${MESHMARK_SANITIZER_FLAGS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

option(MESHMARK_BUILD_TESTS "Build the tests" ON)
option(MESHMARK_BUILD_BENCHMARKS "Build the speed benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# The kernels' libraries (the ParaView plugin's build includes the same).
include(MeshMarkDependencies)
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# Every VTK module the project uses, listed here: a missing one is a
# configure error rather than a silently dropped stage.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore
  CommonDataModel
  CommonExecutionModel
  CommonSystem
  FiltersCore
  FiltersModeling
  IOGeometry
  IOLegacy
  IOPLY
  IOXML
  IOImage
  FiltersSources
  RenderingCore
  RenderingOpenGL2
  RenderingAnnotation
  RenderingFreeType
)

# The kernels: the shared areas, each method's, the list of methods.
include(MeshMarkKernels)

# The VTK modules as static (default) or shared libraries; the ParaView
# plugin's own build makes them shared. An installed shared build finds its
# libraries next to the command.
option(BUILD_SHARED_LIBS "Build MeshMark's VTK modules as shared libraries" OFF)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(MESHMARK_CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/MeshMark)

include(MeshMarkModules)
meshmark_scan_modules(meshmark_modules)
vtk_module_build(
  MODULES ${meshmark_modules}
  INSTALL_EXPORT MeshMark
  ARCHIVE_DESTINATION ${CMAKE_INSTALL_LIBDIR}
  HEADERS_DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/meshmark
  LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME_DESTINATION ${CMAKE_INSTALL_BINDIR}
  CMAKE_DESTINATION ${MESHMARK_CMAKE_DESTINATION}
  LICENSE_DESTINATION ${CMAKE_INSTALL_DATADIR}/licenses/meshmark)

# The installed package: find_package(MeshMark) gives MeshMark::IO, Core,
# Attacks, Metrics and every method's module (Cho, Geodesic, NormalBins,
# SurfacePrivate; cmake/MeshMarkConfig.cmake.in).
# The kernels are exported too, without their headers (no installed header
# speaks their types): a static module needs them at link time.
install(TARGETS meshmark_kernels ${MESHMARK_KERNEL_AREAS} meshmark_cgal ${MESHMARK_METHOD_KERNELS}
  meshmark_methods
  EXPORT MeshMarkKernels
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT MeshMarkKernels NAMESPACE MeshMark:: FILE MeshMarkKernels-targets.cmake
  DESTINATION ${MESHMARK_CMAKE_DESTINATION})
export(EXPORT MeshMarkKernels NAMESPACE MeshMark::
  FILE ${CMAKE_BINARY_DIR}/${MESHMARK_CMAKE_DESTINATION}/MeshMarkKernels-targets.cmake)
include(CMakePackageConfigHelpers)
configure_file(cmake/MeshMarkConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/MeshMarkConfig.cmake @ONLY)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/MeshMarkConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/MeshMarkConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/MeshMarkConfigVersion.cmake
  DESTINATION ${MESHMARK_CMAKE_DESTINATION})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/licenses/meshmark)

add_subdirectory(pipelines)
add_subdirectory(evaluation)
add_subdirectory(batch)
add_subdirectory(apps)

if(MESHMARK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MESHMARK_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()
if(MESHMARK_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # The pipeline description, fuzzed through the same builder the command uses.
  add_executable(fuzz_pipeline fuzz/fuzz_pipeline.cpp)
  target_link_libraries(fuzz_pipeline PRIVATE meshmark_pipelines)
  target_link_options(fuzz_pipeline PRIVATE -fsanitize=fuzzer)
  vtk_module_autoinit(TARGETS fuzz_pipeline MODULES ${MESHMARK_VTK_MODULES})
endif()
