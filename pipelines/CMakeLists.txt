# The pipeline builder and the shipped pipelines (compiled in from *.json).
file(GLOB pipeline_jsons CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.json)
set(MESHMARK_PIPELINE_ENTRIES "")
foreach(json ${pipeline_jsons})
  get_filename_component(stem ${json} NAME_WE)
  file(READ ${json} text)
  string(APPEND MESHMARK_PIPELINE_ENTRIES "    { \"${stem}\", R\"MMJSON(${text})MMJSON\" },\n")
endforeach()
configure_file(shipped_pipelines.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shipped_pipelines.cpp @ONLY)

add_library(meshmark_pipelines STATIC
  pipeline.cpp
  stages.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shipped_pipelines.cpp)
target_include_directories(meshmark_pipelines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_pipelines
  PUBLIC nlohmann_json::nlohmann_json
  PUBLIC VTK::CommonCore
  PUBLIC meshmark_kernels
  PRIVATE ${MESHMARK_VTK_MODULES}
  VTK::CommonExecutionModel)
