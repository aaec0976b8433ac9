# SPDX-License-Identifier: GPL-3.0-or-later
# The ParaView 5.11 plugin: the same filter sources as the command (the
# modules of filters/ and the kernels), built against ParaView's VTK as
# shared libraries, with the server-manager XML that the command generates
# from the stage descriptions. Built by scripts/paraview.sh (see docs/paraview.md).
cmake_minimum_required(VERSION 3.16)
project(MeshMarkParaView VERSION 0.1.0 LANGUAGES C CXX)
include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/MeshMarkSharedBuild.cmake)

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
