# A project outside ctvdb's tree that uses an installed ctvdb through find_package (issue 14):
# tests/install/install_test.cmake installs ctvdb into a temp prefix, configures this with
# CMAKE_PREFIX_PATH set to it, builds it and runs it.
cmake_minimum_required(VERSION 3.20)
project(ctvdb_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ctvdb 0.1 REQUIRED)
add_executable(ctvdb_consumer main.cpp)
target_link_libraries(ctvdb_consumer PRIVATE ctvdb::sparse ctvdb::gpu)
target_compile_definitions(ctvdb_consumer PRIVATE CTVDB_INSTALLED_SHADERS="${ctvdb_SHADER_DIR}")
