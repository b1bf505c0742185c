# Fuzzing. Each fuzz_NAME.c is one harness (LLVMFuzzerTestOneInput).
#
# Always (the default suite): regress_NAME, the harness with regress_main.c,
# built with the normal compiler, replays fuzz/regressions/NAME (inputs that
# once crashed) and fuzz/corpus/NAME (the seeds): test fuzz_regress_NAME.
#
# With -DBM_FUZZ=ON (clang: CC=clang cmake -S . -B build-fuzz -DBM_FUZZ=ON):
# fuzz_NAME, the libFuzzer fuzzer, with AddressSanitizer and UBSan over the
# whole library; bash fuzz/run.sh SECONDS [NAME...] runs them.
set(BM_FUZZ_HARNESSES case set sizedata json checkpoint)

foreach(name ${BM_FUZZ_HARNESSES})
  add_executable(regress_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.c ${CMAKE_CURRENT_SOURCE_DIR}/regress_main.c)
  target_compile_options(regress_${name} PRIVATE ${BM_WARN} ${BM_OPT})
  target_compile_definitions(regress_${name} PRIVATE BM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(regress_${name} PRIVATE beadmill)
  add_test(NAME fuzz_regress_${name}
           COMMAND regress_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_regress_${name} PROPERTIES LABELS "unit;fuzz" TIMEOUT 300 ENVIRONMENT "${BM_TEST_ENV}")
  if(BM_FUZZ)
    add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.c)
    target_compile_options(fuzz_${name} PRIVATE ${BM_WARN} ${BM_OPT} -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${name} PRIVATE BM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_link_libraries(fuzz_${name} PRIVATE beadmill)
  endif()
endforeach()
