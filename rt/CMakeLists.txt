# The real-time core: ports, the controller cycle, command sequencing, the monotonic scheduler,
# process and thread policy, lock-free queues, sender threads, telemetry and the runtime that
# wires them (rt/README.md).
find_package(Boost 1.74 REQUIRED)
add_library(archangel_rt
  src/controller.cpp
  src/histogram.cpp
  src/process.cpp
  src/runtime.cpp
  src/sender.cpp
  src/sequencer.cpp
  src/signals.cpp)
add_library(archangel::rt ALIAS archangel_rt)
target_include_directories(archangel_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archangel_rt
  PUBLIC archangel::behaviours archangel::messages archangel::config Boost::headers Threads::Threads
  PRIVATE archangel_warnings)
