# SPDX-License-Identifier: GPL-3.0-or-later
# The ParaView 5.11 plugin: the same filter sources as the command (the
# modules of filters/ and the kernels), built against ParaView's VTK as
# shared libraries, with the server-manager XML that the command generates
# from the stage descriptions. Built by scripts/paraview.sh (see docs/paraview.md).
cmake_minimum_required(VERSION 3.16)
project(MeshMarkParaView VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The command's floating-point flags: the plugin computes the same bits.
add_compile_options(-ffp-contract=off)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# A plugin loads shared module libraries.
set(BUILD_SHARED_LIBS ON)
set(MESHMARK_BUILD_REFERENCE_GEODESICS OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

get_filename_component(MESHMARK_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
list(APPEND CMAKE_MODULE_PATH ${MESHMARK_SOURCE_DIR}/cmake)

find_package(MPI COMPONENTS C)
find_package(ParaView REQUIRED COMPONENTS RemotingServerManager)
include(MeshMarkDependencies)
include(MeshMarkKernels)
include(MeshMarkModules)

# The XML, from the command of the main build.
set(MESHMARK_COMMAND "${MESHMARK_SOURCE_DIR}/build/bin/meshmark" CACHE FILEPATH
  "the meshmark command that writes the plugin's server-manager XML")
if(NOT EXISTS "${MESHMARK_COMMAND}")
  message(FATAL_ERROR "build the command first (scripts/setup.sh): ${MESHMARK_COMMAND} is missing")
endif()
set(MESHMARK_PLUGIN_XML ${CMAKE_CURRENT_BINARY_DIR}/MeshMark.xml)
execute_process(COMMAND ${MESHMARK_COMMAND} stages --paraview-xml
  OUTPUT_FILE ${MESHMARK_PLUGIN_XML} RESULT_VARIABLE xml_result)
if(NOT xml_result EQUAL 0)
  message(FATAL_ERROR "${MESHMARK_COMMAND} stages --paraview-xml failed")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MESHMARK_COMMAND})

paraview_plugin_scan(
  PLUGIN_FILES ${CMAKE_CURRENT_SOURCE_DIR}/plugin/paraview.plugin
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${plugins}
  RUNTIME_DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY_SUBDIRECTORY meshmark-paraview)
