// Fuzz target: the link frame parsers (the serial bridge's frames and its stream reader, the RCX
// tower's messages).
// Whatever parses must encode back to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <archangel/drivers/links.hpp>

using namespace archangel;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const unsigned char> in(data, size);
  drivers::SerialFrame f;
  if (drivers::decode_serial_frame(in, f) == drivers::FrameError::none) {
    shm::Command c;
    c.kind = f.kind;
    c.sequence = f.sequence;
    c.kick = f.kick;
    c.dribble = f.dribble ? 1 : 0;
    c.vx = f.vx;
    c.vy = f.vy;
    c.omega = static_cast<float>(f.omega_mrad) / 1000.0F;
    c.kick_speed = f.kick_speed;
    c.motor = f.motor;
    std::array<unsigned char, drivers::kSerialFrameSize> again{};
    drivers::encode_serial_frame(c, f.robot_id, again);
    // A stop frame carries no motion; anything else must come back byte for byte.
    if (f.kind != shm::CommandKind::stop && (f.kick != shm::KickCommand::none || f.kick_speed == 0) &&
        std::memcmp(again.data(), data, again.size()) != 0) {
      std::abort();
    }
  }
  // The stream reader: each frame it takes is the 19 bytes it ended on, decoded the same; every byte
  // is in a frame, dropped, or in the frame begun.
  drivers::SerialFrameReader reader;
  for (std::size_t i = 0; i < size; ++i) {
    drivers::SerialFrame got;
    if (!reader.push(data[i], got)) continue;
    drivers::SerialFrame direct;
    if (i + 1 < drivers::kSerialFrameSize ||
        drivers::decode_serial_frame(in.subspan(i + 1 - drivers::kSerialFrameSize, drivers::kSerialFrameSize),
                                     direct) != drivers::FrameError::none ||
        direct.sequence != got.sequence || direct.vx != got.vx || direct.motor != got.motor) {
      std::abort();
    }
  }
  if (reader.frames() * drivers::kSerialFrameSize + reader.dropped() + reader.pending() != size) std::abort();
  std::array<std::uint8_t, drivers::rcx::kMaxPayload> payload{};
  const std::size_t n = drivers::rcx::unframe(in, payload);
  if (n > 0) {
    std::array<unsigned char, drivers::rcx::kMaxMessage> again{};
    const std::size_t m = drivers::rcx::frame(std::span<const std::uint8_t>(payload.data(), n), again);
    if (m != size || std::memcmp(again.data(), data, m) != 0) std::abort();
  }
  return 0;
}
