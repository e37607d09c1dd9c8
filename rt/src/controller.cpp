#include "archangel/rt/controller.hpp"

namespace archangel::rt {

Controller::Controller(const behaviours::Table& table, std::int64_t vision_timeout_ns, std::int64_t actuation_delay_ns)
    : table_(table), vision_timeout_ns_(vision_timeout_ns), actuation_delay_ns_(actuation_delay_ns) {}

std::size_t Controller::add_robot(std::string name, const behaviours::RobotContext& ctx,
                                  const behaviours::MotionParams& mp, const CommandGenerator& generator) {
  robots_.push_back(std::make_unique<RobotClient>(std::move(name), table_, ctx, mp, generator));
  return robots_.size() - 1;
}

CycleOutcome Controller::cycle(const shm::WorldFrame* frame, std::int64_t now_ns) noexcept {
  cycles_.store(cycles_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  CycleOutcome outcome;
  if (frame != nullptr) outcome.frame_age_ns = now_ns - frame->capture_time_ns;
  outcome.stale = frame == nullptr || outcome.frame_age_ns > vision_timeout_ns_;
  if (outcome.stale) stale_cycles_.store(stale_cycles_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    RobotClient& r = *robots_[i];
    if (outcome.stale) {
      // Safe stop. The engine does not run: nothing it knows is current.
      r.generator->stop(r.command);
      r.motion = {};
      r.stopped = 1;
    } else {
      behaviours::step(table_, r.context, *frame, now_ns, r.engine, r.decision);
      const float lookahead = static_cast<float>(outcome.frame_age_ns + actuation_delay_ns_) * 1e-9F;
      r.motion = behaviours::plan_motion(r.motion_params, r.decision.intent, *frame, r.context.team, r.context.id,
                                         &r.planner, lookahead);
      r.generator->generate(r.decision.intent, r.motion, r.command);
      r.stopped = 0;
    }
    r.command.sequence = ++r.sequence;
    r.command.created_ns = now_ns;
    r.command.robot = static_cast<std::uint16_t>(i);
  }
  return outcome;
}

}  // namespace archangel::rt
