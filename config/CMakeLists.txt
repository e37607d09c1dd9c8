# The XML reading layer (expat, located nodes, one diagnostics format) and the system configuration.
add_library(archangel_config
  src/diagnostics.cpp
  src/xml.cpp
  src/system.cpp)
add_library(archangel::config ALIAS archangel_config)
target_include_directories(archangel_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archangel_config
  PUBLIC archangel::messages
  PRIVATE EXPAT::EXPAT nlohmann_json::nlohmann_json archangel_warnings)

# The shipped configurations, as the repository holds them (their paths to ../behaviours hold there).
file(GLOB archangel_config_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.xml)
install(FILES ${archangel_config_files} roudi.toml DESTINATION ${ARCHANGEL_INSTALL_DATADIR}/config)
install(DIRECTORY challenges DESTINATION ${ARCHANGEL_INSTALL_DATADIR}/config FILES_MATCHING PATTERN "*.xml")
