# SPDX-License-Identifier: GPL-3.0-or-later
# The set-up of a build of the modules as shared libraries for a host that
# loads them (the ParaView plugin, paraview/; the Python package, python/),
# included by its CMakeLists.txt right after project(): C++17, Release by
# default, the command's floating-point flags (the host computes the same
# bits), position-independent shared libraries, ccache, and the main
# source's cmake/ on the module path (MESHMARK_SOURCE_DIR).
include(GNUInstallDirs)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-ffp-contract=off)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(BUILD_SHARED_LIBS ON)
set(MESHMARK_BUILD_REFERENCE_GEODESICS OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

get_filename_component(MESHMARK_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/.. ABSOLUTE)
list(APPEND CMAKE_MODULE_PATH ${MESHMARK_SOURCE_DIR}/cmake)
