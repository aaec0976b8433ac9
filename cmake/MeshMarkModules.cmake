# SPDX-License-Identifier: GPL-3.0-or-later
# A VTK module's classes: every vtk*.h beside its CMakeLists.
function(meshmark_module_classes out)
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/vtk*.h)
  string(REPLACE ".h" "" classes "${headers}")
  set(${out} ${classes} PARENT_SCOPE)
endfunction()

# Every filters/*/vtk.module, and the modules by name: the one list the
# pipelines, the evaluation library and the command link.
file(GLOB MESHMARK_MODULE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/../filters/*/vtk.module)
set(MESHMARK_VTK_MODULES MeshMark::IO MeshMark::Core MeshMark::Attacks MeshMark::Metrics
  MeshMark::Geodesic MeshMark::NormalBins)
