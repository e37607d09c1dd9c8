# The real-time core: ports, the controller cycle, command sequencing (and, with the RT issue, the
# scheduler, thread policy, queues, sender threads and telemetry).
add_library(archangel_rt
  src/controller.cpp
  src/sequencer.cpp)
add_library(archangel::rt ALIAS archangel_rt)
target_include_directories(archangel_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archangel_rt
  PUBLIC archangel::behaviours archangel::messages archangel::config Threads::Threads
  PRIVATE archangel_warnings)
