# The `archangel` command line: the only place that knows every module.
find_package(CLI11 REQUIRED)
add_executable(archangel
  archangel/main.cpp
  archangel/language.cpp
  archangel/paths.cpp
  archangel/sim.cpp
  archangel/bench_loop.cpp
  archangel/daemon.cpp)
target_compile_definitions(archangel PRIVATE ARCHANGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(archangel PRIVATE
  archangel::drivers archangel::shm archangel::behaviours archangel::config CLI11::CLI11 nlohmann_json::nlohmann_json archangel_warnings)
set_target_properties(archangel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
