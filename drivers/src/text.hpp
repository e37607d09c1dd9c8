#pragma once
// Texts of drivers/ (internal): in the fixed-size messages other processes read, and counts said.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace archangel::drivers::detail {

// `s` into `out`, cut to fit and always terminated.
template <std::size_t N>
void copy_text(std::array<char, N>& out, std::string_view s) noexcept {
  const std::size_t n = std::min(s.size(), N - 1);
  std::memcpy(out.data(), s.data(), n);
  out[n] = '\0';
}

// "1 lap", "2 laps", "0 laps".
inline std::string count(std::uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace archangel::drivers::detail
