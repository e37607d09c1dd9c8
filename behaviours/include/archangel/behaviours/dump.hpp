#pragma once
// Readable dumps of a flat table: a stable, diffable text form and JSON. Both list every array in
// index order, so two tables dump the same exactly when they are equal.
#include <iosfwd>
#include <string>

#include "archangel/behaviours/table.hpp"

namespace archangel::behaviours {

void dump_text(std::ostream& out, const Table& table);
[[nodiscard]] std::string dump_json(const Table& table);  // pretty-printed, two-space indent

}  // namespace archangel::behaviours
