# The libraries ctvdb's libraries (io, sparse, render, gpu) are built on, found for the build and
# again by ctvdbConfig.cmake for a project that uses an installed ctvdb. No hard-coded paths:
# OpenVDB ships a find module (FindOpenVDB.cmake), not a package config, so the folder that holds
# it is looked up like any other file, under CMAKE_PREFIX_PATH and the system prefixes, in
# lib/<arch>/cmake/OpenVDB (Debian's libopenvdb-dev) or lib[64]/cmake/OpenVDB (an install from
# source); -DOpenVDB_MODULE_DIR=FOLDER names it outright.
include_guard(GLOBAL)

# TBB's config must come first: FindOpenVDB defines TBB::tbb itself otherwise.
find_package(TBB 2021 CONFIG REQUIRED)
find_path(OpenVDB_MODULE_DIR FindOpenVDB.cmake
          PATHS ${CMAKE_PREFIX_PATH} ${CMAKE_SYSTEM_PREFIX_PATH}
          PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB lib/cmake/OpenVDB lib64/cmake/OpenVDB
          NO_DEFAULT_PATH
          DOC "The folder of OpenVDB's FindOpenVDB.cmake")
if(NOT OpenVDB_MODULE_DIR)
  message(FATAL_ERROR "FindOpenVDB.cmake not found (Debian: libopenvdb-dev); "
                      "set CMAKE_PREFIX_PATH to OpenVDB's prefix or OpenVDB_MODULE_DIR to the folder holding it")
endif()
list(APPEND CMAKE_MODULE_PATH ${OpenVDB_MODULE_DIR})
find_package(OpenVDB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(TIFF REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(nanoflann 1.4 CONFIG REQUIRED)  # k-d trees (sparse/outside_distance.h)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# FFTW's own CMake config in Debian 12 is broken (a missing FFTW3LibraryDepends.cmake): pkg-config.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# File formats (issue 17): DICOM/DICONDE through DCMTK (README: why DCMTK), VGSTUDIO .vgl project
# XML through libxml2, SkyScan BMP/PNG/JPEG slices through stb_image (Debian's libstb).
find_package(DCMTK CONFIG REQUIRED)
find_package(LibXml2 REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glfw3 3.3 REQUIRED)
