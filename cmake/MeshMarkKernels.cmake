# SPDX-License-Identifier: GPL-3.0-or-later
# The kernels, plain C++ without VTK, for the main build, the ParaView
# plugin's and the fuzz targets': the shared areas (filters/kernels), each
# method's own kernel (filters/<method>/kernel, the target
# meshmark_<method>_kernel) and the list of methods (meshmark_methods, the
# one target that links them all: `meshmark methods`, the descriptions'
# lookups).
#
# MESHMARK_METHODS: the method folders, in the order `meshmark methods`
# lists them. A new method is a new folder and one word here.
set(MESHMARK_METHODS cho geodesic normal_bins surface_private)

get_filename_component(MESHMARK_ROOT ${CMAKE_CURRENT_LIST_DIR}/.. ABSOLUTE)

# A method's kernel: every *.cpp of its folder, on the include path of what
# links it; links the shared kernels and `libs`.
function(meshmark_method_kernel folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(target meshmark_${folder}_kernel)
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
  target_link_libraries(${target} PUBLIC meshmark_kernels PRIVATE nlohmann_json::nlohmann_json ${ARGN})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

add_subdirectory(${MESHMARK_ROOT}/filters/kernels ${CMAKE_BINARY_DIR}/kernels)
set(MESHMARK_METHOD_KERNELS "")
set(MESHMARK_METHOD_INCLUDES "")
set(MESHMARK_METHOD_CALLS "")
foreach(method IN LISTS MESHMARK_METHODS)
  add_subdirectory(${MESHMARK_ROOT}/filters/${method}/kernel ${CMAKE_BINARY_DIR}/kernels/${method})
  list(APPEND MESHMARK_METHOD_KERNELS meshmark_${method}_kernel)
  string(APPEND MESHMARK_METHOD_INCLUDES "#include \"${method}_description.h\"\n")
  string(APPEND MESHMARK_METHOD_CALLS "  method_list::${method}(methods);\n")
endforeach()
configure_file(${MESHMARK_ROOT}/cmake/method_list.cpp.in ${CMAKE_BINARY_DIR}/kernels/method_list.cpp
  @ONLY)
add_library(meshmark_methods STATIC ${CMAKE_BINARY_DIR}/kernels/method_list.cpp)
target_link_libraries(meshmark_methods PUBLIC meshmark_kernels ${MESHMARK_METHOD_KERNELS})
set_target_properties(meshmark_methods PROPERTIES POSITION_INDEPENDENT_CODE ON)
