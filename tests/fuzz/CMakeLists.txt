# The libFuzzer target for the input readers and its bounded run (ctest label `fuzz`): seeded with every
# example input, 60 s, 2 GB of memory, 10 s per input at most. New corpus entries go to corpus/ in the
# build folder; a crashing input is written next to it as crash-<sha1> and fails the test.
add_executable(fuzz_inputs fuzz_inputs.cpp)
target_link_libraries(fuzz_inputs PRIVATE toughness::studies toughness::calibration)
target_link_options(fuzz_inputs PRIVATE -fsanitize=fuzzer)

set(TOUGHNESS_FUZZ_SECONDS 60 CACHE STRING "Seconds of the bounded fuzz run (ctest label fuzz)")
set(examples ${PROJECT_SOURCE_DIR}/examples)
add_test(NAME fuzz.inputs
         COMMAND sh -c "mkdir -p corpus && exec \"$0\" \"$@\"" $<TARGET_FILE:fuzz_inputs>
                 -seed=1 -max_total_time=${TOUGHNESS_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10 -max_len=16384
                 -dict=${CMAKE_CURRENT_SOURCE_DIR}/inputs.dict -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
                 -print_final_stats=1 corpus ${examples}/campaigns ${examples}/cases ${examples}/materials
                 ${examples}/pd ${examples}/calibration
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(fuzz.inputs PROPERTIES LABELS fuzz TIMEOUT 300
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1")
