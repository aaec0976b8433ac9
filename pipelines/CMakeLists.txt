# The pipeline builder and the shipped pipelines (compiled in from *.json).
file(GLOB pipeline_jsons CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.json)
set(MESHMARK_PIPELINE_ENTRIES "")
foreach(json ${pipeline_jsons})
  get_filename_component(stem ${json} NAME_WE)
  file(READ ${json} text)
  string(APPEND MESHMARK_PIPELINE_ENTRIES "    { \"${stem}\", R\"MMJSON(${text})MMJSON\" },\n")
endforeach()
configure_file(shipped_pipelines.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shipped_pipelines.cpp @ONLY)

# Each method folder's stage bindings (filters/<method>/<method>_stages.cpp).
set(method_stage_sources "")
set(MESHMARK_METHOD_STAGE_DECLARATIONS "")
set(MESHMARK_METHOD_STAGE_CALLS "")
foreach(method IN LISTS MESHMARK_METHODS)
  list(APPEND method_stage_sources ${MESHMARK_ROOT}/filters/${method}/${method}_stages.cpp)
  string(APPEND MESHMARK_METHOD_STAGE_DECLARATIONS "void ${method}(MethodClasses& classes);\n")
  string(APPEND MESHMARK_METHOD_STAGE_CALLS "  method_stages::${method}(classes);\n")
endforeach()
configure_file(method_stages.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/method_stages.cpp @ONLY)

add_library(meshmark_pipelines STATIC
  pipeline.cpp
  stages.cpp
  ${method_stage_sources}
  ${CMAKE_CURRENT_BINARY_DIR}/method_stages.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shipped_pipelines.cpp)
target_include_directories(meshmark_pipelines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_pipelines
  PUBLIC nlohmann_json::nlohmann_json
  PUBLIC VTK::CommonCore
  PUBLIC meshmark_methods
  PRIVATE ${MESHMARK_VTK_MODULES}
  VTK::CommonExecutionModel)
