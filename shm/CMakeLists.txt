# Messages that cross processes and the capacity constants: header-only PODs.
add_library(archangel_messages INTERFACE)
add_library(archangel::messages ALIAS archangel_messages)
target_include_directories(archangel_messages INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
