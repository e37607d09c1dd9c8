# Run by `cmake --install` (tools/CMakeLists.txt): writes the systemd units of tools/systemd with the
# installed binary's path in place of /usr/local/bin/archangel and installs them (DESTDIR and
# the install manifest as for any installed file).
#   archangel_units_source, archangel_units_stage, archangel_bindir, archangel_unitdir: set by the caller
cmake_path(ABSOLUTE_PATH archangel_bindir BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}" NORMALIZE
           OUTPUT_VARIABLE archangel_binary)
cmake_path(APPEND archangel_binary archangel)
cmake_path(ABSOLUTE_PATH archangel_unitdir BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}" NORMALIZE
           OUTPUT_VARIABLE archangel_unit_destination)
file(GLOB archangel_units "${archangel_units_source}/*.service")
file(MAKE_DIRECTORY "${archangel_units_stage}")
set(archangel_staged "")
foreach(unit IN LISTS archangel_units)
  get_filename_component(name "${unit}" NAME)
  file(READ "${unit}" text)
  string(REPLACE "/usr/local/bin/archangel" "${archangel_binary}" text "${text}")
  file(WRITE "${archangel_units_stage}/${name}" "${text}")
  list(APPEND archangel_staged "${archangel_units_stage}/${name}")
endforeach()
file(INSTALL DESTINATION "${archangel_unit_destination}" TYPE FILE PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
     FILES ${archangel_staged})
