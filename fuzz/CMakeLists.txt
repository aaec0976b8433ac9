# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets for everything MeshMark parses from untrusted input,
# built with Debian's clang under AddressSanitizer and UndefinedBehavior-
# Sanitizer (scripts/fuzz.sh builds, replays the corpora, or fuzzes).
cmake_minimum_required(VERSION 3.16)
project(MeshMarkFuzz C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (CXX=clang++)")
endif()
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
add_compile_options(-g -O1 -fsanitize=fuzzer-no-link ${sanitizers})
add_link_options(${sanitizers})
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/../cmake)
include(MeshMarkDependencies)
set(MESHMARK_BUILD_REFERENCE_GEODESICS OFF CACHE BOOL "" FORCE)
include(MeshMarkKernels)

set(MESHMARK_FUZZ_TARGETS off ply vtk stl obj js gz vtp record payload gltf drc 3mf)
foreach(t ${MESHMARK_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE meshmark_methods nlohmann_json::nlohmann_json)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()

# A registry file: the registry and the name rule compiled in (the batch
# library itself needs VTK), SQLite and utf8proc from Debian.
find_package(SQLite3 REQUIRED)
add_executable(fuzz_registry fuzz_registry.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../batch/registry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../batch/registry_store.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../batch/registry_upgrade.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../batch/licensee_names.cpp)
target_include_directories(fuzz_registry PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../batch)
target_link_libraries(fuzz_registry PRIVATE meshmark_methods nlohmann_json::nlohmann_json
  SQLite::SQLite3 PkgConfig::UTF8PROC)
target_link_options(fuzz_registry PRIVATE -fsanitize=fuzzer)
