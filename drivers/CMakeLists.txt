# Adapters to the outside: the perceptual filter, command generators per robot kind, the field
# simulator and its challenges (and, with the drivers issue, vision decoders, wire encoders and
# transports).
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(archangel_drivers
  src/perception.cpp
  src/command_generators.cpp
  src/sim/simulator.cpp
  src/sim/challenge.cpp
  src/sim/realtime.cpp)
add_library(archangel::drivers ALIAS archangel_drivers)
target_include_directories(archangel_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archangel_drivers
  PUBLIC archangel::rt archangel::behaviours archangel::config archangel::messages
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json archangel_warnings)
