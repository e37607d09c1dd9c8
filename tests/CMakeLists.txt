# Tests mirror the source tree. Labels: unit (fast, in-process), integration (real binaries and
# tools), threads (real threads and processes; the ThreadSanitizer job runs these, with
# tests/tsan.supp for iceoryx's libraries). Fuzz targets
# live in fuzz/ and build with the fuzz preset.
if(ARCHANGEL_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

add_library(archangel_test_support STATIC support/run_process.cpp)
target_include_directories(archangel_test_support PUBLIC support)
target_compile_definitions(archangel_test_support PUBLIC
  ARCHANGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARCHANGEL_CLI="$<TARGET_FILE:archangel>")
target_link_libraries(archangel_test_support PUBLIC GTest::gtest GTest::gtest_main PRIVATE archangel_warnings)

# Another CPU's build whose tests run under qemu (tools/cross-arm64.sh): the few checks of what the
# emulator changes (the address space a limit applies to, a process's command line) know it.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  add_compile_definitions(ARCHANGEL_TESTS_EMULATED=1)
endif()

function(archangel_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE archangel_test_support archangel_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

archangel_test(config_tests unit config/xml_test.cpp config/system_test.cpp)
target_link_libraries(config_tests PRIVATE archangel::config nlohmann_json::nlohmann_json)

archangel_test(behaviours_tests unit
  behaviours/language_test.cpp
  behaviours/golden_test.cpp
  behaviours/table_test.cpp
  behaviours/library_test.cpp
  behaviours/engine_test.cpp
  behaviours/motion_test.cpp
  behaviours/portable_math_test.cpp)
target_link_libraries(behaviours_tests PRIVATE archangel::behaviours)

archangel_test(cli_tests integration tools/cli_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_tests archangel)

add_test(NAME library_validates_against_dtd_and_xsd
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/behaviours/validate_library.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(library_validates_against_dtd_and_xsd PROPERTIES LABELS integration)

# docs/deployment.md's install commands (cmake --install, /etc/archangel) give a binary that runs
# without the source tree and configurations the daemon would load.
add_test(NAME deployment_install_gives_configurations_that_check
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/deployment_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${CMAKE_COMMAND})
set_tests_properties(deployment_install_gives_configurations_that_check PROPERTIES LABELS integration)

# The README's command line shows every subcommand and exactly the options each one has.
add_test(NAME readme_command_line_matches_the_binary
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/readme_cli.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:archangel>)
set_tests_properties(readme_command_line_matches_the_binary PROPERTIES LABELS integration)

# Every diagnostic code the sources report is in the reference's list, and the lists name no other.
add_test(NAME diagnostic_codes_are_documented
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/diagnostic_codes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(diagnostic_codes_are_documented PROPERTIES LABELS integration)

# The daemon end to end: real processes, UDP on 127.0.0.1, an in-process iceoryx RouDi (one per
# machine at a time).
add_executable(daemon_tests tools/daemon_test.cpp)
target_link_libraries(daemon_tests PRIVATE archangel_test_support archangel_warnings archangel::drivers archangel::shm archangel_protocols
  nlohmann_json::nlohmann_json)
add_dependencies(daemon_tests archangel)
gtest_discover_tests(daemon_tests PROPERTIES LABELS threads RESOURCE_LOCK iceoryx DISCOVERY_TIMEOUT 60)
# Its own binary: it replaces the global allocator to count allocations.
add_executable(daemon_alloc_tests tools/daemon_alloc_test.cpp support/alloc_counter.cpp)
target_link_libraries(daemon_alloc_tests PRIVATE archangel_test_support archangel_warnings archangel::drivers archangel_protocols)
gtest_discover_tests(daemon_alloc_tests PROPERTIES LABELS threads RESOURCE_LOCK iceoryx DISCOVERY_TIMEOUT 60)

archangel_test(challenge_tests integration drivers/challenge_test.cpp)
target_link_libraries(challenge_tests PRIVATE archangel::drivers)
# The golden command streams once more with libm's transcendental functions one ulp off (a preload,
# support/perturbed_libm.cpp): the decisions must not depend on them. Not in sanitised builds, whose
# runtime has to be loaded first.
if(NOT ARCHANGEL_SANITIZE)
  add_library(archangel_perturbed_libm MODULE support/perturbed_libm.cpp)
  target_link_libraries(archangel_perturbed_libm PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(challenge_tests archangel_perturbed_libm)
  # Under qemu (a cross build) LD_PRELOAD would reach the emulator's own loader too, which cannot
  # load an arm64 library and says so; QEMU_SET_ENV gives it to the emulated program only.
  set(preload LD_PRELOAD)
  if(CMAKE_CROSSCOMPILING_EMULATOR MATCHES "qemu")
    set(preload QEMU_SET_ENV=LD_PRELOAD)
  endif()
  add_test(NAME ChallengeDeterminism.WithLibmOneUlpOff
           COMMAND challenge_tests
                   --gtest_filter=ChallengeDeterminism.EveryChallengeCommandsAsItsGoldenRecordSays)
  set_tests_properties(ChallengeDeterminism.WithLibmOneUlpOff PROPERTIES
    LABELS integration
    ENVIRONMENT "${preload}=$<TARGET_FILE:archangel_perturbed_libm>;ARCHANGEL_EXPECT_PERTURBED_LIBM=1"
    PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test\\."
    FAIL_REGULAR_EXPRESSION "FAILED;cannot be preloaded")
endif()

archangel_test(drivers_tests unit drivers/perception_test.cpp drivers/simulator_test.cpp drivers/ssl_vision_test.cpp
  drivers/recording_test.cpp drivers/status_test.cpp drivers/standstill_test.cpp drivers/service_notify_test.cpp
  support/alloc_counter.cpp)
target_link_libraries(drivers_tests PRIVATE archangel::drivers nlohmann_json::nlohmann_json)

# Robot links against real UDP and pty pairs; counts allocations of the writes.
archangel_test(links_tests unit drivers/links_test.cpp drivers/wire_test.cpp support/alloc_counter.cpp)
target_link_libraries(links_tests PRIVATE archangel::drivers archangel_protocols)

archangel_test(rt_tests unit rt/controller_test.cpp rt/histogram_test.cpp rt/scheduler_test.cpp rt/queue_test.cpp
  rt/sender_test.cpp rt/process_test.cpp)
target_link_libraries(rt_tests PRIVATE archangel::rt archangel::drivers)
# Shared memory: a real iceoryx RouDi in the test process (or a forked child); one at a time.
add_executable(shm_tests shm/middleware_test.cpp shm/stderr_filter_test.cpp support/alloc_counter.cpp)
target_link_libraries(shm_tests PRIVATE archangel::shm archangel_test_support archangel_warnings)
gtest_discover_tests(shm_tests PROPERTIES LABELS threads RESOURCE_LOCK iceoryx DISCOVERY_TIMEOUT 60)
archangel_test(rt_runtime_tests threads rt/runtime_test.cpp rt/shutdown_test.cpp)
target_link_libraries(rt_runtime_tests PRIVATE archangel::rt archangel::drivers)
archangel_test(rt_stress_tests threads rt/queue_stress_test.cpp)
target_link_libraries(rt_stress_tests PRIVATE archangel::rt)

# Its own binary: it replaces the global allocator to count allocations (under ASan or TSan it
# counts through their allocation hooks). Labelled threads: its real control and sender threads
# also run under ThreadSanitizer in CI.
archangel_test(no_alloc_tests threads rt/no_alloc_test.cpp support/alloc_counter.cpp)
target_link_libraries(no_alloc_tests PRIVATE archangel::rt archangel::drivers)

# The benchmarks' own analysis (the machine probe of bench_frame_to_command).
archangel_test(bench_support_tests unit bench/cpu_probe_test.cpp)
target_include_directories(bench_support_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(bench_support_tests PRIVATE archangel::rt)

archangel_test(baseline_tests integration behaviours/handwritten_test.cpp behaviours/reference_test.cpp)
target_include_directories(baseline_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(baseline_tests PRIVATE archangel::drivers)
