// Fuzz target: the recording reader. Whatever it keeps must be exactly the input's intact frames.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <archangel/drivers/recording.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::drivers;
  const Recording r = parse_recording(std::span<const unsigned char>(data, size), "fuzz.rec");
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    const std::size_t at = kRecordingHeaderBytes + k * kRecordBytes + 4;
    if (at + sizeof(r.frames[k]) > size || std::memcmp(data + at, &r.frames[k], sizeof(r.frames[k])) != 0) std::abort();
  }
  if (r.error.empty() && size != kRecordingHeaderBytes + r.frames.size() * kRecordBytes) std::abort();
  return 0;
}
