# The `archangel` command line: the only place that knows every module.
find_package(CLI11 REQUIRED)
add_executable(archangel
  archangel/main.cpp
  archangel/language.cpp
  archangel/paths.cpp
  archangel/sim.cpp
  archangel/bench_loop.cpp
  archangel/daemon.cpp
  archangel/revision.cpp)
# Where an installed binary finds config/: the way from its bin/ to share/archangel/config.
file(RELATIVE_PATH archangel_installed_config /install/${CMAKE_INSTALL_BINDIR}
     /install/${ARCHANGEL_INSTALL_DATADIR}/config)
target_compile_definitions(archangel PRIVATE ARCHANGEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ARCHANGEL_INSTALLED_CONFIG_DIR="${archangel_installed_config}")
# The commit it is built from, for `archangel --version` (tools/revision.cmake, at every build).
set(ARCHANGEL_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/archangel_revision.hpp)
add_custom_target(archangel_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${ARCHANGEL_REVISION_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${ARCHANGEL_REVISION_HEADER}
  COMMENT "archangel: the source revision")
add_dependencies(archangel archangel_revision)
target_include_directories(archangel PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(archangel PRIVATE
  archangel::drivers archangel::shm archangel::behaviours archangel::config CLI11::CLI11 nlohmann_json::nlohmann_json archangel_warnings)
set_target_properties(archangel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

install(TARGETS archangel RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The systemd units, their ExecStart naming the binary where it is installed (at install time, so a
# `cmake --install --prefix` elsewhere is what they name).
install(CODE "
  set(archangel_units_source \"${CMAKE_CURRENT_SOURCE_DIR}/systemd\")
  set(archangel_units_stage \"${CMAKE_CURRENT_BINARY_DIR}/systemd\")
  set(archangel_bindir \"${CMAKE_INSTALL_BINDIR}\")
  set(archangel_unitdir \"${ARCHANGEL_INSTALL_DATADIR}/systemd\")
  include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_units.cmake\")")
