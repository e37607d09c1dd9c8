#pragma once
// Checks of option values whose messages a user can read: CLI11's own PositiveNumber prints the
// whole range of a double, and an unsigned option takes "-5" as 2^64 - 5.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <exception>
#include <string>

namespace archangel::cli {

// A number of seconds greater than 0 and at most `at_most` (by default about 31 years: the
// nanoseconds of any such duration fit the monotonic clock's 64 bits).
inline CLI::Validator positive_seconds(double at_most = 1e9) {
  return CLI::Validator(
      [at_most](std::string& s) -> std::string {
        try {
          std::size_t used = 0;
          const double parsed = std::stod(s, &used);
          if (used == s.size() && std::isfinite(parsed) && parsed > 0 && parsed <= at_most) return {};
        } catch (const std::exception&) {
        }
        char limit[32];
        std::snprintf(limit, sizeof limit, "%.0f", at_most);
        return "'" + s + "' is not a number of seconds greater than 0 and at most " + limit;
      },
      "POSITIVE");
}

// An existing directory (CLI11's ExistingDirectory says the same in its own words).
inline CLI::Validator existing_directory() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::error_code ec;
        if (std::filesystem::is_directory(s, ec)) return {};
        return "'" + s + "' is not a directory" + (std::filesystem::exists(s, ec) ? "" : " (no such file or directory)");
      },
      "DIR");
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
