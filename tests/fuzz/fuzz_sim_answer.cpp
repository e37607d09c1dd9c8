// Fuzz target: the readers of what the simulators say back to the links, held to protobuf's own
// parser of the same bytes: whatever one takes the other takes, with the same contents. The SSL
// simulation protocol's answers (decode_ssl_sim_answer: the errors' count, the first one's code and
// message, the feedback for a robot) and grSim's robot status (decode_grsim_status).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include <archangel/drivers/links.hpp>

#include "grsim_packet.pb.h"
#include "ssl_simulation_robot_control.pb.h"

using namespace archangel;

namespace {

bool same_text(const std::string& whole, const char* kept, std::size_t capacity, std::size_t size) {
  return whole.size() == size && std::memcmp(whole.data(), kept, std::min(size, capacity)) == 0;
}

// grSim's Robots_Status: the same robots, in order, with the same flags.
void check_grsim_status(const std::uint8_t* data, std::size_t size) {
  drivers::GrSimStatus ours;
  const drivers::AnswerDecode d = drivers::decode_grsim_status({data, size}, ours);
  if (d.error != drivers::AnswerError::none && d.offset > size) std::abort();
  archangel::grsim::Robots_Status theirs;
  const bool parsed = theirs.ParsePartialFromArray(data, static_cast<int>(size)) && theirs.IsInitialized();
  if (parsed != (d.error == drivers::AnswerError::none)) std::abort();
  if (!parsed) return;
  if (static_cast<int>(ours.count) != theirs.robots_status_size()) std::abort();
  for (std::size_t i = 0; i < ours.count && i < ours.robots.size(); ++i) {
    const auto& t = theirs.robots_status(static_cast<int>(i));
    const auto& o = ours.robots[i];
    if (o.robot_id != t.robot_id() || o.infrared != t.infrared() || o.flat_kick != t.flat_kick() ||
        o.chip_kick != t.chip_kick()) {
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check_grsim_status(data, size);
  // The robot asked about: the first byte, so that inputs find both its feedback and others'.
  const std::uint32_t id = size > 0 ? data[0] % 8 : 0;
  const std::span<const unsigned char> in(data, size);
  drivers::SslSimAnswer ours;
  const drivers::AnswerDecode d = drivers::decode_ssl_sim_answer(in, id, ours);
  if (d.error != drivers::AnswerError::none && d.offset > size) std::abort();
  (void)drivers::printable(ours.code, ours.code_size);
  (void)drivers::printable(ours.message, ours.message_size);

  archangel::sslsim::RobotControlResponse theirs;
  // ParseFromArray without its log line for a missing required field.
  const bool parsed = theirs.ParsePartialFromArray(data, static_cast<int>(size)) && theirs.IsInitialized();
  if (parsed != (d.error == drivers::AnswerError::none)) std::abort();
  if (!parsed) return 0;
  if (static_cast<int>(ours.errors) != theirs.errors_size()) std::abort();
  if (theirs.errors_size() > 0) {
    const auto& e = theirs.errors(0);
    if (!same_text(e.code(), ours.code.data(), ours.code.size(), ours.code_size)) std::abort();
    if (!same_text(e.message(), ours.message.data(), ours.message.size(), ours.message_size)) std::abort();
  }
  bool feedback = false;
  bool contact = false;
  for (const auto& f : theirs.feedback()) {
    if (f.id() != id) continue;
    feedback = true;
    contact = f.dribbler_ball_contact();
  }
  if (feedback != ours.feedback || contact != ours.ball_contact) std::abort();
  return 0;
}
