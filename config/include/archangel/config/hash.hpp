#pragma once
// FNV-1a, 64 bit: the source hashes that name a behaviour set and a configuration (in tables,
// recordings and the daemon's status). Not cryptographic: it tells versions apart.
#include <cstdint>
#include <string_view>

namespace archangel::config {

[[nodiscard]] constexpr std::uint64_t fnv1a64(std::string_view data,
                                              std::uint64_t seed = 14695981039346656037ull) noexcept {
  std::uint64_t h = seed;
  for (const char c : data) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// Folds one file's content into a set's hash: order matters, as it can change the set's meaning.
[[nodiscard]] constexpr std::uint64_t fold_file_hash(std::uint64_t set, std::uint64_t file) noexcept {
  char bytes[8] = {};
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((file >> (8 * i)) & 0xFF);
  return fnv1a64(std::string_view(bytes, 8), set);
}

}  // namespace archangel::config
