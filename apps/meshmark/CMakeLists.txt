# The subcommands, one file each (cmd_<name>.cpp: its options and its run).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# The pictures' colour maps, defined once (mark_views.py reads the same file).
set(colour_maps_json ${CMAKE_SOURCE_DIR}/paraview/views/colour_maps.json)
file(READ ${colour_maps_json} MESHMARK_COLOUR_MAPS)
configure_file(colour_maps.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/colour_maps.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${colour_maps_json})
add_library(meshmark_cli STATIC cli_support.cpp command.cpp ${command_sources} bench.cpp paraview_xml.cpp
  render.cpp batch_mpi.cpp ${CMAKE_CURRENT_BINARY_DIR}/colour_maps.cpp)
target_include_directories(meshmark_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_cli PUBLIC meshmark_batch meshmark_evaluation meshmark_kernels meshmark_pipelines
  ${MESHMARK_VTK_MODULES} VTK::CommonCore VTK::CommonDataModel
  VTK::CommonExecutionModel VTK::FiltersCore VTK::FiltersSources VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::RenderingAnnotation VTK::RenderingFreeType CLI11::CLI11)
target_compile_definitions(meshmark_cli PUBLIC MESHMARK_VERSION="${PROJECT_VERSION}")
# Open MPI for batch jobs across machines (mpirun -np K meshmark batch);
# optional: without it meshmark still runs batch jobs on one machine.
option(MESHMARK_WITH_MPI "Build the batch's MPI ranks (needs libopenmpi-dev)" ON)
if(MESHMARK_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set_source_files_properties(batch_mpi.cpp PROPERTIES COMPILE_DEFINITIONS MESHMARK_WITH_MPI)
    target_link_libraries(meshmark_cli PRIVATE MPI::MPI_C)
  else()
    message(STATUS "MPI not found: meshmark batch runs on one machine only")
  endif()
endif()

add_executable(meshmark main.cpp)
target_link_libraries(meshmark PRIVATE meshmark_cli meshmark_allocator)
vtk_module_autoinit(TARGETS meshmark MODULES ${MESHMARK_VTK_MODULES}
  VTK::CommonCore VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy VTK::RenderingOpenGL2
  VTK::RenderingFreeType)
set_target_properties(meshmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS meshmark RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# render.cpp makes the render window: the OpenGL and font factories there.
vtk_module_autoinit(TARGETS meshmark_cli MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType)
