# libFuzzer targets for every text and header parser (configure with CTVDB_FUZZ=ON and clang;
# see README.md). Each links ctvdb_io only, built with ASan + UBSan + fuzzer coverage.
add_library(ctvdb_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(ctvdb_fuzz_support PUBLIC ctvdb_io)

set(CTVDB_FUZZ_TARGETS metaimage nrrd vgi tf1d tf2d raw_params)
if(EXISTS ${PROJECT_SOURCE_DIR}/ui/panel/session.h)
  list(APPEND CTVDB_FUZZ_TARGETS session)
endif()
foreach(name IN LISTS CTVDB_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ctvdb_fuzz_support)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
if(TARGET fuzz_session)
  target_link_libraries(fuzz_session PRIVATE ctvdb_panel)
endif()
