cmake_minimum_required(VERSION 3.20)
project(ctvdb VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(CTVDB_BUILD_TESTS "Build the GoogleTest suite" ON)
# The suites' own code (fixtures, assertions, scenes) needs no -O3: most of its compile time is
# spent optimising GoogleTest's macros. The libraries under test keep the build type's level.
option(CTVDB_TESTS_O1 "Compile the test suites' own sources at -O1 (Release and RelWithDebInfo)" ON)
# Warnings are errors: .ci/run sets CTVDB_WERROR=1 in the environment (the default of this option).
option(CTVDB_WERROR "Treat the project's warnings (-Wall -Wextra -Wshadow) as errors" $ENV{CTVDB_WERROR})
# Sanitizers apply to everything built (each in its own build folder, e.g. build-asan, build-tsan).
option(CTVDB_SANITIZE_ADDRESS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CTVDB_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
# libFuzzer targets for the text and header parsers (clang only; see fuzz/README.md).
option(CTVDB_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(CTVDB_SANITIZE_ADDRESS AND CTVDB_SANITIZE_THREAD)
  message(FATAL_ERROR "CTVDB_SANITIZE_ADDRESS and CTVDB_SANITIZE_THREAD exclude each other")
endif()
# -O1 -g1 (line tables): the sanitizers' usual trade of build time, run time and readable stacks.
if(CTVDB_SANITIZE_ADDRESS OR CTVDB_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(CTVDB_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=thread)
endif()
# The suppressions (tests/lsan.supp: leaks in Mesa/llvmpipe/EGL/fontconfig; tests/tsan.supp:
# libtbb's and OpenVDB's uninstrumented internals) and default options are compiled into every
# executable of a sanitizer build (tests/sanitizer_defaults.cpp.in), so ctest, a test binary run
# by hand and the ctvdb the CLI tests start all use them, with no environment to set.
if(CTVDB_SANITIZE_ADDRESS OR CTVDB_SANITIZE_THREAD)
  file(READ ${PROJECT_SOURCE_DIR}/tests/lsan.supp CTVDB_LSAN_SUPPRESSIONS)
  file(READ ${PROJECT_SOURCE_DIR}/tests/tsan.supp CTVDB_TSAN_SUPPRESSIONS)
  configure_file(tests/sanitizer_defaults.cpp.in ${PROJECT_BINARY_DIR}/sanitizer_defaults.cpp @ONLY)
  set(CTVDB_SANITIZER_DEFAULTS ${PROJECT_BINARY_DIR}/sanitizer_defaults.cpp)
endif()
if(CTVDB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CTVDB_FUZZ needs clang: CC=clang CXX=clang++ cmake -DCTVDB_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# What the libraries are built on (found again by an installed ctvdb's package config).
include(cmake/ctvdb_dependencies.cmake)
find_package(CLI11 CONFIG REQUIRED)
include(GNUInstallDirs)

add_compile_definitions(CTVDB_VERSION="${PROJECT_VERSION}")

# The warnings every target of the project builds with, clean; third-party headers come in
# through imported targets as system headers, so theirs do not show. Linked privately and only in
# the build tree (an installed ctvdb imposes no flags on its users).
add_library(ctvdb_warnings INTERFACE)
target_compile_options(ctvdb_warnings INTERFACE -Wall -Wextra -Wshadow $<$<BOOL:${CTVDB_WERROR}>:-Werror>)

# io/: file formats. No OpenVDB in its headers except vdb_*.h, no GL, no ImGui.
file(GLOB CTVDB_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
add_library(ctvdb_io STATIC ${CTVDB_IO_SOURCES})
target_include_directories(ctvdb_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ctvdb>)
target_link_libraries(ctvdb_io PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB TIFF::TIFF PNG::PNG PkgConfig::XXHASH OpenVDB::openvdb TBB::tbb
                              PkgConfig::FFTW3 DCMTK::dcmdata DCMTK::dcmjpeg DCMTK::dcmjpls LibXml2::LibXml2
                              PkgConfig::STB)

# sparse/: OpenVDB trees and the parallel algorithms on them.
file(GLOB CTVDB_SPARSE_SOURCES CONFIGURE_DEPENDS sparse/*.cpp)
add_library(ctvdb_sparse STATIC ${CTVDB_SPARSE_SOURCES})
target_link_libraries(ctvdb_sparse PUBLIC ctvdb_io TBB::tbb PRIVATE OpenVDB::openvdb PkgConfig::XXHASH Eigen3::Eigen nanoflann::nanoflann)
# Nothing in sparse/ reads errno after a math function; without it std::sqrt is one instruction,
# so the voxel loops (gradients, histograms, statistics) vectorize. The results are the same.
target_compile_options(ctvdb_sparse PRIVATE -fno-math-errno)

# render/: the render model: render parameters and modes, camera, frame geometry, the GPU
# budget's arithmetic, what a frame is asked for. No GL: the viewer's model (ui/panel) and the
# Python bindings use it without a GL library.
file(GLOB CTVDB_RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp)
add_library(ctvdb_render STATIC ${CTVDB_RENDER_SOURCES})
target_link_libraries(ctvdb_render PUBLIC ctvdb_sparse ctvdb_io)

# gpu/: GL contexts, brick atlas, raycasters on the render model. The CPU reference uses no GL.
file(GLOB CTVDB_GPU_SOURCES CONFIGURE_DEPENDS gpu/*.cpp)
add_library(ctvdb_gpu STATIC ${CTVDB_GPU_SOURCES})
target_link_libraries(ctvdb_gpu PUBLIC ctvdb_render ctvdb_sparse OpenGL::OpenGL OpenGL::EGL glfw PRIVATE OpenVDB::openvdb)
# Only the files that use it see the source path, so ccache hits across checkouts elsewhere.
set_source_files_properties(gpu/shader_composer.cpp bench/render_bench.cpp PROPERTIES
                            COMPILE_DEFINITIONS CTVDB_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")

# ui/panel: the viewer's interaction model (TF canvases, snapping, hotkeys, camera, input
# scripts, sessions). Plain C++ on the render model: no ImGui, no GL, so its tests run anywhere.
file(GLOB CTVDB_PANEL_SOURCES CONFIGURE_DEPENDS ui/panel/*.cpp)
add_library(ctvdb_panel STATIC ${CTVDB_PANEL_SOURCES})
target_link_libraries(ctvdb_panel PUBLIC ctvdb_render ctvdb_sparse ctvdb_io)

# ui/viewer: the Dear ImGui desktop viewer (`ctvdb view`), on GLFW and the gpu/ renderer.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
file(GLOB CTVDB_VIEWER_SOURCES CONFIGURE_DEPENDS ui/viewer/*.cpp)
add_library(ctvdb_viewer STATIC ${CTVDB_VIEWER_SOURCES})
target_link_libraries(ctvdb_viewer PUBLIC ctvdb_panel ctvdb_gpu PkgConfig::IMGUI)

# bench/: the benchmarks behind `ctvdb bench`, on plain argument structs (no CLI11, nothing of ui/).
file(GLOB CTVDB_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
add_library(ctvdb_bench STATIC ${CTVDB_BENCH_SOURCES})
target_link_libraries(ctvdb_bench PUBLIC ctvdb_gpu ctvdb_render ctvdb_sparse)

# ui/cli: the command line's subcommands, the only place with CLI11 options; it runs the viewer
# and the benchmarks. Nothing outside ui/cli includes ui/cli/ (tools/check_includes.py).
file(GLOB CTVDB_CLI_SOURCES CONFIGURE_DEPENDS ui/cli/*.cpp)
list(REMOVE_ITEM CTVDB_CLI_SOURCES ${PROJECT_SOURCE_DIR}/ui/cli/main.cpp)
add_library(ctvdb_cli STATIC ${CTVDB_CLI_SOURCES})
target_link_libraries(ctvdb_cli PUBLIC ctvdb_viewer ctvdb_bench ctvdb_gpu ctvdb_render ctvdb_sparse CLI11::CLI11)

add_executable(ctvdb ui/cli/main.cpp)
foreach(target ctvdb_io ctvdb_sparse ctvdb_render ctvdb_gpu ctvdb_panel ctvdb_viewer ctvdb_bench ctvdb_cli ctvdb)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:ctvdb_warnings>)
endforeach()
# jemalloc replaces malloc: ingest allocates millions of leaf buffers from several threads (which
# glibc malloc serialises), and with transparent huge pages (malloc_conf in ui/cli/main.cpp) their
# first touch takes 4.5 k page faults instead of 85 k on a 512^3 uint16 scan (bench/RESULTS.md).
# Where it is missing, TBB's scalable allocator (which asks for huge pages only where the
# system's THP mode is "always", not the usual "madvise"). Not under the sanitizers: they replace
# malloc themselves.
target_link_libraries(ctvdb PRIVATE ctvdb_cli TBB::tbb)
find_library(CTVDB_JEMALLOC NAMES jemalloc)
if(NOT CTVDB_SANITIZE_ADDRESS AND NOT CTVDB_SANITIZE_THREAD AND NOT CTVDB_FUZZ)
  if(CTVDB_JEMALLOC)
    target_link_libraries(ctvdb PRIVATE ${CTVDB_JEMALLOC})
  else()
    message(WARNING "jemalloc not found (Debian: libjemalloc-dev): ctvdb uses TBB's allocator, without huge pages")
    target_link_libraries(ctvdb PRIVATE TBB::tbbmalloc_proxy)
  endif()
endif()

# python/: the Python bindings (`import ctvdb`), the inspection report and the Dask batch
# (issue 16). The interpreter is the system's (/usr/bin/python3, with Debian's numpy, pandas,
# matplotlib, jinja2 and distributed) where there is one, not the first python3 on PATH;
# -DPython3_EXECUTABLE=... picks another. `ctvdb report` and `ctvdb batch` run this interpreter.
# Off by default in sanitizer and fuzz builds: Debian's python3 cannot load an instrumented module.
if(CTVDB_SANITIZE_ADDRESS OR CTVDB_SANITIZE_THREAD OR CTVDB_FUZZ)
  option(CTVDB_PYTHON "Build the Python bindings and the report and batch commands (python/)" OFF)
else()
  option(CTVDB_PYTHON "Build the Python bindings and the report and batch commands (python/)" ON)
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter ctvdb's bindings (and tools/) use")
endif()
if(CTVDB_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  # The libraries the module links are built position-independent (a shared module needs it).
  set_target_properties(ctvdb_io ctvdb_sparse ctvdb_render ctvdb_gpu PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CTVDB_BUILD_TESTS)
    enable_testing()  # before python/ adds its tests
  endif()
  add_subdirectory(python)
  add_dependencies(ctvdb ctvdb_python)
  set_source_files_properties(ui/cli/python_command.cpp PROPERTIES COMPILE_DEFINITIONS
                              CTVDB_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}")
endif()

# cmake --install: the ctvdb executable, the libraries io, sparse, render and gpu with their
# headers (include/ctvdb/io/..., as the sources include them), the shaders (share/ctvdb/shaders,
# where the installed ctvdb looks first) and a package config, so another project can
# find_package(ctvdb) and link ctvdb::sparse etc. (tests/install checks it).
include(CMakePackageConfigHelpers)
set(CTVDB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ctvdb)
set(CTVDB_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/ctvdb)
set(CTVDB_INSTALL_SHADERDIR ${CMAKE_INSTALL_DATADIR}/ctvdb/shaders)
foreach(layer io sparse render gpu)
  set_target_properties(ctvdb_${layer} PROPERTIES EXPORT_NAME ${layer})
  install(DIRECTORY ${layer}/ DESTINATION ${CTVDB_INSTALL_INCLUDEDIR}/${layer} FILES_MATCHING PATTERN "*.h")
endforeach()
install(TARGETS ctvdb_io ctvdb_sparse ctvdb_render ctvdb_gpu EXPORT ctvdbTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ctvdb RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY shaders/ DESTINATION ${CTVDB_INSTALL_SHADERDIR} FILES_MATCHING PATTERN "*.glsl")
install(EXPORT ctvdbTargets NAMESPACE ctvdb:: DESTINATION ${CTVDB_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/ctvdbConfig.cmake.in ${PROJECT_BINARY_DIR}/ctvdbConfig.cmake
                              INSTALL_DESTINATION ${CTVDB_INSTALL_CMAKEDIR}
                              PATH_VARS CTVDB_INSTALL_SHADERDIR CTVDB_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ctvdbConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ctvdbConfig.cmake ${PROJECT_BINARY_DIR}/ctvdbConfigVersion.cmake
              cmake/ctvdb_dependencies.cmake DESTINATION ${CTVDB_INSTALL_CMAKEDIR})

if(CTVDB_FUZZ)
  add_subdirectory(fuzz)
endif()

if(CTVDB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB CTVDB_IO_TESTS CONFIGURE_DEPENDS tests/io/*_test.cpp)
  add_executable(ctvdb_io_tests ${CTVDB_IO_TESTS} tests/test_support.cpp)
  target_link_libraries(ctvdb_io_tests PRIVATE ctvdb_io GTest::gtest_main TIFF::TIFF ZLIB::ZLIB)
  target_compile_definitions(ctvdb_io_tests PRIVATE CTVDB_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                             CTVDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(ctvdb_io_tests DISCOVERY_TIMEOUT 60)

  file(GLOB CTVDB_SPARSE_TESTS CONFIGURE_DEPENDS tests/sparse/*_test.cpp)
  add_executable(ctvdb_sparse_tests ${CTVDB_SPARSE_TESTS} tests/test_support.cpp)
  target_link_libraries(ctvdb_sparse_tests PRIVATE ctvdb_sparse GTest::gtest_main)
  target_compile_definitions(ctvdb_sparse_tests PRIVATE CTVDB_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(ctvdb_sparse_tests DISCOVERY_TIMEOUT 60)

  file(GLOB CTVDB_GPU_TESTS CONFIGURE_DEPENDS tests/gpu/*_test.cpp)
  add_executable(ctvdb_gpu_tests ${CTVDB_GPU_TESTS} tests/test_support.cpp)
  target_link_libraries(ctvdb_gpu_tests PRIVATE ctvdb_gpu GTest::gtest_main)
  target_compile_definitions(ctvdb_gpu_tests PRIVATE CTVDB_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(ctvdb_gpu_tests DISCOVERY_TIMEOUT 60)

  # Hard cases (issue 8): numerical stability, huge sparse extents, degenerate scans.
  file(GLOB CTVDB_STABILITY_TESTS CONFIGURE_DEPENDS tests/stability/*_test.cpp)
  add_executable(ctvdb_stability_tests ${CTVDB_STABILITY_TESTS} tests/test_support.cpp)
  target_link_libraries(ctvdb_stability_tests PRIVATE ctvdb_gpu GTest::gtest_main OpenVDB::openvdb)
  gtest_discover_tests(ctvdb_stability_tests DISCOVERY_TIMEOUT 60)

  file(GLOB CTVDB_UI_TESTS CONFIGURE_DEPENDS tests/ui/*_test.cpp)
  if(CTVDB_UI_TESTS)
    add_executable(ctvdb_ui_tests ${CTVDB_UI_TESTS} tests/test_support.cpp)
    target_link_libraries(ctvdb_ui_tests PRIVATE ctvdb_panel GTest::gtest_main)
    gtest_discover_tests(ctvdb_ui_tests DISCOVERY_TIMEOUT 60)
  endif()

  file(GLOB CTVDB_CLI_TESTS CONFIGURE_DEPENDS tests/cli/*_test.cpp)
  add_executable(ctvdb_cli_tests ${CTVDB_CLI_TESTS} tests/test_support.cpp tests/cli/cli_support.cpp
               tests/cli/viewer_support.cpp)
  target_link_libraries(ctvdb_cli_tests PRIVATE ctvdb_io GTest::gtest_main)
  target_compile_definitions(ctvdb_cli_tests PRIVATE
    CTVDB_EXE="$<TARGET_FILE:ctvdb>" CTVDB_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    CTVDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(CTVDB_JEMALLOC AND NOT CTVDB_SANITIZE_ADDRESS AND NOT CTVDB_SANITIZE_THREAD AND NOT CTVDB_FUZZ)
    target_compile_definitions(ctvdb_cli_tests PRIVATE CTVDB_WITH_JEMALLOC)
  endif()
  add_dependencies(ctvdb_cli_tests ctvdb)
  gtest_discover_tests(ctvdb_cli_tests DISCOVERY_TIMEOUT 60)

  # The include layers of .ci/layers.txt (issue 14): the check on this tree, and the check
  # failing on forbidden edges planted in a temp copy of it.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME include_layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_includes.py
           --root ${PROJECT_SOURCE_DIR})
  add_test(NAME include_layers_planted_edges COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_includes_test.py)
  # cmake --install into a temp prefix, then a project outside the tree that find_package(ctvdb)s it.
  add_test(NAME install_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/install_test -P ${PROJECT_SOURCE_DIR}/tests/install/install_test.cmake)
endif()

if(CTVDB_BUILD_TESTS)
  foreach(exe ctvdb_io_tests ctvdb_sparse_tests ctvdb_gpu_tests ctvdb_stability_tests ctvdb_ui_tests ctvdb_cli_tests)
    if(TARGET ${exe})
      target_link_libraries(${exe} PRIVATE ctvdb_warnings)
      if(CTVDB_TESTS_O1)
        target_compile_options(${exe} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O1>)
      endif()
    endif()
  endforeach()
endif()

# Sanitizer builds: the suppressions and default options go into every executable (see above).
if(CTVDB_SANITIZER_DEFAULTS)
  foreach(exe ctvdb ctvdb_io_tests ctvdb_sparse_tests ctvdb_gpu_tests ctvdb_stability_tests ctvdb_ui_tests ctvdb_cli_tests)
    if(TARGET ${exe})
      target_sources(${exe} PRIVATE ${CTVDB_SANITIZER_DEFAULTS})
    endif()
  endforeach()
endif()
