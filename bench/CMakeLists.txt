# Google Benchmark programs. Every benchmark that makes a claim runs its baseline in the same
# binary and prints the ratio (support/compare.hpp). Figures: docs/benchmarks.md.
find_package(benchmark REQUIRED)

function(archangel_bench name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ARCHANGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE benchmark::benchmark archangel_warnings ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

archangel_bench(bm_language archangel::behaviours archangel::config)
target_include_directories(bm_language PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

archangel_bench(bm_engine archangel::behaviours archangel::drivers)
target_sources(bm_engine PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp)
target_include_directories(bm_engine PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
archangel_bench(bm_queues archangel::rt)
archangel_bench(bm_vision archangel::drivers)
target_sources(bm_vision PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp)
target_include_directories(bm_vision PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# Not a Google Benchmark: a latency distribution across two threads (p50/p99), its baseline
# (iceoryx alone) alternating with it in the same run.
add_executable(bench_frame_to_command frame_to_command.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp)
target_include_directories(bench_frame_to_command PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_frame_to_command PRIVATE ARCHANGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_frame_to_command PRIVATE archangel::drivers archangel::shm archangel_warnings)
set_target_properties(bench_frame_to_command PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# The harness itself, not its figures: a tiny run must exit cleanly, report every kind of round in
# full and allocate nothing on the control thread (no time is asserted).
if(ARCHANGEL_BUILD_TESTS)
  add_test(NAME bench_frame_to_command_runs
           COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:bench_frame_to_command>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_frame_to_command.cmake)
  set_tests_properties(bench_frame_to_command_runs PROPERTIES LABELS integration RESOURCE_LOCK iceoryx TIMEOUT 120)
endif()
