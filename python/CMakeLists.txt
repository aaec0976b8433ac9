# SPDX-License-Identifier: GPL-3.0-or-later
# `import meshmark` in Python: the same filter sources as the command (the
# modules of filters/ and the kernels), built as shared libraries against
# Debian's VTK 9.1 with the command's floating-point flags, and wrapped
# with VTK's own Python wrapping (vtkWrapPython-9.1), so that the classes
# work with Debian's python3-vtk9. Built by scripts/python.sh into
# build-python/build; `cmake --install build-python/build --prefix /usr/local`
# installs the package (lib/python3.X/dist-packages/meshmark) and its
# libraries.
# See docs/library.md.
cmake_minimum_required(VERSION 3.16)
project(MeshMarkPython VERSION 0.1.0 LANGUAGES C CXX)
include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/MeshMarkSharedBuild.cmake)

# Debian's python3 (the one python3-vtk9 is built for), whatever python3
# comes first on PATH.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python that python3-vtk9 serves")
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonSystem FiltersCore FiltersModeling
  FiltersGeneral FiltersSources IOCore IOGeometry IOLegacy IOPLY IOXML Python WrappingPythonCore)
include(MeshMarkDependencies)
include(MeshMarkKernels)
include(MeshMarkModules)

# The package's place, as Debian's Python finds it under a prefix
# (/usr/local/lib/python3.11/dist-packages), and the libraries two levels
# above it.
set(MESHMARK_PYTHON_DESTINATION
  "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../../..;$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

meshmark_scan_modules(meshmark_modules)
vtk_module_build(
  MODULES ${meshmark_modules}
  ENABLE_WRAPPING ON
  INSTALL_HEADERS OFF
  ARCHIVE_DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME_DESTINATION ${CMAKE_INSTALL_BINDIR})
vtk_module_wrap_python(
  MODULES ${meshmark_modules}
  TARGET MeshMark::Python
  WRAPPED_MODULES meshmark_wrapped
  BUILD_STATIC OFF
  INSTALL_HEADERS OFF
  PYTHON_PACKAGE meshmark
  MODULE_DESTINATION ${MESHMARK_PYTHON_DESTINATION}
  LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The package: meshmark/__init__.py gathers every wrapped module's classes
# (meshmark.vtkGeodesicEmbed, ...).
set(MESHMARK_PYTHON_MODULES "")
foreach(m IN LISTS meshmark_wrapped)
  get_target_property(library ${m} LIBRARY_OUTPUT_NAME)
  if(NOT library)
    string(REPLACE "MeshMark::" "MeshMark" library ${m})
  endif()
  string(APPEND MESHMARK_PYTHON_MODULES "    \"${library}\",\n")
endforeach()
configure_file(meshmark/__init__.py.in
  ${CMAKE_BINARY_DIR}/${MESHMARK_PYTHON_DESTINATION}/meshmark/__init__.py @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/${MESHMARK_PYTHON_DESTINATION}/meshmark/__init__.py
  DESTINATION ${MESHMARK_PYTHON_DESTINATION}/meshmark)
install(FILES ${MESHMARK_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/licenses/meshmark)
