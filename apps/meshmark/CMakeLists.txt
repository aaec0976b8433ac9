add_library(meshmark_cli STATIC cli_support.cpp bench.cpp paraview_xml.cpp render.cpp batch_cli.cpp)
target_include_directories(meshmark_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_cli PUBLIC meshmark_batch meshmark_evaluation meshmark_kernels meshmark_pipelines
  ${MESHMARK_VTK_MODULES} VTK::CommonCore VTK::CommonDataModel
  VTK::CommonExecutionModel VTK::FiltersCore VTK::FiltersSources VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::RenderingAnnotation VTK::RenderingFreeType CLI11::CLI11)
target_compile_definitions(meshmark_cli PUBLIC MESHMARK_VERSION="${PROJECT_VERSION}")

add_executable(meshmark main.cpp)
target_link_libraries(meshmark PRIVATE meshmark_cli)
vtk_module_autoinit(TARGETS meshmark MODULES ${MESHMARK_VTK_MODULES}
  VTK::CommonCore VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy VTK::RenderingOpenGL2
  VTK::RenderingFreeType)
set_target_properties(meshmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# render.cpp makes the render window: the OpenGL and font factories there.
vtk_module_autoinit(TARGETS meshmark_cli MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType)
