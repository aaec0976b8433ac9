# The pipeline builder and the shipped pipelines (compiled in from *.json).
file(GLOB pipeline_jsons CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.json)
set(MESHMARK_PIPELINE_ENTRIES "")
foreach(json ${pipeline_jsons})
  get_filename_component(stem ${json} NAME_WE)
  file(READ ${json} text)
  string(APPEND MESHMARK_PIPELINE_ENTRIES "    { \"${stem}\", R\"MMJSON(${text})MMJSON\" },\n")
endforeach()
configure_file(shipped_pipelines.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shipped_pipelines.cpp @ONLY)

# The folders of filters that describe stages, each in its
# filters/<folder>/<folder>_stages.cpp; the registry takes them in this order
# (and so do `meshmark stages` and the ParaView plugin's menus).
set(MESHMARK_STAGE_FOLDERS io core ${MESHMARK_METHODS} attacks metrics)
set(stage_folder_sources "")
set(MESHMARK_STAGE_FOLDER_DECLARATIONS "")
set(MESHMARK_STAGE_FOLDER_ENTRIES "")
foreach(folder IN LISTS MESHMARK_STAGE_FOLDERS)
  list(APPEND stage_folder_sources ${MESHMARK_ROOT}/filters/${folder}/${folder}_stages.cpp)
  string(APPEND MESHMARK_STAGE_FOLDER_DECLARATIONS "void ${folder}(StageFolder& folder);\n")
  string(APPEND MESHMARK_STAGE_FOLDER_ENTRIES "    &stage_folders::${folder},\n")
endforeach()
configure_file(stage_folders.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/stage_folders.cpp @ONLY)

add_library(meshmark_pipelines STATIC
  pipeline.cpp
  stages.cpp
  ${stage_folder_sources}
  ${CMAKE_CURRENT_BINARY_DIR}/stage_folders.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shipped_pipelines.cpp)
target_include_directories(meshmark_pipelines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_pipelines
  PUBLIC nlohmann_json::nlohmann_json
  PUBLIC VTK::CommonCore
  PUBLIC meshmark_methods
  PRIVATE ${MESHMARK_VTK_MODULES}
  VTK::CommonExecutionModel)
