// Wire encoders of the robot links: pure functions into caller-owned buffers; and the decoders of
// what the simulators say back.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "archangel/drivers/links.hpp"

namespace archangel::drivers {

namespace {

// The few pieces of the protobuf wire format a grSim_Packet needs.
class ProtoWriter {
 public:
  explicit ProtoWriter(unsigned char* p) noexcept : p_(p), begin_(p) {}
  void varint(std::uint64_t v) noexcept {
    while (v >= 0x80) {
      *p_++ = static_cast<unsigned char>(v | 0x80);
      v >>= 7;
    }
    *p_++ = static_cast<unsigned char>(v);
  }
  void tag(std::uint32_t field, std::uint32_t wire) noexcept { varint((field << 3) | wire); }
  void uint_field(std::uint32_t field, std::uint64_t v) noexcept {
    tag(field, 0);
    varint(v);
  }
  void float_field(std::uint32_t field, float v) noexcept {
    tag(field, 5);
    const auto bits = std::bit_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i) *p_++ = static_cast<unsigned char>(bits >> (8 * i));
  }
  void double_field(std::uint32_t field, double v) noexcept {
    tag(field, 1);
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) *p_++ = static_cast<unsigned char>(bits >> (8 * i));
  }
  void bytes_field(std::uint32_t field, const unsigned char* data, std::size_t n) noexcept {
    tag(field, 2);
    varint(n);
    std::memcpy(p_, data, n);
    p_ += n;
  }
  [[nodiscard]] std::size_t size() const noexcept { return static_cast<std::size_t>(p_ - begin_); }

 private:
  unsigned char* p_;
  unsigned char* begin_;
};

float finite_or_zero(float v) noexcept { return std::isfinite(v) ? v : 0.0F; }

template <typename T>
T saturate(float v) noexcept {
  if (!std::isfinite(v)) return 0;
  const float lo = static_cast<float>(std::numeric_limits<T>::min());
  const float hi = static_cast<float>(std::numeric_limits<T>::max());
  return static_cast<T>(std::lround(std::clamp(v, lo, hi)));
}

void put16(unsigned char* p, std::uint16_t v) noexcept {
  p[0] = static_cast<unsigned char>(v);
  p[1] = static_cast<unsigned char>(v >> 8);
}
std::uint16_t get16(const unsigned char* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

}  // namespace

// ---- grSim ---------------------------------------------------------------------------------------

std::size_t encode_grsim(const shm::Command& c, shm::Team team, std::uint32_t id,
                         std::span<unsigned char, kGrSimPacketMax> out) noexcept {
  const bool moving = c.kind != shm::CommandKind::stop;
  float kick_x = 0;
  float kick_z = 0;
  const float kick = moving ? finite_or_zero(c.kick_speed) * 1e-3F : 0.0F;
  if (c.kick == shm::KickCommand::flat) {
    kick_x = kick;
  } else if (c.kick == shm::KickCommand::chip) {
    kick_x = kick * 0.70710678F;
    kick_z = kick * 0.70710678F;
  }
  unsigned char robot[40];
  ProtoWriter r(robot);
  r.uint_field(1, id);
  r.float_field(2, std::max(kick_x, 0.0F));
  r.float_field(3, std::max(kick_z, 0.0F));
  r.float_field(4, moving ? finite_or_zero(c.vx) * 1e-3F : 0.0F);
  r.float_field(5, moving ? finite_or_zero(c.vy) * 1e-3F : 0.0F);
  r.float_field(6, moving ? finite_or_zero(c.omega) : 0.0F);
  r.uint_field(7, moving && c.dribble != 0 ? 1 : 0);
  r.uint_field(8, 0);  // wheelsspeed: grSim turns the body velocities into wheel speeds

  unsigned char commands[56];
  ProtoWriter m(commands);
  m.double_field(1, static_cast<double>(c.created_ns) * 1e-9);
  m.uint_field(2, team == shm::Team::yellow ? 1 : 0);
  m.bytes_field(3, robot, r.size());

  ProtoWriter p(out.data());
  p.bytes_field(1, commands, m.size());
  return p.size();
}

// ---- SSL simulation protocol ------------------------------------------------------------------------

std::size_t encode_ssl_sim(const shm::Command& c, std::uint32_t id,
                           std::span<unsigned char, kSslSimPacketMax> out) noexcept {
  const bool moving = c.kind != shm::CommandKind::stop;
  unsigned char local[15];  // MoveLocalVelocity: three floats
  ProtoWriter l(local);
  l.float_field(1, moving ? finite_or_zero(c.vx) * 1e-3F : 0.0F);
  l.float_field(2, moving ? finite_or_zero(c.vy) * 1e-3F : 0.0F);
  l.float_field(3, moving ? finite_or_zero(c.omega) : 0.0F);
  unsigned char move[17];  // RobotMoveCommand: local_velocity
  ProtoWriter m(move);
  m.bytes_field(2, local, l.size());

  const bool kicks = moving && c.kick != shm::KickCommand::none;
  unsigned char robot[44];
  ProtoWriter r(robot);
  r.uint_field(1, id);
  r.bytes_field(2, move, m.size());
  r.float_field(3, kicks ? std::max(finite_or_zero(c.kick_speed) * 1e-3F, 0.0F) : 0.0F);
  r.float_field(4, kicks && c.kick == shm::KickCommand::chip ? 45.0F : 0.0F);
  r.float_field(5, moving && c.dribble != 0 ? kSslSimDribblerRpm : 0.0F);

  ProtoWriter p(out.data());
  p.bytes_field(1, robot, r.size());
  return p.size();
}

// What the simulators say back: a proto2 reader for a RobotControlResponse's messages and grSim's
// Robots_Status, into fixed storage (the SSL simulation link reads on its sender thread).
namespace {

class ProtoReader {
 public:
  explicit ProtoReader(const unsigned char* begin) noexcept : begin_(begin) {}
  struct Field {
    std::uint32_t number = 0;
    std::uint32_t wire = 0;
    std::uint64_t varint = 0;            // wire type 0
    const unsigned char* data = nullptr;  // wire type 2: the bytes, `varint` of them
  };
  // The fields of the message in [p, end) in turn, each to `on(field)`; groups are skipped
  // (protobuf keeps them as unknown fields). False with error() on the first malformed byte.
  // `depth`: how deep the message is nested (0: the datagram's), which protobuf limits with its
  // groups to 100.
  template <typename On>
  bool message(const unsigned char* p, const unsigned char* end, int depth, On&& on) noexcept {
    while (p < end) {
      Field f;
      if (!field(p, end, f, depth)) return false;
      if (!on(f)) return false;
    }
    return true;
  }
  bool fail(AnswerError e, const unsigned char* at) noexcept {
    if (error_.error == AnswerError::none) error_ = {e, static_cast<std::size_t>(at - begin_)};
    return false;
  }
  [[nodiscard]] AnswerDecode error() const noexcept { return error_; }

 private:
  static constexpr int kMaxDepth = 100;  // protobuf's default recursion limit
  bool varint(const unsigned char*& p, const unsigned char* end, std::uint64_t& v, int max_bytes) noexcept {
    const unsigned char* at = p;
    v = 0;
    for (int i = 0; i < max_bytes; ++i) {
      if (p == end) return fail(AnswerError::truncated, at);
      const unsigned char b = *p++;
      v |= static_cast<std::uint64_t>(b & 0x7FU) << (7 * i);
      if ((b & 0x80U) == 0) return true;
    }
    return fail(AnswerError::bad_varint, at);
  }
  // One field at p (a group's fields inside it at `depth`); p moves past it.
  bool field(const unsigned char*& p, const unsigned char* end, Field& f, int depth) noexcept {
    const unsigned char* at = p;
    std::uint64_t tag = 0;
    if (!varint(p, end, tag, 5)) return false;
    tag &= 0xFFFF'FFFFU;
    f.number = static_cast<std::uint32_t>(tag >> 3);
    f.wire = static_cast<std::uint32_t>(tag & 7U);
    if (f.number == 0) return fail(AnswerError::bad_field_number, at);
    switch (f.wire) {
      case 0:
        return varint(p, end, f.varint, 10);
      case 1:
      case 5: {
        const std::size_t n = f.wire == 1 ? 8 : 4;
        if (static_cast<std::size_t>(end - p) < n) return fail(AnswerError::truncated, p);
        p += n;
        return true;
      }
      case 2: {  // a length is at most 5 bytes, as protobuf reads it (below 2 GiB)
        const unsigned char* length_at = p;
        if (!varint(p, end, f.varint, 5)) {
          if (error_.error == AnswerError::bad_varint) error_.error = AnswerError::bad_length;
          return false;
        }
        if (f.varint > static_cast<std::uint64_t>(end - p)) return fail(AnswerError::bad_length, length_at);
        f.data = p;
        p += f.varint;
        return true;
      }
      case 3: {  // a group: its fields up to the end-group tag of the same number
        if (depth >= kMaxDepth) return fail(AnswerError::too_deep, at);
        for (;;) {
          if (p == end) return fail(AnswerError::truncated, p);
          const unsigned char* inner_at = p;
          std::uint64_t inner = 0;
          if (!varint(p, end, inner, 5)) return false;
          inner &= 0xFFFF'FFFFU;
          if ((inner & 7U) == 4) {
            if ((inner >> 3) != f.number) return fail(AnswerError::bad_wire_type, inner_at);
            return true;
          }
          p = inner_at;
          Field g;
          if (!field(p, end, g, depth + 1)) return false;
        }
      }
      default:  // 4 (an end-group tag outside its group), 6, 7
        return fail(AnswerError::bad_wire_type, at);
    }
  }
  const unsigned char* begin_;
  AnswerDecode error_;
};

template <std::size_t N>
void keep_text(const ProtoReader::Field& f, std::array<char, N>& out, std::size_t& size) noexcept {
  size = static_cast<std::size_t>(f.varint);
  std::memcpy(out.data(), f.data, std::min(size, N));
}

}  // namespace

const char* answer_error_name(AnswerError e) noexcept {
  switch (e) {
    case AnswerError::none: return "none";
    case AnswerError::truncated: return "truncated";
    case AnswerError::bad_varint: return "a varint longer than 10 bytes";
    case AnswerError::bad_length: return "a length past the end";
    case AnswerError::bad_wire_type: return "a wire type out of place";
    case AnswerError::bad_field_number: return "field number 0";
    case AnswerError::missing_id: return "a robot's feedback without its id";
    case AnswerError::too_deep: return "groups nested more than 100 deep";
    case AnswerError::missing_field: return "a robot's status without one of its fields";
  }
  return "?";
}

AnswerDecode decode_ssl_sim_answer(std::span<const unsigned char> in, std::uint32_t id, SslSimAnswer& out) noexcept {
  out = SslSimAnswer{};
  const unsigned char* begin = in.data();
  const unsigned char* end = begin + in.size();
  ProtoReader r(begin);
  const bool ok = r.message(begin, end, 0, [&](const ProtoReader::Field& f) {
    if (f.wire != 2 || (f.number != 1 && f.number != 2)) return true;  // not the protocol's: skipped
    const unsigned char* sub_end = f.data + f.varint;
    if (f.number == 1) {  // SimulatorError: the first one is kept
      const bool first = out.errors++ == 0;
      return r.message(f.data, sub_end, 1, [&](const ProtoReader::Field& e) {
        if (first && e.wire == 2 && e.number == 1) keep_text(e, out.code, out.code_size);
        if (first && e.wire == 2 && e.number == 2) keep_text(e, out.message, out.message_size);
        return true;
      });
    }
    bool has_id = false;  // RobotFeedback: id is required
    std::uint32_t robot = 0;
    bool contact = false;
    if (!r.message(f.data, sub_end, 1, [&](const ProtoReader::Field& b) {
          if (b.wire == 0 && b.number == 1) {
            has_id = true;
            robot = static_cast<std::uint32_t>(b.varint);
          }
          if (b.wire == 0 && b.number == 2) contact = b.varint != 0;
          return true;
        })) {
      return false;
    }
    if (!has_id) return r.fail(AnswerError::missing_id, f.data);
    if (robot == id) {
      out.feedback = true;
      out.ball_contact = contact;
    }
    return true;
  });
  return ok ? AnswerDecode{} : r.error();
}

AnswerDecode decode_grsim_status(std::span<const unsigned char> in, GrSimStatus& out) noexcept {
  out = GrSimStatus{};
  const unsigned char* begin = in.data();
  ProtoReader r(begin);
  const bool ok = r.message(begin, begin + in.size(), 0, [&](const ProtoReader::Field& f) {
    if (f.wire != 2 || f.number != 1) return true;  // not the protocol's: skipped
    GrSimRobotStatus st;
    unsigned seen = 0;  // bit per required field
    if (!r.message(f.data, f.data + f.varint, 1, [&](const ProtoReader::Field& b) {
          if (b.wire != 0 || b.number < 1 || b.number > 4) return true;
          seen |= 1U << (b.number - 1);
          if (b.number == 1) st.robot_id = static_cast<std::int32_t>(static_cast<std::uint32_t>(b.varint));
          if (b.number == 2) st.infrared = b.varint != 0;
          if (b.number == 3) st.flat_kick = b.varint != 0;
          if (b.number == 4) st.chip_kick = b.varint != 0;
          return true;
        })) {
      return false;
    }
    if (seen != 0xFU) return r.fail(AnswerError::missing_field, f.data);
    if (out.count < out.robots.size()) out.robots[out.count] = st;
    ++out.count;
    return true;
  });
  return ok ? AnswerDecode{} : r.error();
}

std::string printable(std::span<const char> kept, std::size_t whole) {
  std::string s;
  for (std::size_t i = 0; i < kept.size() && i < whole; ++i) {
    const char c = kept[i];
    s += c >= 0x20 && c < 0x7F ? c : '?';
  }
  if (whole > kept.size()) s += " (cut)";
  return s;
}

// ---- serial bridge -----------------------------------------------------------------------------------

std::uint8_t crc8(std::span<const unsigned char> bytes) noexcept {
  std::uint8_t crc = 0;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = static_cast<std::uint8_t>((crc & 0x80) != 0 ? (crc << 1) ^ 0x07 : crc << 1);
  }
  return crc;
}

void encode_serial_frame(const shm::Command& c, std::uint8_t robot_id,
                         std::span<unsigned char, kSerialFrameSize> out) noexcept {
  const bool stop = c.kind == shm::CommandKind::stop;
  out[0] = kSerialSync;
  out[1] = static_cast<unsigned char>(kSerialFrameSize - 3);
  out[2] = robot_id;
  out[3] = static_cast<unsigned char>(c.sequence);
  out[4] = static_cast<unsigned char>(c.kind);
  out[5] = static_cast<unsigned char>((stop ? 0 : static_cast<unsigned>(c.kick) & 0x3U) |
                                      (!stop && c.dribble != 0 ? 0x4U : 0U));
  put16(&out[6], static_cast<std::uint16_t>(stop ? 0 : saturate<std::int16_t>(c.vx)));
  put16(&out[8], static_cast<std::uint16_t>(stop ? 0 : saturate<std::int16_t>(c.vy)));
  put16(&out[10], static_cast<std::uint16_t>(stop ? 0 : saturate<std::int16_t>(c.omega * 1000.0F)));
  put16(&out[12], stop || c.kick == shm::KickCommand::none ? 0 : saturate<std::uint16_t>(c.kick_speed));
  for (std::size_t i = 0; i < 4; ++i) {
    out[14 + i] = static_cast<unsigned char>(stop ? 0 : std::clamp<std::int8_t>(c.motor[i], -7, 7));
  }
  out[18] = crc8(std::span<const unsigned char>(&out[1], 17));
}

const char* frame_error_name(FrameError e) noexcept {
  switch (e) {
    case FrameError::none: return "ok";
    case FrameError::short_input: return "shorter than a frame";
    case FrameError::bad_sync: return "no sync byte 0xA5";
    case FrameError::bad_length: return "wrong payload length";
    case FrameError::bad_crc: return "CRC mismatch";
    case FrameError::bad_field: return "a field out of range";
  }
  return "?";
}

FrameError decode_serial_frame(std::span<const unsigned char> in, SerialFrame& out) noexcept {
  if (in.size() < kSerialFrameSize) return FrameError::short_input;
  if (in[0] != kSerialSync) return FrameError::bad_sync;
  if (in[1] != kSerialFrameSize - 3) return FrameError::bad_length;
  if (crc8(in.subspan(1, 17)) != in[18]) return FrameError::bad_crc;
  if (in[4] > 2 || (in[5] & 0x3) == 3 || (in[5] & ~0x7) != 0) return FrameError::bad_field;
  SerialFrame f;
  f.robot_id = in[2];
  f.sequence = in[3];
  f.kind = static_cast<shm::CommandKind>(in[4]);
  f.kick = static_cast<shm::KickCommand>(in[5] & 0x3);
  f.dribble = (in[5] & 0x4) != 0;
  f.vx = static_cast<std::int16_t>(get16(&in[6]));
  f.vy = static_cast<std::int16_t>(get16(&in[8]));
  f.omega_mrad = static_cast<std::int16_t>(get16(&in[10]));
  f.kick_speed = get16(&in[12]);
  for (std::size_t i = 0; i < 4; ++i) {
    f.motor[i] = static_cast<std::int8_t>(in[14 + i]);
    if (f.motor[i] < -7 || f.motor[i] > 7) return FrameError::bad_field;
  }
  out = f;
  return FrameError::none;
}

bool SerialFrameReader::push(unsigned char byte, SerialFrame& out) noexcept {
  if (have_ == 0 && byte != kSerialSync) {
    ++dropped_;
    return false;
  }
  buf_[have_++] = byte;
  if (have_ == 2 && buf_[1] != kSerialFrameSize - 3) drop_to_next_sync();
  if (have_ < kSerialFrameSize) return false;
  if (decode_serial_frame(buf_, out) == FrameError::none) {
    have_ = 0;
    ++frames_;
    return true;
  }
  drop_to_next_sync();
  return false;
}

// Drops the byte that began the frame and every byte up to the next sync byte; again while what
// is left cannot begin a frame (its length byte is wrong).
void SerialFrameReader::drop_to_next_sync() noexcept {
  while (have_ > 0) {
    std::size_t k = 1;
    while (k < have_ && buf_[k] != kSerialSync) ++k;
    std::copy(buf_.begin() + static_cast<std::ptrdiff_t>(k), buf_.begin() + static_cast<std::ptrdiff_t>(have_),
              buf_.begin());
    have_ -= k;
    dropped_ += k;
    if (have_ < 2 || buf_[1] == kSerialFrameSize - 3) return;
  }
}

// ---- Power Functions -----------------------------------------------------------------------

namespace pf {

std::uint8_t pwm_nibble(int level, bool brake) noexcept {
  level = std::clamp(level, -7, 7);
  if (level == 0) return brake ? 8 : 0;
  if (level > 0) return static_cast<std::uint8_t>(level);
  return static_cast<std::uint8_t>(16 + level);  // -7 -> 9 ... -1 -> 15
}

std::uint16_t combo_pwm(std::uint8_t channel, std::uint8_t nibble_a, std::uint8_t nibble_b) noexcept {
  const auto n1 = static_cast<std::uint8_t>(0x4 | (channel & 0x3));  // address 0, escape 1
  const auto n2 = static_cast<std::uint8_t>(nibble_b & 0xF);
  const auto n3 = static_cast<std::uint8_t>(nibble_a & 0xF);
  const auto lrc = static_cast<std::uint8_t>(0xF ^ n1 ^ n2 ^ n3);
  return static_cast<std::uint16_t>((n1 << 12) | (n2 << 8) | (n3 << 4) | lrc);
}

bool lrc_ok(std::uint16_t w) noexcept {
  return ((0xF ^ (w >> 12) ^ (w >> 8) ^ (w >> 4)) & 0xF) == (w & 0xF);
}

std::uint32_t worst_transmission_us(std::uint8_t channel, std::size_t repeats) noexcept {
  std::array<std::uint32_t, kMaxTimings> t{};
  const std::size_t n = transmission_timings(0xFFFF, channel, repeats, t);
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += t[i];
  return sum + kStartStopSpaceUs;  // the stop bit's space before anything else may start
}

std::size_t message_timings(std::uint16_t word, std::span<std::uint32_t> out) noexcept {
  if (out.size() < kTimingsPerMessage) return 0;
  std::size_t n = 0;
  out[n++] = kMarkUs;
  out[n++] = kStartStopSpaceUs;
  for (int bit = 15; bit >= 0; --bit) {  // most significant bit first
    out[n++] = kMarkUs;
    out[n++] = ((word >> bit) & 1) != 0 ? kHighSpaceUs : kLowSpaceUs;
  }
  out[n++] = kMarkUs;  // stop bit's mark; its space is the gap to whatever follows
  return n;
}

std::size_t transmission_timings(std::uint16_t word, std::uint8_t channel, std::size_t repeats,
                                 std::span<std::uint32_t, kMaxTimings> out) noexcept {
  repeats = std::clamp<std::size_t>(repeats, 1, kMaxRepeats);
  const std::uint32_t ch = (channel & 0x3U) + 1;
  const std::uint32_t gaps_tm[4] = {5, 5, 6 + 2 * ch, 6 + 2 * ch};
  std::size_t n = 0;
  for (std::size_t k = 0; k < repeats; ++k) {
    const std::size_t start = n;
    n += message_timings(word, std::span<std::uint32_t>(out).subspan(n));
    if (k + 1 == repeats) break;
    std::uint32_t length = 0;
    for (std::size_t i = start; i < n; ++i) length += out[i];
    out[n++] = gaps_tm[k] * kMaxMessageUs - length;
  }
  return n;
}

}  // namespace pf

// ---- RCX ------------------------------------------------------------------------------------------

namespace rcx {

std::size_t frame(std::span<const std::uint8_t> payload, std::span<unsigned char, kMaxMessage> out) noexcept {
  if (payload.empty() || payload.size() > kMaxPayload) return 0;
  std::size_t n = 0;
  out[n++] = 0x55;
  out[n++] = 0xFF;
  out[n++] = 0x00;
  std::uint8_t sum = 0;
  for (std::uint8_t b : payload) {
    out[n++] = b;
    out[n++] = static_cast<unsigned char>(~b);
    sum = static_cast<std::uint8_t>(sum + b);
  }
  out[n++] = sum;
  out[n++] = static_cast<unsigned char>(~sum);
  return n;
}

std::size_t unframe(std::span<const unsigned char> in, std::span<std::uint8_t, kMaxPayload> payload) noexcept {
  if (in.size() < 7 || in[0] != 0x55 || in[1] != 0xFF || in[2] != 0x00 || (in.size() - 3) % 2 != 0) return 0;
  const std::size_t pairs = (in.size() - 3) / 2;
  if (pairs - 1 > kMaxPayload) return 0;
  std::uint8_t sum = 0;
  for (std::size_t i = 0; i < pairs; ++i) {
    const unsigned char b = in[3 + 2 * i];
    if (static_cast<unsigned char>(~b) != in[4 + 2 * i]) return 0;
    if (i + 1 < pairs) {
      payload[i] = b;
      sum = static_cast<std::uint8_t>(sum + b);
    } else if (b != sum) {
      return 0;
    }
  }
  return pairs - 1;
}

std::size_t motor_messages(const std::array<std::int8_t, 3>& levels, const std::array<std::int8_t, 3>& now, bool known,
                           Toggle& toggle, std::span<unsigned char, kMaxMotorBytes> out) noexcept {
  std::size_t n = 0;
  const auto emit = [&](std::uint8_t opcode, std::initializer_list<std::uint8_t> args) {
    // Consecutive messages with the same opcode alternate bit 3, so the RCX does not take the
    // second for a repetition of the first.
    if (opcode == toggle.last_opcode) toggle.bit ^= 0x08;
    toggle.last_opcode = opcode;
    std::uint8_t payload[kMaxPayload];
    std::size_t k = 0;
    payload[k++] = static_cast<std::uint8_t>(opcode | toggle.bit);
    for (std::uint8_t a : args) payload[k++] = a;
    n += frame(std::span<const std::uint8_t>(payload, k), std::span<unsigned char, kMaxMessage>(&out[n], kMaxMessage));
  };
  std::uint8_t forward = 0, reverse = 0, on = 0, off = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const int l = std::clamp<int>(levels[i], -7, 7);
    const int was = std::clamp<int>(now[i], -7, 7);
    const auto bit = static_cast<std::uint8_t>(1U << i);
    if (l == 0) {
      if (!known || was != 0) off |= bit;
      continue;
    }
    if (!known || (l > 0) != (was > 0) || was == 0) (l > 0 ? forward : reverse) |= bit;
    if (!known || was == 0) on |= bit;
    if (!known || std::abs(l) != std::abs(was)) emit(kSetPower, {bit, 2, static_cast<std::uint8_t>(std::abs(l))});
  }
  if (forward != 0) emit(kSetDirection, {static_cast<std::uint8_t>(0x80 | forward)});
  if (reverse != 0) emit(kSetDirection, {reverse});
  if (on != 0) emit(kSetOnOff, {static_cast<std::uint8_t>(0x80 | on)});
  if (off != 0) emit(kSetOnOff, {static_cast<std::uint8_t>(0x40 | off)});
  return n;
}

}  // namespace rcx

}  // namespace archangel::drivers
