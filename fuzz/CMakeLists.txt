# libFuzzer targets for every text and header parser (configure with CTVDB_FUZZ=ON and clang;
# see README.md). Each links ctvdb_io only, built with ASan + UBSan + fuzzer coverage.
add_library(ctvdb_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(ctvdb_fuzz_support PUBLIC ctvdb_io)

foreach(name IN ITEMS metaimage nrrd vgi tf1d tf2d raw_params tiff dicom skyscan nikon nsi scv vgl)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ctvdb_fuzz_support)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# Sessions (ui/panel/session.h comes from the viewer branch): an explicit target only, so a
# session API other than the one fuzz_session.cpp assumes cannot break the other targets.
if(EXISTS ${PROJECT_SOURCE_DIR}/ui/panel/session.h)
  add_executable(fuzz_session EXCLUDE_FROM_ALL fuzz_session.cpp)
  target_link_libraries(fuzz_session PRIVATE ctvdb_fuzz_support ctvdb_panel)
  target_link_options(fuzz_session PRIVATE -fsanitize=fuzzer)
endif()
# The viewer's input scripts (ui/panel, no GL): their parser and the key names it uses, compiled
# in directly, so the fuzz build needs no sparse/ or render/ (OpenVDB) objects.
add_executable(fuzz_input_script fuzz_input_script.cpp ${PROJECT_SOURCE_DIR}/ui/panel/input_script.cpp
               ${PROJECT_SOURCE_DIR}/ui/panel/hotkeys.cpp)
target_link_libraries(fuzz_input_script PRIVATE ctvdb_fuzz_support)
target_link_options(fuzz_input_script PRIVATE -fsanitize=fuzzer)
