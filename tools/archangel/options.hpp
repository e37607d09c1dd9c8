#pragma once
// Checks of option values whose messages a user can read: CLI11's own PositiveNumber prints the
// whole range of a double, and an unsigned option takes "-5" as 2^64 - 5.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <exception>
#include <string>

namespace archangel::cli {

// A finite number of seconds greater than 0.
inline CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          std::size_t used = 0;
          const double parsed = std::stod(s, &used);
          if (used == s.size() && std::isfinite(parsed) && parsed > 0) return {};
        } catch (const std::exception&) {
        }
        return "'" + s + "' is not a number of seconds greater than 0";
      },
      "POSITIVE");
}

// A whole number 0 ... 2^64 - 1, digits only (seeds, counts).
inline CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        unsigned long long v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (!s.empty() && ec == std::errc{} && end == s.data() + s.size()) return {};
        return "'" + s + "' is not a whole number from 0 to 18446744073709551615";
      },
      "");
}

}  // namespace archangel::cli
