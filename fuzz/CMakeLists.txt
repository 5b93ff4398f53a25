# libFuzzer targets, one per fuzz/<name>.cpp; tools/fuzz.sh runs every bin/fuzz_* it finds.
add_custom_target(peel_fuzzers)

# Adds the fuzzer <name> built from <name>.cpp, linked with libFuzzer's main.
function(peel_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE peel::io peel::engine peel_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(peel_fuzzers ${name})
endfunction()

peel_add_fuzzer(fuzz_text_reader)
peel_add_fuzzer(fuzz_ply_reader)
peel_add_fuzzer(fuzz_las_reader)
peel_add_fuzzer(fuzz_npy_reader)
peel_add_fuzzer(fuzz_reconstruct)
# The oracle of the final edges, shared with the tests.
target_include_directories(fuzz_reconstruct PRIVATE ${CMAKE_SOURCE_DIR}/tests)
