// Fuzz target: the SSL simulation link's reader of the simulator's answers (decode_ssl_sim_answer),
// held to protobuf's own parser of the same message: whatever one takes the other takes, with the
// same errors (their count, the first one's code and message) and the same feedback for a robot.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include <archangel/drivers/links.hpp>

#include "ssl_simulation_robot_control.pb.h"

using namespace archangel;

namespace {

bool same_text(const std::string& whole, const char* kept, std::size_t capacity, std::size_t size) {
  return whole.size() == size && std::memcmp(whole.data(), kept, std::min(size, capacity)) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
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
