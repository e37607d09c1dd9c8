# ctest bench_frame_to_command_runs: runs the harness briefly and checks that it exits 0, reports
# every kind of round in full and counts no allocation on the control thread. No time is checked.
#   cmake -DBIN=path/to/bench_frame_to_command -P check_frame_to_command.cmake
execute_process(COMMAND "${BIN}" --rounds 1 --samples 50 --probe-ms 1 --compare-loan --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 100)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "bench_frame_to_command exited with ${rc}\n${err}")
endif()
foreach(kind baseline full loaning)
  if(NOT out MATCHES "\"${kind}\":{\"count\":50,")
    message(FATAL_ERROR "no full '${kind}' rounds (50 samples) in:\n${out}")
  endif()
endforeach()
if(NOT out MATCHES "\"allocations\":0,")
  message(FATAL_ERROR "the control thread allocated:\n${out}")
endif()
