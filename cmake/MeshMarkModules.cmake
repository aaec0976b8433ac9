# SPDX-License-Identifier: GPL-3.0-or-later
# A VTK module's classes: every vtk*.h beside its CMakeLists.
function(meshmark_module_classes out)
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/vtk*.h)
  string(REPLACE ".h" "" classes "${headers}")
  set(${out} ${classes} PARENT_SCOPE)
endfunction()

# Every filters/*/vtk.module, and the modules by name: the one list the
# pipelines, the evaluation library, the command and the ParaView plugin
# link. The shared stages' modules, then each method's (its folder's
# vtk.module, in the order of MESHMARK_METHODS: cmake/MeshMarkKernels.cmake).
file(GLOB MESHMARK_MODULE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/../filters/*/vtk.module)
set(MESHMARK_VTK_MODULES MeshMark::IO MeshMark::Core MeshMark::Attacks MeshMark::Metrics)
foreach(method IN LISTS MESHMARK_METHODS)
  file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/../filters/${method}/vtk.module module_lines)
  list(FIND module_lines "NAME" at)
  math(EXPR at "${at} + 1")
  list(GET module_lines ${at} module_name)
  string(STRIP "${module_name}" module_name)
  list(APPEND MESHMARK_VTK_MODULES ${module_name})
endforeach()

# meshmark_scan_modules(OUT): scans every MeshMark module for a build of them
# (vtk_module_build), the modules it provides in OUT.
macro(meshmark_scan_modules out)
  vtk_module_scan(
    MODULE_FILES ${MESHMARK_MODULE_FILES}
    REQUEST_MODULES ${MESHMARK_VTK_MODULES}
    PROVIDES_MODULES ${out}
    ENABLE_TESTS OFF)
endmacro()

# meshmark_autoinit(TARGET LIBS...): the MeshMark modules among LIBS, with the
# VTK readers and writers they use, initialised in TARGET (an executable
# linking them: tests, benchmarks).
function(meshmark_autoinit target)
  set(modules "")
  foreach(lib IN LISTS ARGN)
    if(lib MATCHES "^MeshMark::")
      list(APPEND modules ${lib})
    endif()
  endforeach()
  if(modules)
    vtk_module_autoinit(TARGETS ${target} MODULES ${modules} VTK::IOXML VTK::IOPLY VTK::IOGeometry
      VTK::IOLegacy)
  endif()
endfunction()
