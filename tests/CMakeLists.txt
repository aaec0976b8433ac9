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

# The tests mirror the source tree (tests/filters/geodesic/... tests
# filters/geodesic/...): one GoogleTest executable per source folder, made of
# that folder's test_*.cpp. The helpers they share live in tests/support.
add_library(meshmark_test_meshes STATIC support/test_meshes.cpp)
target_include_directories(meshmark_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(meshmark_test_meshes PUBLIC meshmark_methods)
add_library(meshmark_test_support STATIC support/test_support.cpp)
target_link_libraries(meshmark_test_support PUBLIC meshmark_test_meshes meshmark_methods MeshMark::IO MeshMark::Core
  MeshMark::Cho
  VTK::CommonCore VTK::CommonDataModel GTest::gtest)
add_library(meshmark_test_attack_helper STATIC support/test_attack_helper.cpp)
target_link_libraries(meshmark_test_attack_helper PUBLIC meshmark_test_support meshmark_evaluation
  meshmark_pipelines VTK::CommonExecutionModel)

# A GoogleTest executable: meshmark_add_gtest(NAME FOLDERS... LIBS ... [MESHES]):
# the test_*.cpp of each folder (under tests/), linked with gtest_main and
# LIBS, every VTK module it links initialised, each test discovered;
# MESHES: the tests read the fetched meshes (MESHMARK_DATA,
# MESHMARK_SOURCE_DATA, after fetch_data).
function(meshmark_add_gtest name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "MESHES" "" "FOLDERS;LIBS")
  set(sources "")
  foreach(folder IN LISTS arg_FOLDERS)
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
    if(NOT found)
      message(FATAL_ERROR "tests/${folder}: no test_*.cpp")
    endif()
    list(APPEND sources ${found})
  endforeach()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main)
  meshmark_autoinit(${name} ${arg_LIBS})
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
# The plain-C++ kernels without VTK: the shared areas and each method's.
set(kernel_folders "")
foreach(area mesh geometry formats crypto attacks)
  list(APPEND kernel_folders filters/kernels/${area})
endforeach()
foreach(method IN LISTS MESHMARK_METHODS)
  list(APPEND kernel_folders filters/${method}/kernel)
endforeach()
meshmark_add_gtest(test_kernels FOLDERS ${kernel_folders}
  LIBS meshmark_test_meshes meshmark_methods ZLIB::ZLIB)
# MeshMark's own file parsers against VTK's readers (the reference here only).
meshmark_add_gtest(test_io FOLDERS filters/io MESHES
  LIBS meshmark_test_support MeshMark::IO MeshMark::Core ${vtk_data} VTK::IOPLY VTK::IOLegacy
    VTK::IOGeometry VTK::IOXML)
# The filters, one folder each.
meshmark_add_gtest(test_cho FOLDERS filters/cho MESHES
  LIBS meshmark_test_support MeshMark::IO MeshMark::Core MeshMark::Cho MeshMark::Attacks ${vtk_data})
set(attack_metric_libs meshmark_test_support meshmark_cgal MeshMark::IO MeshMark::Core
  MeshMark::Attacks MeshMark::Metrics ${vtk_data})
meshmark_add_gtest(test_attacks FOLDERS filters/attacks MESHES LIBS ${attack_metric_libs})
meshmark_add_gtest(test_metrics FOLDERS filters/metrics MESHES LIBS ${attack_metric_libs})
set(method_test_libs meshmark_test_attack_helper meshmark_cgal_geodesics meshmark_cli
  nlohmann_json::nlohmann_json MeshMark::IO MeshMark::Core MeshMark::Attacks MeshMark::Geodesic
  MeshMark::NormalBins MeshMark::Metrics ${vtk_data} VTK::FiltersCore VTK::FiltersModeling)
meshmark_add_gtest(test_geodesic FOLDERS filters/geodesic MESHES LIBS ${method_test_libs})
meshmark_add_gtest(test_normal_bins FOLDERS filters/normal_bins MESHES LIBS ${method_test_libs})
# The pipelines and the descriptions every front end reads.
meshmark_add_gtest(test_pipelines FOLDERS pipelines MESHES
  LIBS meshmark_test_support meshmark_pipelines ${MESHMARK_VTK_MODULES} MeshMark::IO MeshMark::Core
    MeshMark::Attacks MeshMark::Metrics MeshMark::Geodesic MeshMark::NormalBins ${vtk_data}
    VTK::CommonExecutionModel)
# Calibration; the registry and tracing.
meshmark_add_gtest(test_evaluation FOLDERS evaluation MESHES LIBS ${method_test_libs})
meshmark_add_gtest(test_batch FOLDERS batch MESHES
  LIBS meshmark_batch SQLite::SQLite3 ${method_test_libs})

# The kernel areas' declared dependencies, against their includes: no
# undeclared dependency, no cycle, no include without its area.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layout.kernel_includes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-includes.py ${CMAKE_SOURCE_DIR})

# The command as a user runs it: one CTest test per case of tests/cli/
# (cli/cli.sh --list: "FILE CASE" per line; FILE, the command or concern,
# becomes the test's label: ctest -L batch).
execute_process(COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli.sh --list
  OUTPUT_VARIABLE cli_cases OUTPUT_STRIP_TRAILING_WHITESPACE)
file(GLOB cli_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${cli_files})
string(REPLACE "\n" ";" cli_cases "${cli_cases}")
foreach(line ${cli_cases})
  string(REPLACE " " ";" parts "${line}")
  list(GET parts 0 file)
  list(GET parts 1 c)
  add_test(NAME cli.${c} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli.sh ${c})
  set_tests_properties(cli.${c} PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_env}"
    TIMEOUT 300 LABELS "cli;${file}")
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

# `import meshmark` in Debian's python3 with python3-vtk9 (scripts/python.sh
# builds the package; the set-up in the README does): a pipeline in Python
# gives the command's bytes.
add_test(NAME python.package
  COMMAND bash -c "PYTHONPATH=$(bash ${CMAKE_SOURCE_DIR}/scripts/python.sh --path) /usr/bin/python3 \
${CMAKE_CURRENT_SOURCE_DIR}/python/test_python.py $<TARGET_FILE:meshmark> ${MESHMARK_DATA_DIR}/camel.off \
${CMAKE_CURRENT_BINARY_DIR}/python")
set_tests_properties(python.package PROPERTIES FIXTURES_REQUIRED meshes TIMEOUT 300
  PASS_REGULAR_EXPRESSION "PASS: python" FAIL_REGULAR_EXPRESSION "FAIL:")

# The same views built inside ParaView, in pvbatch and in the real GUI
# through its launcher (scripts/paraview-gui.sh --test), each under
# xvfb-run: the pictures checked by their pixels (the mesh in colour on
# white, a title, a colour bar's labels: tests/paraview/check_pictures.py).
set(views_setup "set -e; w=$(mktemp -d); trap 'rm -rf $w' EXIT; printf k >$w/k; \
$<TARGET_FILE:meshmark> embed -q --method geodesic-var --key-file $w/k --payload 0123456789abcdef \
-i ${MESHMARK_DATA_DIR}/elephant.off -o $w/m.vtp --inspect $w/i.vtp >/dev/null; \
x() { for t in 1 2 3; do xvfb-run -a -n $((200 + RANDOM % 5000)) -s '-screen 0 1280x1024x24' \"$@\" && return 0; \
echo retry: the virtual X server; sleep 1; done; return 1; }; \
views=${CMAKE_SOURCE_DIR}/paraview/views/mark_views.py; \
args=\"${MESHMARK_DATA_DIR}/elephant.off $w/m.vtp $w/i.vtp $w/out\"; \
check=\"/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/paraview/check_pictures.py $w/out/pv-displacement.png $w/out/pv-regions.png\"")
add_test(NAME paraview.views
  COMMAND bash -c "${views_setup}; x bash ${CMAKE_SOURCE_DIR}/scripts/pvbatch.sh $views $args; $check; echo PASS")
add_test(NAME paraview.gui
  COMMAND bash -c "${views_setup}; x timeout 240 bash ${CMAKE_SOURCE_DIR}/scripts/paraview-gui.sh --test $views $args; $check; echo PASS")
set_tests_properties(paraview.views paraview.gui PROPERTIES FIXTURES_REQUIRED meshes TIMEOUT 300
  PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:" RESOURCE_LOCK xvfb)
# Virtual X servers started at once may race for a display: one at a time.
set_tests_properties(cli.render PROPERTIES RESOURCE_LOCK xvfb)

# The installable package, used by a project of its own (find_package).
add_test(NAME install.consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${CMAKE_BINARY_DIR}
    ${MESHMARK_DATA_DIR}/bunny00.off)
set_tests_properties(install.consumer PROPERTIES FIXTURES_REQUIRED meshes TIMEOUT 600
  PASS_REGULAR_EXPRESSION "PASS: find_package")
