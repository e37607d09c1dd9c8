// The source revision the binary is built from (tools/revision.cmake writes the header at every
// build): alone in this file, so a new commit recompiles only this.
#include "archangel_revision.hpp"
#include "commands.hpp"

namespace archangel::cli {

const char* version_line() noexcept { return "archangel " ARCHANGEL_VERSION " (" ARCHANGEL_REVISION ")"; }

}  // namespace archangel::cli
