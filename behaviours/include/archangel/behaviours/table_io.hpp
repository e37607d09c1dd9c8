#pragma once
// The table file format (version 1). All integers little-endian, floats IEEE-754 binary32.
//
//   offset size  field
//   0      8     magic "ARCHTBL\0"
//   8      4     format version (1)
//   12     4     byte-order mark 0x01020304 (reads as 0x04030201 on a foreign-endian writer)
//   16     8     source hash (FNV-1a 64 over the behaviour files, in set order)
//   24     8     payload size in bytes
//   32     4     CRC-32 (IEEE) of the whole file with these four bytes taken as zero
//   36     4     section count
//   40     ...   payload: sections in a fixed order, each
//                  u32 tag (four ASCII letters), u32 element count, u32 element size (0: variable),
//                  then the elements; variable-size elements are u32 length + bytes.
//
// A table file is untrusted input: the loader checks the magic, version, byte order, sizes, CRC,
// every section's tag, count and element size, then validate()s every index before returning.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "archangel/behaviours/table.hpp"

namespace archangel::behaviours {

inline constexpr std::uint32_t kTableFormatVersion = 1;
inline constexpr std::size_t kTableHeaderBytes = 40;

[[nodiscard]] std::vector<std::uint8_t> serialize(const Table& table);
// Returns the table, or nothing with `error` saying what is wrong and where (byte offset).
[[nodiscard]] std::optional<Table> deserialize(std::span<const std::uint8_t> bytes, std::string& error);

// True when `bytes` start with the table magic (lets tools accept XML or a table file).
[[nodiscard]] bool looks_like_table(std::span<const std::uint8_t> bytes) noexcept;
// True when the file at `path` starts with the table magic (false when it cannot be read: the
// caller then reads it as XML and reports what is wrong there).
[[nodiscard]] bool is_table_file(const std::string& path);

// File helpers: errors are "path: what".
[[nodiscard]] bool write_table_file(const std::string& path, const Table& table, std::string& error);
[[nodiscard]] std::optional<Table> read_table_file(const std::string& path, std::string& error);

// CRC-32 (IEEE 802.3); pass the previous result to continue over several pieces.
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t previous = 0) noexcept;

}  // namespace archangel::behaviours
