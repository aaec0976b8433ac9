find_package(GTest REQUIRED)
include(GoogleTest)

# Real meshes come from the project's own fetch script, once per test run.
set(MESHMARK_DATA_DIR ${CMAKE_SOURCE_DIR}/data/cache/meshes)
add_test(NAME fetch_data COMMAND ${CMAKE_SOURCE_DIR}/data/fetch.sh)
set_tests_properties(fetch_data PROPERTIES FIXTURES_SETUP meshes TIMEOUT 600)
set(test_env
  MESHMARK_DATA=${MESHMARK_DATA_DIR}
  MESHMARK_SOURCE_DATA=${CMAKE_SOURCE_DIR}/data
  MESHMARK=$<TARGET_FILE:meshmark>)

# The tests' shared helpers, each compiled once.
add_library(meshmark_test_meshes STATIC test_meshes.cpp)
target_include_directories(meshmark_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_test_meshes PUBLIC meshmark_methods)
add_library(meshmark_test_support STATIC test_support.cpp)
target_include_directories(meshmark_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(meshmark_test_support PUBLIC meshmark_test_meshes meshmark_methods MeshMark::IO MeshMark::Core
  MeshMark::Cho
  VTK::CommonCore VTK::CommonDataModel GTest::gtest)
add_library(meshmark_test_attack_helper STATIC test_attack_helper.cpp)
target_link_libraries(meshmark_test_attack_helper PUBLIC meshmark_test_support meshmark_evaluation
  meshmark_pipelines VTK::CommonExecutionModel)

add_executable(test_kernels test_kernels.cpp)
target_link_libraries(test_kernels PRIVATE meshmark_test_meshes meshmark_methods ZLIB::ZLIB GTest::gtest_main)
gtest_discover_tests(test_kernels DISCOVERY_TIMEOUT 60)

# The registry as evidence, the name rule, the file policies.
find_package(SQLite3 REQUIRED)
add_executable(test_registry test_registry.cpp)
target_link_libraries(test_registry PRIVATE meshmark_batch meshmark_methods SQLite::SQLite3
  GTest::gtest_main)
gtest_discover_tests(test_registry DISCOVERY_TIMEOUT 60)

# MeshMark's own file parsers against VTK's readers (the reference here only).
add_executable(test_readers test_readers.cpp)
target_link_libraries(test_readers PRIVATE meshmark_test_support meshmark_methods MeshMark::IO MeshMark::Core
  VTK::CommonCore VTK::CommonDataModel VTK::IOPLY VTK::IOLegacy VTK::IOGeometry VTK::IOXML GTest::gtest_main)
vtk_module_autoinit(TARGETS test_readers MODULES MeshMark::IO MeshMark::Core
  VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
gtest_discover_tests(test_readers DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")

add_executable(test_filters test_cho.cpp)
target_link_libraries(test_filters PRIVATE meshmark_test_support meshmark_methods MeshMark::IO MeshMark::Core MeshMark::Cho
  MeshMark::Attacks VTK::CommonCore VTK::CommonDataModel GTest::gtest_main)
vtk_module_autoinit(TARGETS test_filters MODULES MeshMark::IO MeshMark::Core MeshMark::Attacks
  VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
gtest_discover_tests(test_filters DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")

add_executable(test_attacks_metrics test_attacks_metrics.cpp)
target_link_libraries(test_attacks_metrics PRIVATE meshmark_test_support meshmark_methods meshmark_cgal MeshMark::IO
  MeshMark::Core MeshMark::Attacks MeshMark::Metrics VTK::CommonCore VTK::CommonDataModel
  GTest::gtest_main)
vtk_module_autoinit(TARGETS test_attacks_metrics MODULES MeshMark::IO MeshMark::Core
  MeshMark::Attacks MeshMark::Metrics VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
gtest_discover_tests(test_attacks_metrics DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")

# The kernel areas' declared dependencies, against their includes: no
# undeclared dependency, no cycle, no include without its area.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layout.kernel_includes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-includes.py ${CMAKE_SOURCE_DIR})

# The command as a user runs it: one CTest test per case of cli_tests.sh.
execute_process(COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.sh --list
  OUTPUT_VARIABLE cli_cases OUTPUT_STRIP_TRAILING_WHITESPACE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.sh)
string(REPLACE "\n" ";" cli_cases "${cli_cases}")
foreach(c ${cli_cases})
  add_test(NAME cli.${c} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.sh ${c})
  set_tests_properties(cli.${c} PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}"
    TIMEOUT 300)
endforeach()

add_executable(test_geodesic test_geodesic.cpp)
target_link_libraries(test_geodesic PRIVATE meshmark_test_attack_helper meshmark_methods meshmark_cgal_geodesics meshmark_cli
  MeshMark::IO MeshMark::Core MeshMark::Attacks MeshMark::Geodesic MeshMark::Metrics
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersModeling GTest::gtest_main)
vtk_module_autoinit(TARGETS test_geodesic MODULES MeshMark::IO MeshMark::Core MeshMark::Attacks
  MeshMark::Geodesic MeshMark::Metrics
  VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
gtest_discover_tests(test_geodesic DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")

add_executable(test_normal_bins_stages test_normal_bins_stages.cpp)
target_link_libraries(test_normal_bins_stages PRIVATE meshmark_test_support meshmark_methods MeshMark::IO MeshMark::Core
  MeshMark::NormalBins VTK::CommonCore VTK::CommonDataModel GTest::gtest_main)
vtk_module_autoinit(TARGETS test_normal_bins_stages MODULES MeshMark::IO MeshMark::Core MeshMark::NormalBins
  VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
gtest_discover_tests(test_normal_bins_stages DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")

add_executable(test_normal_bins_method test_normal_bins_method.cpp)
target_link_libraries(test_normal_bins_method PRIVATE meshmark_test_attack_helper nlohmann_json::nlohmann_json meshmark_methods meshmark_cli
  MeshMark::IO MeshMark::Core MeshMark::Attacks MeshMark::NormalBins MeshMark::Metrics
  VTK::CommonCore VTK::CommonDataModel GTest::gtest_main)
vtk_module_autoinit(TARGETS test_normal_bins_method MODULES MeshMark::IO MeshMark::Core MeshMark::Attacks
  MeshMark::NormalBins MeshMark::Metrics VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
gtest_discover_tests(test_normal_bins_method DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")

add_executable(test_pipeline test_pipeline.cpp)
target_link_libraries(test_pipeline PRIVATE meshmark_pipelines ${MESHMARK_VTK_MODULES} VTK::CommonCore
  VTK::CommonDataModel VTK::CommonExecutionModel GTest::gtest_main)
vtk_module_autoinit(TARGETS test_pipeline MODULES ${MESHMARK_VTK_MODULES} VTK::IOXML VTK::IOPLY
  VTK::IOGeometry VTK::IOLegacy)
target_compile_definitions(test_pipeline PRIVATE MESHMARK_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60)

add_executable(test_descriptions test_descriptions.cpp)
target_link_libraries(test_descriptions PRIVATE meshmark_test_support meshmark_methods meshmark_pipelines MeshMark::IO
  MeshMark::Core MeshMark::Attacks MeshMark::Metrics MeshMark::Geodesic MeshMark::NormalBins
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel GTest::gtest_main)
vtk_module_autoinit(TARGETS test_descriptions MODULES MeshMark::IO MeshMark::Core MeshMark::Attacks
  MeshMark::Metrics MeshMark::Geodesic MeshMark::NormalBins
  VTK::IOXML VTK::IOPLY VTK::IOGeometry VTK::IOLegacy)
gtest_discover_tests(test_descriptions DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")

# The ParaView plugin under pvpython (scripts/paraview.sh builds it; the
# set-up in the README does): proxies against the stage descriptions, every
# method's embedding against the command's, keys in no state or trace.
add_test(NAME paraview.plugin
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/pvpython.sh ${CMAKE_SOURCE_DIR}/tests/paraview/test_plugin.py
    $<TARGET_FILE:meshmark> ${MESHMARK_DATA_DIR}/camel.off ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(paraview.plugin PROPERTIES FIXTURES_REQUIRED meshes TIMEOUT 600
  PASS_REGULAR_EXPRESSION "PASS: paraview plugin" FAIL_REGULAR_EXPRESSION "FAIL:"
  RESOURCE_LOCK xvfb)

# The same views built inside ParaView (pvbatch under xvfb-run): pictures written.
add_test(NAME paraview.views
  COMMAND bash -c "set -e; w=$(mktemp -d); trap 'rm -rf $w' EXIT; printf k >$w/k; \
$<TARGET_FILE:meshmark> embed -q --method geodesic-var --key-file $w/k --payload 0123456789abcdef \
-i ${MESHMARK_DATA_DIR}/elephant.off -o $w/m.vtp --inspect $w/i.vtp >/dev/null; \
for t in 1 2 3; do xvfb-run -a -n $((200 + RANDOM % 5000)) -s '-screen 0 1280x1024x24' \
bash ${CMAKE_SOURCE_DIR}/scripts/pvbatch.sh ${CMAKE_SOURCE_DIR}/paraview/views/mark_views.py \
${MESHMARK_DATA_DIR}/elephant.off $w/m.vtp $w/i.vtp $w && break; echo retry: the virtual X server; sleep 1; done; \
test $(stat -c %s $w/pv-displacement.png) -gt 20000; test $(stat -c %s $w/pv-regions.png) -gt 20000; echo PASS")
set_tests_properties(paraview.views PROPERTIES FIXTURES_REQUIRED meshes TIMEOUT 300
  PASS_REGULAR_EXPRESSION "PASS" RESOURCE_LOCK xvfb)
# Virtual X servers started at once may race for a display: one at a time.
set_tests_properties(cli.render PROPERTIES RESOURCE_LOCK xvfb)

# The installable package, used by a project of its own (find_package).
add_test(NAME install.consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${CMAKE_BINARY_DIR}
    ${MESHMARK_DATA_DIR}/bunny00.off)
set_tests_properties(install.consumer PROPERTIES FIXTURES_REQUIRED meshes TIMEOUT 600
  PASS_REGULAR_EXPRESSION "PASS: find_package")
