#pragma once
// Texts in the fixed-size messages other processes read (internal to drivers/).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <string_view>

namespace archangel::drivers::detail {

// `s` into `out`, cut to fit and always terminated.
template <std::size_t N>
void copy_text(std::array<char, N>& out, std::string_view s) noexcept {
  const std::size_t n = std::min(s.size(), N - 1);
  std::memcpy(out.data(), s.data(), n);
  out[n] = '\0';
}

}  // namespace archangel::drivers::detail
