#pragma once
// Readable dumps of a flat table: a stable, diffable text form and JSON. Both list every array in
// index order, so two tables dump the same exactly when they are equal.
#include <cstdint>
#include <iosfwd>
#include <string>

#include "archangel/behaviours/table.hpp"

namespace archangel::behaviours {

void dump_text(std::ostream& out, const Table& table);
[[nodiscard]] std::string dump_json(const Table& table);  // pretty-printed, two-space indent
// A hash (a table's source hash, a command stream's) as the dumps and the tools show it: 16 hex digits.
[[nodiscard]] std::string hex64(std::uint64_t v);

}  // namespace archangel::behaviours
