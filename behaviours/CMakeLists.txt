# The behaviour language (XML -> AST -> checks -> flat table -> binary file) and, later, the engine.
# Pure and deterministic: no threads, no clocks, no I/O on the engine's step.
add_library(archangel_behaviours
  src/parse.cpp
  src/check.cpp
  src/compile.cpp
  src/table.cpp
  src/table_io.cpp
  src/dump.cpp
  src/engine.cpp
  src/motion.cpp
  src/planner.cpp)
add_library(archangel::behaviours ALIAS archangel_behaviours)
target_include_directories(archangel_behaviours PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archangel_behaviours
  PUBLIC archangel::config archangel::messages
  PRIVATE nlohmann_json::nlohmann_json archangel_warnings)

# The behaviour library with the DTD and schema its files name (../../archangel.dtd).
install(FILES archangel.dtd archangel.xsd DESTINATION ${ARCHANGEL_INSTALL_DATADIR}/behaviours)
install(DIRECTORY library DESTINATION ${ARCHANGEL_INSTALL_DATADIR}/behaviours FILES_MATCHING PATTERN "*.xml")
