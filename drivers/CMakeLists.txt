# Adapters to the outside: the perceptual filter, command generators per robot kind, the field
# simulator and its challenges (and, with the drivers issue, vision decoders, wire encoders and
# transports).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)

# The wire protocols' messages (SSL-Vision, grSim, the SSL simulation protocol), generated from the project's own .proto files.
add_library(archangel_protocols STATIC
  proto/ssl_vision_detection.proto proto/ssl_vision_geometry.proto proto/ssl_vision_wrapper.proto
  proto/grsim_packet.proto proto/ssl_simulation_robot_control.proto proto/ssl_simulation_control.proto)
protobuf_generate(TARGET archangel_protocols LANGUAGE cpp APPEND_PATH IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/proto
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/proto)
target_include_directories(archangel_protocols PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/proto)
target_link_libraries(archangel_protocols PUBLIC protobuf::libprotobuf)
set_target_properties(archangel_protocols PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(archangel_drivers
  src/perception.cpp
  src/ssl_vision.cpp
  src/udp.cpp
  src/vision_receiver.cpp
  src/command_generators.cpp
  src/links/encoders.cpp
  src/links/transports.cpp
  src/control_pc.cpp
  src/status.cpp
  src/service_notify.cpp
  src/recording.cpp
  src/sim/simulator.cpp
  src/sim/challenge.cpp
  src/sim/svg.cpp
  src/sim/realtime.cpp
  src/sim/wire.cpp)
add_library(archangel::drivers ALIAS archangel_drivers)
target_include_directories(archangel_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The version a recording names as its recorder's, and `archangel --version`.
target_compile_definitions(archangel_drivers PUBLIC ARCHANGEL_VERSION="${PROJECT_VERSION}")
target_link_libraries(archangel_drivers
  PUBLIC archangel::rt archangel::behaviours archangel::config archangel::messages archangel::shm
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json archangel_protocols archangel_warnings)
