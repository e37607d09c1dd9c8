#pragma once
// Flattening: a checked behaviour set → the flat table (table.hpp). Positions and tests that are
// the same computation are stored once, so a cycle evaluates each of them at most once.
#include <optional>

#include <archangel/config/diagnostics.hpp>

#include "archangel/behaviours/ast.hpp"
#include "archangel/behaviours/check.hpp"
#include "archangel/behaviours/table.hpp"

namespace archangel::behaviours {

// Runs check() and, when it found no error, flattens the set. `check_out` receives the checker's
// result (statistics, resolution) when given.
[[nodiscard]] std::optional<Table> compile(const BehaviourSet& set, config::Diagnostics& diags,
                                           const CheckOptions& options = {}, CheckResult* check_out = nullptr);

}  // namespace archangel::behaviours
