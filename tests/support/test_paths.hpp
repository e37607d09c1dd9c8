#pragma once
// Where the tests find the source tree and the built binaries (set by tests/CMakeLists.txt).
#include <string>

namespace archangel::test {

inline std::string source_dir() { return ARCHANGEL_SOURCE_DIR; }
inline std::string library_dir() { return std::string(ARCHANGEL_SOURCE_DIR) + "/behaviours/library"; }
inline std::string cli_path() { return ARCHANGEL_CLI; }

}  // namespace archangel::test
