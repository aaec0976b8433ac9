# The evaluation library: calibration to an operating point, the attack
# protocol, one benchmark cell and the reports. Usable from C++ without
# the command (the bench, the ParaView plugin, batch ranks).
add_library(meshmark_evaluation STATIC
  attack_protocol.cpp
  bench_cell.cpp
  bench_config.cpp
  bench_plots.cpp
  bench_report.cpp
  calibration.cpp
  null_trials.cpp
  trial_support.cpp)
target_include_directories(meshmark_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_evaluation
  PUBLIC meshmark_pipelines meshmark_kernels nlohmann_json::nlohmann_json VTK::CommonCore
    VTK::CommonDataModel VTK::CommonExecutionModel
  PRIVATE ${MESHMARK_VTK_MODULES})
target_compile_definitions(meshmark_evaluation PRIVATE MESHMARK_VERSION="${PROJECT_VERSION}")
