# SPDX-License-Identifier: GPL-3.0-or-later
# A project of its own that uses an installed MeshMark: find_package, link
# MeshMark::Geodesic, run a geodesic embedding and read it back
# (tests/install_consumer.sh builds it against a temporary prefix).
cmake_minimum_required(VERSION 3.16)
project(MeshMarkConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(MeshMark 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE MeshMark::IO MeshMark::Core MeshMark::Geodesic)
vtk_module_autoinit(TARGETS consumer MODULES MeshMark::IO MeshMark::Core MeshMark::Geodesic)
