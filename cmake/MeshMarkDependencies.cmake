# SPDX-License-Identifier: GPL-3.0-or-later
# The libraries the kernels need, found once for the main build and the
# ParaView plugin's (paraview/CMakeLists.txt).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# Unicode normalisation and case folding of licensee names (libutf8proc-dev).
pkg_check_modules(UTF8PROC REQUIRED IMPORTED_TARGET libutf8proc)
# 3MF files: lib3mf 1.8's C interface (its .pc file asks for -lzip, which
# only a static link needs: the shared library is linked on its own).
if(NOT TARGET MeshMark::lib3mf)
  find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)
  find_library(LIB3MF_LIBRARY 3MF REQUIRED)
  add_library(MeshMark::lib3mf UNKNOWN IMPORTED)
  set_target_properties(MeshMark::lib3mf PROPERTIES IMPORTED_LOCATION ${LIB3MF_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${LIB3MF_INCLUDE_DIR})
endif()
find_package(ZLIB REQUIRED)
find_path(FEC_INCLUDE_DIR fec.h REQUIRED)
find_library(FEC_LIBRARY fec REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(NLopt CONFIG REQUIRED)
# The deployment attacks: Draco compression, meshoptimizer's simplifier.
find_package(draco CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
if(TARGET NLopt::nlopt)
  set(MESHMARK_NLOPT_TARGET NLopt::nlopt)
else()
  set(MESHMARK_NLOPT_TARGET NLopt::nlopt_cxx)
endif()
