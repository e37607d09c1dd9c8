# Messages that cross processes and the capacity constants: header-only PODs (archangel::messages);
# and the shared-memory transport for them over iceoryx 2.0 (archangel::shm, iceoryx linked
# privately).
add_library(archangel_messages INTERFACE)
add_library(archangel::messages ALIAS archangel_messages)
target_include_directories(archangel_messages INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

find_package(iceoryx_posh CONFIG REQUIRED)
add_library(archangel_shm src/middleware.cpp src/stderr_filter.cpp)
add_library(archangel::shm ALIAS archangel_shm)
target_include_directories(archangel_shm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(archangel_shm
  PUBLIC archangel::messages
  PRIVATE iceoryx_posh::iceoryx_posh iceoryx_posh::iceoryx_posh_roudi archangel_warnings)
# GCC 12 inlines iceoryx's cxx::expected into this file and then reports a potential null
# dereference inside iceoryx's own headers (expected.inl); not ours to fix.
set_source_files_properties(src/middleware.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
