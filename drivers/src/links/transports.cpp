// Link transports: UDP to grSim and to the SSL simulation protocol's simulator (reading its answers),
// grSim's robot status, termios serial (bridge and RCX tower), LIRC for Power Functions.
#include <fcntl.h>
#include <linux/lirc.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <archangel/rt/clock.hpp>
#include <archangel/rt/posix.hpp>

#include "archangel/drivers/links.hpp"

namespace archangel::drivers {

namespace {

struct BaudEntry {
  std::uint32_t baud;
  speed_t code;
};
constexpr BaudEntry kBauds[] = {
    {50, B50},           {75, B75},           {110, B110},         {134, B134},         {150, B150},
    {200, B200},         {300, B300},         {600, B600},         {1200, B1200},       {1800, B1800},
    {2400, B2400},       {4800, B4800},       {9600, B9600},       {19200, B19200},     {38400, B38400},
    {57600, B57600},     {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000},
    {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000}, {4000000, B4000000},
};

bool baud_code(std::uint32_t baud, speed_t& out) noexcept {
  for (const auto& e : kBauds) {
    if (e.baud == baud) {
      out = e.code;
      return true;
    }
  }
  return false;
}

}  // namespace

bool supported_baud(std::uint32_t baud) noexcept {
  speed_t unused{};
  return baud_code(baud, unused);
}

bool LinkTransport::reopen_due() noexcept {
  const std::int64_t now = rt::monotonic_ns();
  if (now < next_reopen_ns_) return false;
  next_reopen_ns_ = now + kReopenIntervalNs;
  return true;
}

// ---- SerialPort -------------------------------------------------------------------------------------

SerialPort::~SerialPort() { close(); }

void SerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::open() noexcept {
  close();
  speed_t speed{};
  if (!baud_code(s_.baud, speed)) return fail(Stage::baud, EINVAL);
  const int fd = ::open(s_.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(Stage::open, errno);
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(Stage::not_a_tty, err);
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB | PARODD);
  if (s_.odd_parity) tio.c_cflag |= PARENB | PARODD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(Stage::configure, err);
  }
  fd_ = fd;
  stage_ = Stage::none;
  return true;
}

bool SerialPort::fail(Stage stage, int err) noexcept {
  stage_ = stage;
  last_errno_ = err;
  return false;
}

std::string SerialPort::error() const {
  switch (stage_) {
    case Stage::none: return "";
    case Stage::baud: return s_.device + ": unsupported baud rate " + std::to_string(s_.baud);
    case Stage::open: return rt::errno_message("cannot open serial device " + s_.device, last_errno_.load());
    case Stage::not_a_tty: return rt::errno_message(s_.device + " is not a serial device (tcgetattr)", last_errno_.load());
    case Stage::configure: return rt::errno_message("cannot configure " + s_.device + " (tcsetattr)", last_errno_.load());
  }
  return "";
}

rt::WriteStatus SerialPort::write_all(const unsigned char* bytes, std::size_t size) noexcept {
  if (fd_ < 0) return rt::WriteStatus::failed;
  std::size_t done = 0;
  const std::int64_t deadline = rt::monotonic_ns() + s_.write_timeout_ns;
  bool discarded = false;
  while (done < size) {
    const ssize_t n = ::write(fd_, bytes + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) {
      last_errno_ = errno;
      return rt::WriteStatus::failed;
    }
    if (s_.discard_stale && !discarded && ::tcflush(fd_, TCOFLUSH) == 0) {
      // The far end has not read what the buffer holds: older commands, the start of this one
      // with them. It gets this one whole, next, when it reads again.
      discarded = true;
      done = 0;
      discards_.store(discards_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      continue;
    }
    const std::int64_t left = deadline - rt::monotonic_ns();
    if (left <= 0) break;
    pollfd p{fd_, POLLOUT, 0};
    (void)::poll(&p, 1, static_cast<int>((left + 999'999) / 1'000'000));
    if ((p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
      last_errno_ = EIO;
      return rt::WriteStatus::failed;
    }
  }
  if (done == size) return rt::WriteStatus::ok;
  last_errno_ = EAGAIN;
  return done == 0 ? rt::WriteStatus::would_block : rt::WriteStatus::failed;
}

// ---- grSim and the SSL simulation protocol -----------------------------------------------------------

UdpLinkTransport::UdpLinkTransport(const char* protocol, const UdpEndpoint& to, shm::Team team, std::uint32_t id)
    : team_(team), id_(id), socket_(to) {
  describe_ = std::string(protocol) + " " + to.address + ":" + std::to_string(to.port) + " " +
              (team == shm::Team::blue ? "blue " : "yellow ") + std::to_string(id);
}

rt::WriteStatus UdpLinkTransport::send(const unsigned char* bytes, std::size_t size) noexcept {
  if (socket_.send(bytes, size)) return rt::WriteStatus::ok;
  count_failure();
  return errno == EAGAIN || errno == ENOBUFS ? rt::WriteStatus::would_block : rt::WriteStatus::failed;
}

namespace {
void bump(std::atomic<std::uint64_t>& n) noexcept { n.store(n.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }

// A datagram of `size` bytes that is not the `message` it should be ("an answer", "a datagram"):
// over `capacity`, too long; else where its decoding went wrong.
std::string refused(const char* what, const char* message, std::size_t size, std::size_t capacity,
                    const AnswerDecode& d) {
  if (size > capacity) return std::string(what) + " longer than " + std::to_string(capacity) + " bytes, dropped";
  return std::string(what) + " that is not a " + message + " (" + std::to_string(size) + " bytes; byte " +
         std::to_string(d.offset) + ": " + answer_error_name(d.error) + "), dropped";
}
}  // namespace

void SslSimTransport::read_answers() noexcept {
  UdpSender& s = socket();
  for (int k = 0; k < kAnswersPerWrite; ++k) {
    const UdpReceiver::Datagram d = s.receive_now(answer_.data(), answer_.size());
    if (!d.ready) return;
    if (d.from != s.to_address() || d.from_port != s.to_port()) {
      bump(foreign_);
      continue;
    }
    bump(answers_);
    const AnswerDecode r = d.truncated ? AnswerDecode{AnswerError::bad_length, answer_.size()}
                                       : decode_ssl_sim_answer({answer_.data(), d.size}, id_, decoded_);
    if (r.error != AnswerError::none) {
      bump(malformed_);
    } else {
      errors_.store(errors_.load(std::memory_order_relaxed) + decoded_.errors, std::memory_order_relaxed);
      if (decoded_.feedback) contact_.store(decoded_.ball_contact ? BallContact::yes : BallContact::no, std::memory_order_relaxed);
    }
    if ((r.error != AnswerError::none || decoded_.errors > 0) && !news_full_.load(std::memory_order_acquire)) {
      news_.malformed = r;
      news_.size = d.truncated ? answer_.size() + 1 : d.size;
      if (r.error == AnswerError::none) news_.answer = decoded_;
      news_full_.store(true, std::memory_order_release);
    }
  }
}

LinkAnswers SslSimTransport::answers() const noexcept {
  LinkAnswers a;
  a.answers_back = true;
  a.answers = answers_.load(std::memory_order_relaxed);
  a.errors = errors_.load(std::memory_order_relaxed);
  a.malformed = malformed_.load(std::memory_order_relaxed);
  a.foreign = foreign_.load(std::memory_order_relaxed);
  a.ball_contact = contact_.load(std::memory_order_relaxed);
  return a;
}

std::string SslSimTransport::take_news() {
  if (!news_full_.load(std::memory_order_acquire)) return "";
  std::string out;
  if (news_.malformed.error != AnswerError::none) {
    out = refused("an answer", "RobotControlResponse", news_.size, kSslSimAnswerMax, news_.malformed);
  } else {
    const SslSimAnswer& a = news_.answer;
    out = "error " + (a.code_size > 0 ? printable(a.code, a.code_size) : std::string("(no code)"));
    if (a.message_size > 0) out += ": " + printable(a.message, a.message_size);
    if (a.errors > 1) out += " (and " + std::to_string(a.errors - 1) + " more in the same answer)";
  }
  news_full_.store(false, std::memory_order_release);
  return out;
}

GrSimStatusReceiver::GrSimStatusReceiver(std::uint16_t port, const std::string& grsim_address)
    : rx_(UdpEndpoint{"0.0.0.0", port, "0.0.0.0"}) {
  if (!parse_ipv4(grsim_address, grsim_)) throw std::runtime_error("grSim's address " + grsim_address + " is not IPv4");
}

void GrSimStatusReceiver::poll() {
  for (int k = 0; k < kPerPoll; ++k) {
    const UdpReceiver::Datagram d = rx_.receive(buffer_.data(), buffer_.size(), 0);
    if (!d.ready) return;
    if (d.from != grsim_) {
      ++foreign_;
      continue;
    }
    ++datagrams_;
    const AnswerDecode r = d.truncated ? AnswerDecode{AnswerError::bad_length, buffer_.size()}
                                       : decode_grsim_status({buffer_.data(), d.size}, status_);
    if (r.error != AnswerError::none) {
      ++malformed_;
      if (!said_malformed_) {
        said_malformed_ = true;
        news_ = refused("a datagram", "Robots_Status", d.truncated ? buffer_.size() + 1 : d.size, buffer_.size(), r);
      }
      continue;
    }
    for (std::size_t i = 0; i < status_.count && i < status_.robots.size(); ++i) {
      const GrSimRobotStatus& st = status_.robots[i];
      if (st.robot_id < 0 || static_cast<std::size_t>(st.robot_id) >= robots_.size()) continue;
      Robot& robot = robots_[static_cast<std::size_t>(st.robot_id)];
      ++robot.messages;
      robot.said = true;
      robot.infrared = st.infrared;
      if (st.flat_kick) ++robot.flat_kicks;
      if (st.chip_kick) ++robot.chip_kicks;
    }
  }
}

const GrSimStatusReceiver::Robot& GrSimStatusReceiver::robot(std::uint32_t id) const noexcept {
  static const Robot kNone{};
  return id < robots_.size() ? robots_[id] : kNone;
}

std::string GrSimStatusReceiver::take_news() { return std::exchange(news_, std::string()); }

// ---- serial bridge -----------------------------------------------------------------------------------

namespace {

std::string baud_problem(const std::string& device, std::uint32_t baud) {
  return supported_baud(baud) ? "" : "serial link " + device + ": unsupported baud rate " + std::to_string(baud);
}

}  // namespace

SerialBridgeTransport::SerialBridgeTransport(const std::string& device, std::uint32_t baud, std::uint8_t robot_id)
    : port_(SerialSettings{.device = device, .baud = baud, .write_timeout_ns = 5'000'000, .discard_stale = true}),
      id_(robot_id) {
  if (const std::string problem = baud_problem(device, baud); !problem.empty()) throw std::runtime_error(problem);
  describe_ = "serial " + device + " @" + std::to_string(baud) + " id " + std::to_string(robot_id);
  (void)port_.open();  // a missing device is reported by error() and retried from write()
}

rt::WriteStatus SerialBridgeTransport::write(const shm::Command& command) noexcept {
  if (!port_.is_open() && !(reopen_due() && port_.open())) {
    count_failure();
    return rt::WriteStatus::failed;
  }
  std::array<unsigned char, kSerialFrameSize> frame{};
  encode_serial_frame(command, id_, frame);
  const rt::WriteStatus s = port_.write_all(frame.data(), frame.size());
  if (s == rt::WriteStatus::failed) {
    count_failure();
    if (port_.last_errno() != EAGAIN) port_.close();  // gone (unplugged): reopen later
  }
  return s;
}

namespace {

std::int64_t serial_airtime_ns(std::uint32_t baud) noexcept {
  // 10 bits a byte (start, 8 data, stop).
  return baud == 0 ? 0 : static_cast<std::int64_t>(kSerialFrameSize) * 10 * 1'000'000'000LL / baud;
}

}  // namespace

std::int64_t SerialBridgeTransport::airtime_ns() const noexcept { return serial_airtime_ns(port_.settings().baud); }

// ---- Power Functions over LIRC ------------------------------------------------------------------

namespace {

std::string pf_channel_problem(const std::string& device, std::uint32_t channel, bool four_motors) {
  if (channel <= 3 && !(four_motors && channel > 2)) return "";
  return "Power Functions link " + device + ": channel " + std::to_string(channel + 1) +
         (four_motors ? " (and the next, for the second receiver of a four-motor robot)" : "") +
         " is not one of the protocol's channels 1..4";
}

}  // namespace

PowerFunctionsTransport::PowerFunctionsTransport(const std::string& device, std::uint8_t channel, bool four_motors,
                                                 std::size_t repeats)
    : device_(device), channel_(channel), four_(four_motors), repeats_(std::clamp<std::size_t>(repeats, 1, pf::kMaxRepeats)) {
  if (const std::string problem = pf_channel_problem(device, channel, four_motors); !problem.empty()) {
    throw std::runtime_error(problem);
  }
  describe_ = "Power Functions " + device + " channel " + std::to_string(channel + 1) +
              (four_motors ? "+" + std::to_string(channel + 2) : "");
  (void)open();
}

PowerFunctionsTransport::~PowerFunctionsTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool PowerFunctionsTransport::open() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = ::open(device_.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) return fail(Stage::open, errno);
  std::uint32_t features = 0;
  std::uint32_t mode = LIRC_MODE_PULSE;
  std::uint32_t carrier = pf::kCarrierHz;
  bool ok = false;
  if (::ioctl(fd_, LIRC_GET_FEATURES, &features) != 0) {
    fail(Stage::not_lirc, errno);
  } else if ((features & LIRC_CAN_SEND_PULSE) == 0) {
    fail(Stage::cannot_send, 0);
  } else if (::ioctl(fd_, LIRC_SET_SEND_MODE, &mode) != 0) {
    fail(Stage::mode, errno);
  } else if ((features & LIRC_CAN_SET_SEND_CARRIER) != 0 && ::ioctl(fd_, LIRC_SET_SEND_CARRIER, &carrier) != 0) {
    fail(Stage::carrier, errno);
  } else {
    stage_ = Stage::none;
    ok = true;
  }
  if (!ok) {
    ::close(fd_);
    fd_ = -1;
  }
  return ok;
}

bool PowerFunctionsTransport::fail(Stage stage, int err) noexcept {
  stage_ = stage;
  errno_ = err;
  return false;
}

std::string PowerFunctionsTransport::error() const {
  switch (stage_) {
    case Stage::none: return "";
    case Stage::open: return rt::errno_message("cannot open LIRC device " + device_, errno_.load());
    case Stage::not_lirc: return rt::errno_message(device_ + " is not a LIRC device (LIRC_GET_FEATURES)", errno_.load());
    case Stage::cannot_send: return device_ + " is a LIRC device that cannot send pulses (no LIRC_CAN_SEND_PULSE)";
    case Stage::mode: return rt::errno_message(device_ + ": cannot select LIRC_MODE_PULSE", errno_.load());
    case Stage::carrier: return rt::errno_message(device_ + ": cannot set the 38 kHz carrier", errno_.load());
    case Stage::write: return rt::errno_message(device_ + ": write failed", errno_.load());
  }
  return "";
}

rt::WriteStatus PowerFunctionsTransport::send(std::uint16_t word, std::uint8_t channel) noexcept {
  const std::size_t n = pf::transmission_timings(word, channel, repeats_, timings_);
  const auto bytes = static_cast<ssize_t>(n * sizeof(std::uint32_t));
  for (;;) {
    const ssize_t w = ::write(fd_, timings_.data(), static_cast<std::size_t>(bytes));
    if (w == bytes) return rt::WriteStatus::ok;  // LIRC returns once the signal has been sent
    if (w < 0 && errno == EINTR) continue;
    fail(Stage::write, w < 0 ? errno : EIO);
    return rt::WriteStatus::failed;
  }
}

rt::WriteStatus PowerFunctionsTransport::write(const shm::Command& c) noexcept {
  if (fd_ < 0 && !(reopen_due() && open())) {
    count_failure();
    return rt::WriteStatus::failed;
  }
  const bool stop = c.kind == shm::CommandKind::stop;
  const auto nib = [&](std::size_t m) { return pf::pwm_nibble(stop ? 0 : c.motor[m], stop); };
  rt::WriteStatus s = send(pf::combo_pwm(channel_, nib(0), nib(1)), channel_);
  if (s == rt::WriteStatus::ok && four_) {
    s = send(pf::combo_pwm(static_cast<std::uint8_t>(channel_ + 1), nib(2), nib(3)), static_cast<std::uint8_t>(channel_ + 1));
  }
  if (s != rt::WriteStatus::ok) {
    count_failure();
    ::close(fd_);
    fd_ = -1;
  }
  return s;
}

namespace {

std::int64_t pf_airtime_ns(std::uint8_t channel, bool four_motors, std::size_t repeats) noexcept {
  std::int64_t us = pf::worst_transmission_us(channel, repeats);
  if (four_motors) us += pf::worst_transmission_us(static_cast<std::uint8_t>(channel + 1), repeats);
  return us * 1000;
}

}  // namespace

std::int64_t PowerFunctionsTransport::airtime_ns() const noexcept { return pf_airtime_ns(channel_, four_, repeats_); }

// ---- RCX tower -----------------------------------------------------------------------------------

RcxTransport::RcxTransport(const std::string& device)
    : port_(SerialSettings{.device = device, .baud = rcx::kBaud, .odd_parity = true, .write_timeout_ns = 400'000'000}) {
  // 2400 baud 8O1 carries about 218 bytes a second: a full motor update (~75 bytes) takes about
  // 350 ms, so the write timeout is generous and only changes are sent.
  describe_ = "RCX tower " + device;
  (void)port_.open();
}

rt::WriteStatus RcxTransport::write(const shm::Command& c) noexcept {
  if (!port_.is_open() && !(reopen_due() && port_.open())) {
    count_failure();
    known_ = false;
    return rt::WriteStatus::failed;
  }
  const bool stop = c.kind == shm::CommandKind::stop;
  const std::array<std::int8_t, 3> levels{stop ? std::int8_t{0} : c.motor[0], stop ? std::int8_t{0} : c.motor[1],
                                          stop ? std::int8_t{0} : c.motor[2]};
  // A keep-alive or a stop repeats the whole state, in case a message was lost on the way.
  const bool full = !known_ || c.kind != shm::CommandKind::velocity;
  const std::size_t n = rcx::motor_messages(levels, now_, !full, toggle_, buffer_);
  if (n == 0) return rt::WriteStatus::ok;
  const rt::WriteStatus s = port_.write_all(buffer_.data(), n);
  if (s == rt::WriteStatus::ok) {
    now_ = levels;
    known_ = true;
  } else {
    known_ = false;
    count_failure();
    if (s == rt::WriteStatus::failed && port_.last_errno() != EAGAIN) port_.close();
  }
  return s;
}

namespace {

std::int64_t rcx_airtime_ns() noexcept {
  // A full update (every motor changed), 11 bits a byte (start, 8 data, odd parity, stop).
  std::array<unsigned char, rcx::kMaxMotorBytes> scratch{};
  rcx::Toggle toggle;
  const std::size_t n = rcx::motor_messages({7, -7, 7}, {0, 0, 0}, false, toggle, scratch);
  return static_cast<std::int64_t>(n) * 11 * 1'000'000'000LL / rcx::kBaud;
}

}  // namespace

std::int64_t RcxTransport::airtime_ns() const noexcept { return rcx_airtime_ns(); }

// ---- factory -------------------------------------------------------------------------------------

std::string link_problem(const config::RobotConfig& robot, const config::RobotKindConfig& kind) {
  const auto& l = robot.link;
  switch (l.type) {
    case config::LinkType::serial:
      if (robot.id > 255) return "robot '" + robot.name + "': a serial bridge id is 0..255";
      return baud_problem(l.device, l.baud);
    case config::LinkType::power_functions:
      return pf_channel_problem(l.device, l.channel, kind.drive == config::Drive::holonomic);
    case config::LinkType::grsim:
    case config::LinkType::ssl_sim:
    case config::LinkType::rcx:
    case config::LinkType::sim:
    case config::LinkType::none:
      return "";
  }
  return "";
}

std::vector<std::string> link_receivers(const config::RobotConfig& robot, const config::RobotKindConfig& kind) {
  const auto& l = robot.link;
  // One device under two names (a symbolic link of /dev/serial/by-id, say) is one device.
  std::error_code ec;
  const auto resolved = std::filesystem::canonical(l.device, ec);
  const std::string device = ec ? l.device : resolved.string();
  switch (l.type) {
    case config::LinkType::serial: return {"serial bridge " + device + " id " + std::to_string(robot.id)};
    case config::LinkType::power_functions: {
      std::vector<std::string> out{"Power Functions " + device + " channel " + std::to_string(l.channel + 1)};
      if (kind.drive == config::Drive::holonomic) {
        out.push_back("Power Functions " + device + " channel " + std::to_string(l.channel + 2));
      }
      return out;
    }
    case config::LinkType::rcx: return {"RCX tower " + device};
    case config::LinkType::grsim:
    case config::LinkType::ssl_sim:
    case config::LinkType::sim:
    case config::LinkType::none: return {};
  }
  return {};
}

std::int64_t link_airtime_ns(const config::RobotConfig& robot, const config::RobotKindConfig& kind) noexcept {
  const auto& l = robot.link;
  switch (l.type) {
    case config::LinkType::serial: return serial_airtime_ns(l.baud);
    case config::LinkType::power_functions:
      return pf_airtime_ns(static_cast<std::uint8_t>(l.channel), kind.drive == config::Drive::holonomic, 1);
    case config::LinkType::rcx: return rcx_airtime_ns();
    case config::LinkType::grsim:
    case config::LinkType::ssl_sim:
    case config::LinkType::sim:
    case config::LinkType::none: return 0;
  }
  return 0;
}

std::unique_ptr<LinkTransport> make_link_transport(const config::RobotConfig& robot,
                                                   const config::RobotKindConfig& kind) {
  if (const std::string problem = link_problem(robot, kind); !problem.empty()) throw std::runtime_error(problem);
  const auto& l = robot.link;
  switch (l.type) {
    case config::LinkType::grsim:
      return std::make_unique<GrSimTransport>(UdpEndpoint{l.address, l.port, "0.0.0.0"}, robot.team, robot.id);
    case config::LinkType::ssl_sim: {
      const std::uint16_t team_port = robot.team == shm::Team::blue ? kSslSimBluePort : kSslSimYellowPort;
      return std::make_unique<SslSimTransport>(UdpEndpoint{l.address, l.port_set ? l.port : team_port, "0.0.0.0"},
                                               robot.team, robot.id);
    }
    case config::LinkType::serial:
      return std::make_unique<SerialBridgeTransport>(l.device, l.baud, static_cast<std::uint8_t>(robot.id));
    case config::LinkType::power_functions:
      return std::make_unique<PowerFunctionsTransport>(l.device, l.channel, kind.drive == config::Drive::holonomic);
    case config::LinkType::rcx:
      return std::make_unique<RcxTransport>(l.device);
    case config::LinkType::sim:
    case config::LinkType::none:
      break;
  }
  throw std::runtime_error("robot '" + robot.name + "': its <link> type has no hardware transport");
}

}  // namespace archangel::drivers
