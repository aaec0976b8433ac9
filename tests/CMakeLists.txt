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

# A GoogleTest executable: meshmark_add_gtest(NAME SOURCES... LIBS ... [MESHES]):
# linked with gtest_main and LIBS, every VTK module it links initialised,
# each test discovered; MESHES: the tests read the fetched meshes
# (MESHMARK_DATA, MESHMARK_SOURCE_DATA, after fetch_data).
function(meshmark_add_gtest name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "MESHES" "" "SOURCES;LIBS")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main)
  set(modules "")
  foreach(lib IN LISTS arg_LIBS)
    if(lib MATCHES "^MeshMark::")
      list(APPEND modules ${lib})
    endif()
  endforeach()
  if(modules)
    vtk_module_autoinit(TARGETS ${name} MODULES ${modules} VTK::IOXML VTK::IOPLY VTK::IOGeometry
      VTK::IOLegacy)
  endif()
  target_compile_definitions(${name} PRIVATE MESHMARK_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  if(arg_MESHES)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

find_package(SQLite3 REQUIRED)
set(vtk_data VTK::CommonCore VTK::CommonDataModel)
# The kernels without VTK; the registry, the name rule, the file policies.
meshmark_add_gtest(test_kernels SOURCES test_kernels.cpp
  LIBS meshmark_test_meshes meshmark_methods ZLIB::ZLIB)
meshmark_add_gtest(test_registry SOURCES test_registry.cpp
  LIBS meshmark_batch meshmark_methods SQLite::SQLite3)
# MeshMark's own file parsers against VTK's readers (the reference here only).
meshmark_add_gtest(test_readers SOURCES test_readers.cpp MESHES
  LIBS meshmark_test_support MeshMark::IO MeshMark::Core ${vtk_data} VTK::IOPLY VTK::IOLegacy
    VTK::IOGeometry VTK::IOXML)
# The filters, one method family or stage group each.
meshmark_add_gtest(test_cho SOURCES test_cho.cpp MESHES
  LIBS meshmark_test_support MeshMark::IO MeshMark::Core MeshMark::Cho MeshMark::Attacks ${vtk_data})
meshmark_add_gtest(test_attacks_metrics SOURCES test_attacks_metrics.cpp MESHES
  LIBS meshmark_test_support meshmark_cgal MeshMark::IO MeshMark::Core MeshMark::Attacks
    MeshMark::Metrics ${vtk_data})
meshmark_add_gtest(test_geodesic SOURCES test_geodesic.cpp MESHES
  LIBS meshmark_test_attack_helper meshmark_cgal_geodesics meshmark_cli MeshMark::IO MeshMark::Core
    MeshMark::Attacks MeshMark::Geodesic MeshMark::Metrics ${vtk_data} VTK::FiltersCore
    VTK::FiltersModeling)
meshmark_add_gtest(test_normal_bins_stages SOURCES test_normal_bins_stages.cpp MESHES
  LIBS meshmark_test_support MeshMark::IO MeshMark::Core MeshMark::NormalBins ${vtk_data})
meshmark_add_gtest(test_normal_bins_method SOURCES test_normal_bins_method.cpp MESHES
  LIBS meshmark_test_attack_helper nlohmann_json::nlohmann_json meshmark_cli MeshMark::IO
    MeshMark::Core MeshMark::Attacks MeshMark::NormalBins MeshMark::Metrics ${vtk_data})
# The pipelines and the descriptions every front end reads.
meshmark_add_gtest(test_pipeline SOURCES test_pipeline.cpp
  LIBS meshmark_pipelines ${MESHMARK_VTK_MODULES} ${vtk_data} VTK::CommonExecutionModel)
meshmark_add_gtest(test_descriptions SOURCES test_descriptions.cpp MESHES
  LIBS meshmark_test_support meshmark_pipelines MeshMark::IO MeshMark::Core MeshMark::Attacks
    MeshMark::Metrics MeshMark::Geodesic MeshMark::NormalBins ${vtk_data} VTK::CommonExecutionModel)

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
