# libFuzzer targets (clang only). scripts/configure-sanitized.sh configures build-san with clang,
# ASan + UBSan and CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link so the libraries under test are
# instrumented for coverage too; here each target only adds libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HELMCAL_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
endif()

set(HELMCAL_FUZZ_TARGETS bridge_line reference_line register_codec dataset_csv procedure lab_config hil_message)
foreach(t IN LISTS HELMCAL_FUZZ_TARGETS)
  add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t}_target.cpp)
  target_compile_definitions(fuzz_${t} PRIVATE HELMCAL_LIBFUZZER)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${t} PRIVATE helmcal_sequencer helmcal_report helmcal_fuzz_root util)
endforeach()
add_custom_target(fuzz_targets)
foreach(t IN LISTS HELMCAL_FUZZ_TARGETS)
  add_dependencies(fuzz_targets fuzz_${t})
endforeach()
