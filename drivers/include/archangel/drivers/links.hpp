#pragma once
// Robot links (DESIGN.md data flow, the last hop): a wire encoder per protocol and the transport
// that carries it. Encoders are pure functions into caller-owned buffers (no allocation, usable
// from the sender threads and from tests); transports implement rt::Transport.
//
//   grSim            grSim_Packet (the project's grsim_packet.proto, proto2 wire format written by
//                    hand so the sender allocates nothing) over UDP, one packet per command
//   SSL simulation   RobotControl of the SSL simulation protocol (the project's
//                    ssl_simulation_robot_control.proto, written by hand like grSim's) over UDP,
//                    the port of the robot's team (grSim and the ER-Force simulator take it); the
//                    simulator's answers (RobotControlResponse) read back without waiting
//   serial bridge    a small framed protocol (below) over a termios tty at a configured baud
//   Power Functions  the LEGO Power Functions RC protocol v1.20 (Combo PWM mode), as pulse/space
//                    timings for a Linux LIRC device (/dev/lircN, LIRC_MODE_PULSE, 38 kHz)
//   RCX              LEGO RCX IR tower messages (0x55 0xFF 0x00, each byte and its complement,
//                    checksum and its complement) over the tower's tty at 2400 baud 8O1
//
// A transport whose device is missing or fails is not fatal to anyone else: it reports the error
// once (error()), counts failed writes and tries to open its device again at most once a second
// from its sender thread; the other robots keep running.
//
// Threading: construct on the start-up thread (opens the device); write() on the one sender thread
// that serves the robot; error()/describe() from any thread while no write runs (start-up, end);
// answers() from any thread, take_news() from one other thread, at any time.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <archangel/config/system.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/rt/ports.hpp>
#include <archangel/shm/capacities.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::drivers {

// ---- grSim ---------------------------------------------------------------------------------------

// Bytes a grSim_Packet with one robot command takes at most.
inline constexpr std::size_t kGrSimPacketMax = 64;

// Encodes `c` as a grSim_Packet for robot `id` of `team`: veltangent = vx, velnormal = vy (m/s),
// velangular = omega (rad/s), a flat kick as kickspeedx, a chip at 45 degrees split into kickspeedx
// and kickspeedz (m/s), spinner = dribble; stop and keep-alive as velocity commands (stop: zero).
// Returns the size written into `out`.
[[nodiscard]] std::size_t encode_grsim(const shm::Command& c, shm::Team team, std::uint32_t id,
                                       std::span<unsigned char, kGrSimPacketMax> out) noexcept;

// ---- SSL simulation protocol ------------------------------------------------------------------------

// Bytes a RobotControl with one robot command takes at most.
inline constexpr std::size_t kSslSimPacketMax = 48;
// The dribbler speed sent while a command dribbles (the protocol's rpm; grSim only asks for > 0).
inline constexpr float kSslSimDribblerRpm = 1000;
// The simulator's robot-control ports, by team (ssl-simulation-protocol).
inline constexpr std::uint16_t kSslSimBluePort = 10301;
inline constexpr std::uint16_t kSslSimYellowPort = 10302;

// Encodes `c` as a RobotControl for robot `id`: a local velocity (forward = vx, left = vy in m/s,
// angular = omega in rad/s), a flat kick at angle 0 and a chip at 45 degrees with the kick speed
// (m/s), kSslSimDribblerRpm while it dribbles; a stop as zero velocity, no kick, no dribbler.
// Returns the size written into `out`.
[[nodiscard]] std::size_t encode_ssl_sim(const shm::Command& c, std::uint32_t id,
                                         std::span<unsigned char, kSslSimPacketMax> out) noexcept;

// What the simulator answers a RobotControl with (RobotControlResponse, to the address and port it
// came from): the errors it found in it (SimulatorError: a code and a message) and each robot's
// feedback (RobotFeedback: id, dribbler_ball_contact). Read by hand from the proto2 wire format,
// like the commands are written, so that the sender reads it without allocating.
inline constexpr std::size_t kSslSimAnswerMax = 2048;  // a longer datagram is counted as malformed
struct SslSimAnswer {
  static constexpr std::size_t kCode = 48;
  static constexpr std::size_t kMessage = 160;
  std::uint32_t errors = 0;  // SimulatorError messages in the answer
  // The first error's code and message as sent (not terminated; cut to fit, `*_size` the whole
  // length): text from another program, to be made printable before it is shown (printable()).
  std::array<char, kCode> code{};
  std::array<char, kMessage> message{};
  std::size_t code_size = 0, message_size = 0;
  bool feedback = false;      // the answer has feedback for the robot asked about
  bool ball_contact = false;  // its dribbler_ball_contact (the last, if it has several)
};
enum class AnswerError : std::uint8_t { none, truncated, bad_varint, bad_length, bad_wire_type, bad_field_number,
                                       missing_id, too_deep, missing_field };
[[nodiscard]] const char* answer_error_name(AnswerError e) noexcept;
struct AnswerDecode {
  AnswerError error = AnswerError::none;
  std::size_t offset = 0;  // the byte where it goes wrong
};
// Decodes one RobotControlResponse from `in`, with the feedback of robot `id`, into `out`. As
// protobuf does, fields it does not know (or of another wire type than the protocol's) are skipped,
// groups included (nested with the messages at most 100 deep); a message protobuf would refuse is
// refused, with the byte where it goes wrong (fuzz_sim_answer holds it to protobuf's parser).
[[nodiscard]] AnswerDecode decode_ssl_sim_answer(std::span<const unsigned char> in, std::uint32_t id,
                                                 SslSimAnswer& out) noexcept;
// Text another program sent, cut and shown safely: every byte outside printable ASCII as '?', and
// " (cut)" when `whole` was longer than `kept`. Not on the sender thread (builds a string).
[[nodiscard]] std::string printable(std::span<const char> kept, std::size_t whole);

// What grSim says of a team's robots (Robots_Status, to the address the commands come from at the
// team's status port, only when it changes): whether each touches the ball (infrared) and whether
// it kicked, flat or chipped, since grSim last said.
inline constexpr std::uint16_t kGrSimBlueStatusPort = 30011;
inline constexpr std::uint16_t kGrSimYellowStatusPort = 30012;
struct GrSimRobotStatus {
  std::int32_t robot_id = 0;
  bool infrared = false, flat_kick = false, chip_kick = false;
};
struct GrSimStatus {
  static constexpr std::size_t kKept = 32;  // the robots kept of one message (a team has at most 16)
  std::size_t count = 0;                    // Robot_Status messages in it (the first kKept kept)
  std::array<GrSimRobotStatus, kKept> robots{};
};
// Decodes one Robots_Status from `in` into `out`, read as protobuf reads it (every field of a
// Robot_Status is required); a message protobuf would refuse is refused, with the byte where it
// goes wrong (fuzz_sim_answer holds it to protobuf's parser).
[[nodiscard]] AnswerDecode decode_grsim_status(std::span<const unsigned char> in, GrSimStatus& out) noexcept;

// ---- serial bridge ----------------------------------------------------------------------------------
//
// Frame (19 bytes, little-endian):
//   0     0xA5 sync
//   1     payload length (16)
//   2     robot id
//   3     sequence (low 8 bits of Command::sequence)
//   4     kind: 0 velocity, 1 stop, 2 keep-alive
//   5     flags: bits 0-1 kick (0 none, 1 flat, 2 chip), bit 2 dribbler on
//   6-7   vx  int16 mm/s       8-9  vy int16 mm/s       10-11 omega int16 mrad/s
//   12-13 kick speed uint16 mm/s
//   14-17 motor levels int8 -7..7
//   18    CRC-8 (polynomial 0x07, initial 0x00) of bytes 1..17
// Values outside a field's range are saturated.
inline constexpr std::size_t kSerialFrameSize = 19;
inline constexpr std::uint8_t kSerialSync = 0xA5;

[[nodiscard]] std::uint8_t crc8(std::span<const unsigned char> bytes) noexcept;
void encode_serial_frame(const shm::Command& c, std::uint8_t robot_id,
                         std::span<unsigned char, kSerialFrameSize> out) noexcept;

struct SerialFrame {
  std::uint8_t robot_id = 0;
  std::uint8_t sequence = 0;
  shm::CommandKind kind = shm::CommandKind::stop;
  shm::KickCommand kick = shm::KickCommand::none;
  bool dribble = false;
  std::int16_t vx = 0, vy = 0, omega_mrad = 0;
  std::uint16_t kick_speed = 0;
  std::array<std::int8_t, 4> motor{};
};
enum class FrameError : std::uint8_t { none, short_input, bad_sync, bad_length, bad_crc, bad_field };
[[nodiscard]] const char* frame_error_name(FrameError e) noexcept;
// Decodes one frame at the start of `in` (what the robot's end does; tests and the fuzz target).
[[nodiscard]] FrameError decode_serial_frame(std::span<const unsigned char> in, SerialFrame& out) noexcept;

// The robot end's reading of the byte stream, a byte at a time as a UART gives them (the
// reference for a bridge's firmware; tests and the fuzz target). A frame is taken when a sync
// byte starts 19 bytes whose length, CRC and fields hold. Anything else (a frame cut short by a
// write the write timeout ended, a corrupted byte, line noise) is dropped a byte at a time, up
// to the next sync byte: it costs the frames it touches and no other. Allocates nothing.
class SerialFrameReader {
 public:
  // Takes one byte; true when it completes a frame, which is then in `out`.
  bool push(unsigned char byte, SerialFrame& out) noexcept;
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }  // bytes in no frame
  [[nodiscard]] std::size_t pending() const noexcept { return have_; }      // bytes of a frame begun

 private:
  void drop_to_next_sync() noexcept;
  std::array<unsigned char, kSerialFrameSize> buf_{};
  std::size_t have_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t dropped_ = 0;
};

// ---- LEGO Power Functions -----------------------------------------------------------------------

namespace pf {
inline constexpr std::uint32_t kCarrierHz = 38'000;
// Durations in microseconds of the protocol's cycles at 38 kHz: mark 6 cycles; spaces 10 (low
// bit), 21 (high bit) and 39 (start and stop) cycles.
inline constexpr std::uint32_t kMarkUs = 158;
inline constexpr std::uint32_t kLowSpaceUs = 263;
inline constexpr std::uint32_t kHighSpaceUs = 553;
inline constexpr std::uint32_t kStartStopSpaceUs = 1026;
inline constexpr std::uint32_t kMaxMessageUs = 16'000;  // Tm: the longest message (16 ms)
// Pulse/space values of one message: start (mark, space), 16 bits (mark, space), stop mark. LIRC
// wants an odd count that ends with a pulse; the stop space is the gap before the next message.
inline constexpr std::size_t kTimingsPerMessage = 2 + 16 * 2 + 1;
inline constexpr std::size_t kMaxRepeats = 5;
// Messages and pauses of the longest write: up to 5 messages with the gaps between them.
inline constexpr std::size_t kMaxTimings = kMaxRepeats * (kTimingsPerMessage + 1);

// The PWM nibble of a power level -7..7: 0 float, 1..7 forward steps, 9..15 backward steps 7..1.
// `brake` with level 0 gives 8 (brake then float).
[[nodiscard]] std::uint8_t pwm_nibble(int level, bool brake = false) noexcept;
// The 16-bit Combo PWM message for `channel` (0..3 = channels 1..4), outputs A and B:
// nibble 1 = address 0, escape 1, channel; nibble 2 = output B; nibble 3 = output A;
// LRC = 0xF ^ n1 ^ n2 ^ n3.
[[nodiscard]] std::uint16_t combo_pwm(std::uint8_t channel, std::uint8_t nibble_a, std::uint8_t nibble_b) noexcept;
// Whether a 16-bit word's LRC is right.
[[nodiscard]] bool lrc_ok(std::uint16_t word) noexcept;
// The longest transmission of `repeats` messages on `channel` (every bit high), in microseconds.
[[nodiscard]] std::uint32_t worst_transmission_us(std::uint8_t channel, std::size_t repeats) noexcept;
// One message's pulse/space timings; returns the count written (kTimingsPerMessage).
std::size_t message_timings(std::uint16_t word, std::span<std::uint32_t> out) noexcept;
// `repeats` (1..5) copies of the message as the protocol's transmitter sends them: message k + 1
// starts 5 Tm, 5 Tm, (6 + 2 Ch) Tm and (6 + 2 Ch) Tm after message k (Ch = 1..4, the channel's
// number), the rest of each gap written as one space. (The spec's lead-in of (4 - Ch) Tm before
// the first message is the sender interval's business.) Returns the count written (odd, ends with
// a pulse).
std::size_t transmission_timings(std::uint16_t word, std::uint8_t channel, std::size_t repeats,
                                 std::span<std::uint32_t, kMaxTimings> out) noexcept;
}  // namespace pf

// ---- LEGO RCX IR tower ------------------------------------------------------------------------

namespace rcx {
inline constexpr std::size_t kMaxPayload = 8;
inline constexpr std::size_t kMaxMessage = 3 + 2 * kMaxPayload + 2;
// Opcodes for the motors (RCX firmware direct commands; bit 3 alternates between consecutive
// messages with the same opcode, else the RCX ignores the repetition).
inline constexpr std::uint8_t kSetDirection = 0xE1;  // motors | 0x80 forward, | 0x00 reverse
inline constexpr std::uint8_t kSetPower = 0x13;      // motors, source 2 (constant), power 0..7
inline constexpr std::uint8_t kSetOnOff = 0x21;      // motors | 0x80 on, | 0x40 off (brake), | 0x00 float
inline constexpr std::uint32_t kBaud = 2400;         // 8 data bits, odd parity, 1 stop bit

// Frames `payload` (opcode first, 1..kMaxPayload bytes): 0x55 0xFF 0x00, each byte followed by
// its complement, then the checksum (sum of the payload bytes, mod 256) and its complement.
// Returns the size written, 0 when the payload does not fit.
[[nodiscard]] std::size_t frame(std::span<const std::uint8_t> payload, std::span<unsigned char, kMaxMessage> out) noexcept;
// Checks a framed message and extracts its payload; the size, 0 when malformed.
[[nodiscard]] std::size_t unframe(std::span<const unsigned char> in, std::span<std::uint8_t, kMaxPayload> payload) noexcept;

// The messages that set the RCX's three outputs A, B, C to power levels -7..7 (0: brake), given
// the levels it has now (`known`: false sends everything). Writes framed messages back to back
// into `out`; returns the byte count. `toggle` carries bit 3 and the last opcode between calls.
inline constexpr std::size_t kMaxMotorBytes = 8 * kMaxMessage;
struct Toggle {
  std::uint8_t bit = 0;
  std::uint8_t last_opcode = 0;
};
[[nodiscard]] std::size_t motor_messages(const std::array<std::int8_t, 3>& levels, const std::array<std::int8_t, 3>& now,
                                         bool known, Toggle& toggle,
                                         std::span<unsigned char, kMaxMotorBytes> out) noexcept;
}  // namespace rcx

// ---- transports ---------------------------------------------------------------------------------

// A tty in raw mode: configured baud, 8 data bits, parity none (or odd for the RCX tower), 1 stop.
// Non-blocking writes bounded by a timeout, so a stalled device cannot hold the sender for more
// than that.
struct SerialSettings {
  std::string device;
  std::uint32_t baud = 115200;
  bool odd_parity = false;
  std::int64_t write_timeout_ns = 5'000'000;
  // A write that finds the tty's output buffer full discards what it holds (tcflush) and writes on:
  // for frames that each say the whole command, where what waits there is only older commands.
  // Not for a link that sends only changes (the RCX tower).
  bool discard_stale = false;
};

class SerialPort {
 public:
  explicit SerialPort(SerialSettings s) noexcept : s_(std::move(s)) {}
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();
  // Opens and configures the tty; false with error() set when it cannot.
  bool open() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  void close() noexcept;
  // Writes all of `bytes` within the write timeout: ok, would_block (nothing written: the device
  // takes nothing now) or failed (an error, or a partial write; errno in last_errno()). With
  // discard_stale, a full output buffer is emptied first, once a write, and `bytes` written whole.
  [[nodiscard]] rt::WriteStatus write_all(const unsigned char* bytes, std::size_t size) noexcept;
  // Times a full output buffer was emptied (discard_stale); any thread.
  [[nodiscard]] std::uint64_t discards() const noexcept { return discards_.load(std::memory_order_relaxed); }
  // What went wrong when opening ("" when open). Not on the sender thread (builds a string).
  [[nodiscard]] std::string error() const;
  [[nodiscard]] int last_errno() const noexcept { return last_errno_; }
  [[nodiscard]] const SerialSettings& settings() const noexcept { return s_; }

 private:
  enum class Stage : std::uint8_t { none, baud, open, not_a_tty, configure };
  bool fail(Stage stage, int err) noexcept;
  SerialSettings s_;
  int fd_ = -1;
  // Written by the sender thread, read by error() on another: atomics.
  std::atomic<int> last_errno_{0};
  std::atomic<Stage> stage_{Stage::none};
  std::atomic<std::uint64_t> discards_{0};
};

// Whether `baud` is one termios supports (50 .. 4000000).
[[nodiscard]] bool supported_baud(std::uint32_t baud) noexcept;

// What a link's far end has answered so far: the SSL simulation protocol's simulator answers every
// RobotControl; the other links only send (answers_back false, the rest 0).
enum class BallContact : std::uint8_t { unknown = 0, no = 1, yes = 2 };
struct LinkAnswers {
  bool answers_back = false;    // the link reads what its far end answers
  std::uint64_t answers = 0;    // answers read
  std::uint64_t errors = 0;     // errors they reported (SimulatorError messages)
  std::uint64_t malformed = 0;  // datagrams from the far end that were not an answer (or too long)
  std::uint64_t foreign = 0;    // datagrams to the link's socket from another address or port, dropped
  BallContact ball_contact = BallContact::unknown;  // the newest feedback for the robot
};

// What every link transport offers besides rt::Transport.
class LinkTransport : public rt::Transport {
 public:
  // What the far end has answered (any thread).
  [[nodiscard]] virtual LinkAnswers answers() const noexcept { return {}; }
  // What the far end said last that a person should read, once it is there to take ("error CODE:
  // MESSAGE", "an answer that is not a RobotControlResponse: ..."); "" when nothing came since the
  // last call. Builds a string: one thread other than the sender takes it (the daemon's main thread).
  [[nodiscard]] virtual std::string take_news() { return ""; }
  // The last open error (device missing, not a LIRC device), "" when the device is open. Builds a
  // string: not on the sender thread.
  [[nodiscard]] virtual std::string error() const = 0;
  // Writes that failed (device gone, write error) since start.
  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_.load(std::memory_order_relaxed); }
  // Times the link found its device's buffer full of commands the far end had not read (it stopped
  // reading) and discarded them, so that it gets the newest when it reads again (the serial bridge).
  [[nodiscard]] virtual std::uint64_t stale_discards() const noexcept { return 0; }
  // The longest time one write keeps the link (and its sender thread) busy: the signal's airtime
  // on IR, the bytes' time on a serial line; 0 for UDP. The daemon warns when a sender's robots
  // need more than its interval.
  [[nodiscard]] virtual std::int64_t airtime_ns() const noexcept { return 0; }

 protected:
  // Sender thread (the only writer).
  void count_failure() noexcept { failures_.store(failures_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }
  std::atomic<std::uint64_t> failures_{0};
  std::int64_t next_reopen_ns_ = 0;
  static constexpr std::int64_t kReopenIntervalNs = 1'000'000'000;
  [[nodiscard]] bool reopen_due() noexcept;
};

// A simulator's command input: one datagram per command to robot `id` of `team`, described as
// "<protocol> ADDRESS:PORT blue|yellow ID". A socket has no device to lose: error() is "".
class UdpLinkTransport : public LinkTransport {
 public:
  [[nodiscard]] const char* describe() const noexcept override { return describe_.c_str(); }
  [[nodiscard]] std::string error() const override { return ""; }

 protected:
  UdpLinkTransport(const char* protocol, const UdpEndpoint& to, shm::Team team, std::uint32_t id);
  // Sends one datagram; a failure is counted, and would_block when the socket is only full.
  rt::WriteStatus send(const unsigned char* bytes, std::size_t size) noexcept;
  [[nodiscard]] UdpSender& socket() noexcept { return socket_; }
  shm::Team team_;
  std::uint32_t id_;

 private:
  UdpSender socket_;
  std::string describe_;
};

class GrSimTransport final : public UdpLinkTransport {
 public:
  GrSimTransport(const UdpEndpoint& to, shm::Team team, std::uint32_t id) : UdpLinkTransport("grSim", to, team, id) {}
  rt::WriteStatus write(const shm::Command& command) noexcept override {
    return send(buffer_.data(), encode_grsim(command, team_, id_, buffer_));
  }

 private:
  std::array<unsigned char, kGrSimPacketMax> buffer_{};
};

// The SSL simulation protocol's robot control: one RobotControl datagram per command. After each
// write the sender reads what the simulator has answered since (RobotControlResponse, to the socket
// the commands leave from; from the simulator's address and port only), without waiting: its
// errors and this robot's dribbler contact (answers(), take_news()).
class SslSimTransport final : public UdpLinkTransport {
 public:
  SslSimTransport(const UdpEndpoint& to, shm::Team team, std::uint32_t id)
      : UdpLinkTransport("SSL simulation", to, team, id) {}
  rt::WriteStatus write(const shm::Command& command) noexcept override {
    const rt::WriteStatus s = send(buffer_.data(), encode_ssl_sim(command, id_, buffer_));
    read_answers();
    return s;
  }
  [[nodiscard]] LinkAnswers answers() const noexcept override;
  [[nodiscard]] std::string take_news() override;

 private:
  // Answers read after one write at most: more wait for the next (the socket keeps them).
  static constexpr int kAnswersPerWrite = 4;
  void read_answers() noexcept;
  std::array<unsigned char, kSslSimPacketMax> buffer_{};
  std::array<unsigned char, kSslSimAnswerMax> answer_{};
  SslSimAnswer decoded_;
  // Counters: the sender thread writes, any thread reads.
  std::atomic<std::uint64_t> answers_{0}, errors_{0}, malformed_{0}, foreign_{0};
  std::atomic<BallContact> contact_{BallContact::unknown};
  // What to say: the sender thread fills it while news_full_ is false, then sets it; take_news()
  // reads it while it is true, then clears it (one slot handed between two threads, no lock).
  struct News {
    SslSimAnswer answer;  // an answer with errors (the first one's code and message)
    AnswerDecode malformed;
    std::size_t size = 0;  // a malformed datagram's length; over kSslSimAnswerMax: too long
  };
  News news_;
  std::atomic<bool> news_full_{false};
};

// grSim's robot status for one team (Robots_Status on the team's status port), taken on one thread
// that is not real-time (the daemon's main thread): binds the UDP port on every interface and reads
// the datagrams from grSim's address only (the others are counted and dropped).
class GrSimStatusReceiver {
 public:
  struct Robot {
    std::uint64_t messages = 0;  // statuses of it grSim has sent (one each time it changes)
    std::uint64_t flat_kicks = 0, chip_kicks = 0;
    bool said = false;     // a status of it has come
    bool infrared = false;  // the newest: it touches the ball
  };
  // Throws std::runtime_error when the port cannot be bound (taken, not allowed) or the address is
  // not an IPv4 address.
  GrSimStatusReceiver(std::uint16_t port, const std::string& grsim_address);
  // Takes the datagrams waiting, at most kPerPoll (a flood of them cannot hold the caller: the rest
  // wait for the next call); never waits.
  static constexpr int kPerPoll = 64;
  void poll();
  [[nodiscard]] const Robot& robot(std::uint32_t id) const noexcept;
  [[nodiscard]] std::uint64_t datagrams() const noexcept { return datagrams_; }  // grSim's, read
  [[nodiscard]] std::uint64_t malformed() const noexcept { return malformed_; }
  [[nodiscard]] std::uint64_t foreign() const noexcept { return foreign_; }  // another sender's
  // The first malformed datagram, said once ("" else): its size, the byte and what is wrong.
  [[nodiscard]] std::string take_news();
  [[nodiscard]] std::uint16_t port() const noexcept { return rx_.port(); }

 private:
  UdpReceiver rx_;
  std::uint32_t grsim_ = 0;
  std::array<Robot, capacity::kRobotsPerTeam> robots_{};
  std::array<unsigned char, kSslSimAnswerMax> buffer_{};
  GrSimStatus status_;
  std::uint64_t datagrams_ = 0, malformed_ = 0, foreign_ = 0;
  std::string news_;
  bool said_malformed_ = false;
};

class SerialBridgeTransport final : public LinkTransport {
 public:
  SerialBridgeTransport(const std::string& device, std::uint32_t baud, std::uint8_t robot_id);
  rt::WriteStatus write(const shm::Command& command) noexcept override;
  [[nodiscard]] std::int64_t airtime_ns() const noexcept override;
  [[nodiscard]] const char* describe() const noexcept override { return describe_.c_str(); }
  [[nodiscard]] std::string error() const override { return port_.error(); }
  [[nodiscard]] std::uint64_t stale_discards() const noexcept override { return port_.discards(); }

 private:
  SerialPort port_;
  std::uint8_t id_;
  std::string describe_;
};

// One robot on a LIRC transmitter: Combo PWM on `channel` for motors 0 (output A) and 1 (output B);
// a robot with four motors (a holonomic drive) uses a second receiver on channel + 1 for motors 2
// and 3. Several robots on one transmitter share a sender thread (<link sender="...">), so their
// writes never interleave.
class PowerFunctionsTransport final : public LinkTransport {
 public:
  PowerFunctionsTransport(const std::string& device, std::uint8_t channel, bool four_motors, std::size_t repeats = 1);
  ~PowerFunctionsTransport() override;
  rt::WriteStatus write(const shm::Command& command) noexcept override;
  [[nodiscard]] std::int64_t airtime_ns() const noexcept override;
  [[nodiscard]] const char* describe() const noexcept override { return describe_.c_str(); }
  [[nodiscard]] std::string error() const override;

 private:
  enum class Stage : std::uint8_t { none, open, not_lirc, cannot_send, mode, carrier, write };
  bool open() noexcept;  // the sender thread may call it: builds no strings
  bool fail(Stage stage, int err) noexcept;
  rt::WriteStatus send(std::uint16_t word, std::uint8_t channel) noexcept;
  std::string device_;
  std::uint8_t channel_;
  bool four_;
  std::size_t repeats_;
  int fd_ = -1;
  std::atomic<Stage> stage_{Stage::none};  // sender thread writes, error() reads
  std::atomic<int> errno_{0};
  std::string describe_;
  std::array<std::uint32_t, pf::kMaxTimings> timings_{};
};

class RcxTransport final : public LinkTransport {
 public:
  explicit RcxTransport(const std::string& device);
  rt::WriteStatus write(const shm::Command& command) noexcept override;
  [[nodiscard]] std::int64_t airtime_ns() const noexcept override;
  [[nodiscard]] const char* describe() const noexcept override { return describe_.c_str(); }
  [[nodiscard]] std::string error() const override { return port_.error(); }

 private:
  SerialPort port_;
  std::string describe_;
  std::array<std::int8_t, 3> now_{};
  bool known_ = false;
  rcx::Toggle toggle_;
  std::array<unsigned char, rcx::kMaxMotorBytes> buffer_{};
};

// What keeps a robot's <link> from working with this robot and its kind, whatever the machine: a
// serial bridge id over 255, a baud rate termios does not have, a Power Functions channel the
// protocol has not (a four-motor robot needs two). "" when there is nothing.
[[nodiscard]] std::string link_problem(const config::RobotConfig& robot, const config::RobotKindConfig& kind);
// The receivers a robot's link drives, one text each ("Power Functions /dev/lirc0 channel 2"):
// two robots whose links share one would each get both robots' commands. A serial bridge addresses
// its robot by id; Power Functions by channel (a four-motor robot takes two); an RCX tower has no
// addressing (every RCX in range takes every message); grSim and the simulator by team and id,
// which are the robots' own. The device is named as given when it is not there to resolve.
[[nodiscard]] std::vector<std::string> link_receivers(const config::RobotConfig& robot,
                                                      const config::RobotKindConfig& kind);

// What the transport make_link_transport makes for this robot reports as airtime_ns(), from the
// configuration alone (no device opened).
[[nodiscard]] std::int64_t link_airtime_ns(const config::RobotConfig& robot,
                                           const config::RobotKindConfig& kind) noexcept;

// The transport a robot's <link> names (grsim, serial, power_functions, rcx). Start-up; throws
// std::runtime_error for a configuration it cannot use at all (link_problem, a bad address); a
// missing device is not an exception (see error()).
[[nodiscard]] std::unique_ptr<LinkTransport> make_link_transport(const config::RobotConfig& robot,
                                                                 const config::RobotKindConfig& kind);

}  // namespace archangel::drivers
