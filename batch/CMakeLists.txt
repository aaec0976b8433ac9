# The catalogue library: the licensee registry (SQLite), batch jobs in
# worker processes, tracing suspects. Usable from C++ without the command.
find_package(SQLite3 REQUIRED)
add_library(meshmark_batch STATIC batch.cpp batch_job.cpp batch_workers.cpp embed_job.cpp trace_job.cpp
  licensee_names.cpp registry.cpp registry_store.cpp registry_upgrade.cpp trace.cpp trace_index.cpp trace_trials.cpp worker_pool.cpp)
target_include_directories(meshmark_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_batch
  PUBLIC meshmark_evaluation meshmark_pipelines meshmark_kernels nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 PkgConfig::UTF8PROC Eigen3::Eigen ${MESHMARK_VTK_MODULES} VTK::CommonCore
    VTK::CommonDataModel VTK::CommonExecutionModel)
