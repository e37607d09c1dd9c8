# libFuzzer targets, one per parser, each with a seed corpus from the shipped files; CTest runs
# each for a bounded time (ARCHANGEL_FUZZ_SECONDS). Built only by the `fuzz` preset (clang).
# CI runs each for 30 s (the two with tiny inputs for half that). A longer campaign, the same
# targets and corpora (minutes per target found bugs that 30 s did not):
#   cmake --preset fuzz -DARCHANGEL_FUZZ_SECONDS=900 && cmake --build --preset fuzz && ctest --preset fuzz
set(ARCHANGEL_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs under CTest")
math(EXPR fuzz_short_seconds "(${ARCHANGEL_FUZZ_SECONDS} + 1) / 2")
math(EXPR fuzz_timeout "${ARCHANGEL_FUZZ_SECONDS} + 270")  # libFuzzer's own -timeout and the final merge

function(archangel_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endfunction()

archangel_fuzzer(fuzz_behaviour_xml archangel::behaviours)
archangel_fuzzer(fuzz_behaviour_graph archangel::behaviours)
archangel_fuzzer(fuzz_table_file archangel::behaviours)
archangel_fuzzer(fuzz_config_xml archangel::drivers)
archangel_fuzzer(fuzz_ssl_packet archangel::drivers)
archangel_fuzzer(fuzz_link_frames archangel::drivers)
archangel_fuzzer(fuzz_sim_answer archangel::drivers archangel_protocols)
archangel_fuzzer(fuzz_wire_commands archangel::drivers archangel_protocols)
archangel_fuzzer(fuzz_recording archangel::drivers)
archangel_fuzzer(fuzz_world_frames archangel::drivers)
archangel_fuzzer(fuzz_perception archangel::drivers)
archangel_fuzzer(fuzz_status_report archangel::drivers nlohmann_json::nlohmann_json)
archangel_fuzzer(fuzz_machine archangel::rt)
target_compile_definitions(fuzz_world_frames PRIVATE ARCHANGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(make_ssl_seeds make_ssl_seeds.cpp)
target_link_libraries(make_ssl_seeds PRIVATE archangel::drivers)

add_executable(make_recording_seeds make_recording_seeds.cpp)
target_link_libraries(make_recording_seeds PRIVATE archangel::drivers)

add_executable(make_frame_seeds make_frame_seeds.cpp)
target_link_libraries(make_frame_seeds PRIVATE archangel::drivers)

add_executable(make_answer_seeds make_answer_seeds.cpp)
target_link_libraries(make_answer_seeds PRIVATE archangel_protocols)

add_executable(make_table_seeds make_table_seeds.cpp)
target_link_libraries(make_table_seeds PRIVATE archangel::behaviours)

set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz_prepare_corpus
  COMMAND ${CMAKE_COMMAND} -E make_directory ${corpus}/behaviour_xml ${corpus}/table_file ${corpus}/table_seeds
          ${corpus}/behaviour_graph ${corpus}/config_xml ${corpus}/ssl_packet ${corpus}/ssl_seeds ${corpus}/link_frames
          ${corpus}/recording ${corpus}/recording_seeds ${corpus}/world_frames ${corpus}/frame_seeds
          ${corpus}/status_report ${corpus}/sim_answer ${corpus}/wire_commands ${corpus}/answer_seeds ${corpus}/perception ${corpus}/machine)
add_test(NAME fuzz_table_seeds
  COMMAND make_table_seeds ${PROJECT_SOURCE_DIR}/behaviours/library ${corpus}/table_seeds)
add_test(NAME fuzz_ssl_seeds COMMAND make_ssl_seeds ${corpus}/ssl_seeds)
add_test(NAME fuzz_recording_seeds COMMAND make_recording_seeds ${corpus}/recording_seeds)
add_test(NAME fuzz_frame_seeds COMMAND make_frame_seeds ${PROJECT_SOURCE_DIR} ${corpus}/frame_seeds)
add_test(NAME fuzz_answer_seeds COMMAND make_answer_seeds ${corpus}/answer_seeds)
set_tests_properties(fuzz_prepare_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus)
set_tests_properties(fuzz_table_seeds fuzz_ssl_seeds fuzz_recording_seeds fuzz_frame_seeds fuzz_answer_seeds PROPERTIES FIXTURES_SETUP fuzz_corpus DEPENDS fuzz_prepare_corpus)

# Seed directories are read-only inputs; libFuzzer adds what it finds to the first directory.
set(common -max_total_time=${ARCHANGEL_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1)
add_test(NAME fuzz_behaviour_xml
  COMMAND fuzz_behaviour_xml ${common} -max_len=65536 -dict=${CMAKE_CURRENT_SOURCE_DIR}/behaviour.dict
          ${corpus}/behaviour_xml
          ${PROJECT_SOURCE_DIR}/behaviours/library/racetrack ${PROJECT_SOURCE_DIR}/behaviours/library/treasure_hunt
          ${PROJECT_SOURCE_DIR}/behaviours/library/obstacle_run ${PROJECT_SOURCE_DIR}/behaviours/library/goal_scoring
          ${PROJECT_SOURCE_DIR}/behaviours/library/passing ${PROJECT_SOURCE_DIR}/tests/behaviours/bad
          ${PROJECT_SOURCE_DIR}/tests/behaviours/good)
# The shape of a set (fuzz_behaviour_graph.cpp): 96 behaviours and their lists fit in 512 bytes.
add_test(NAME fuzz_behaviour_graph
  COMMAND fuzz_behaviour_graph -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -max_len=512 -len_control=0 ${corpus}/behaviour_graph)
add_test(NAME fuzz_table_file
  COMMAND fuzz_table_file ${common} -max_len=65536 ${corpus}/table_file ${corpus}/table_seeds)
add_test(NAME fuzz_config_xml
  COMMAND fuzz_config_xml ${common} -max_len=65536 -dict=${CMAKE_CURRENT_SOURCE_DIR}/config.dict
          ${corpus}/config_xml ${PROJECT_SOURCE_DIR}/config ${PROJECT_SOURCE_DIR}/config/challenges
          ${CMAKE_CURRENT_SOURCE_DIR}/seeds/config_xml)
add_test(NAME fuzz_ssl_packet
  COMMAND fuzz_ssl_packet ${common} -max_len=4096 ${corpus}/ssl_packet ${corpus}/ssl_seeds)
add_test(NAME fuzz_link_frames
  COMMAND fuzz_link_frames -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -max_len=64
          ${corpus}/link_frames)
# The simulator's answers to the SSL simulation link, against protobuf's parser.
add_test(NAME fuzz_sim_answer
  COMMAND fuzz_sim_answer -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -max_len=2048
          ${corpus}/sim_answer ${corpus}/answer_seeds)
# What `sim --serve` reads (grSim_Packet, RobotControl), against protobuf's parser; its seeds have a
# first byte that chooses which (make_answer_seeds).
add_test(NAME fuzz_wire_commands
  COMMAND fuzz_wire_commands -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -max_len=2048
          ${corpus}/wire_commands ${corpus}/answer_seeds)
add_test(NAME fuzz_recording
  COMMAND fuzz_recording -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -max_len=8192
          ${corpus}/recording ${corpus}/recording_seeds)
# Ten frames at most: enough for FSAs, minimum execution times and replans to come into play.
set(world_frames_max_len 16384)
add_test(NAME fuzz_world_frames
  COMMAND fuzz_world_frames -max_total_time=${ARCHANGEL_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -max_len=${world_frames_max_len} ${corpus}/world_frames ${corpus}/frame_seeds)
# Camera views into the perceptual filter: 400 views of 12 bytes after 6 bytes of settings.
add_test(NAME fuzz_perception
  COMMAND fuzz_perception -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -max_len=4806 ${corpus}/perception)
# A status and a cycle report with a few robots (each RobotReport is ~1 KiB).
add_test(NAME fuzz_status_report
  COMMAND fuzz_status_report -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -max_len=12288 -len_control=0 ${corpus}/status_report)
# What the machine says of itself (the kernel's CPU lists, /proc/interrupts), seeded from this one's.
add_test(NAME fuzz_machine
  COMMAND fuzz_machine -max_total_time=${fuzz_short_seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -max_len=8192 ${corpus}/machine ${CMAKE_CURRENT_SOURCE_DIR}/seeds/machine)
set_tests_properties(fuzz_behaviour_xml fuzz_behaviour_graph fuzz_table_file fuzz_config_xml fuzz_ssl_packet fuzz_link_frames fuzz_sim_answer fuzz_wire_commands fuzz_recording
                     fuzz_world_frames fuzz_perception fuzz_status_report fuzz_machine PROPERTIES
  FIXTURES_REQUIRED fuzz_corpus LABELS fuzz TIMEOUT ${fuzz_timeout})
