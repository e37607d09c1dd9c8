#include "archangel/rt/controller.hpp"

#include <algorithm>
#include <limits>
#include <type_traits>

namespace archangel::rt {

Controller::Controller(const behaviours::Table& table, std::int64_t vision_timeout_ns, std::int64_t actuation_delay_ns)
    : table_(&table), vision_timeout_ns_(vision_timeout_ns), actuation_delay_ns_(actuation_delay_ns) {}

Controller::~Controller() {
  delete offered_.exchange(nullptr);
  delete retired_.exchange(nullptr);
}

std::size_t Controller::add_robot(std::string name, const behaviours::RobotContext& ctx,
                                  const behaviours::MotionParams& mp, const CommandGenerator& generator) {
  robots_.push_back(std::make_unique<RobotClient>(std::move(name), *table_, ctx, mp, generator));
  return robots_.size() - 1;
}

namespace {

void bump(std::atomic<std::uint64_t>& counter, std::uint64_t by = 1) noexcept {
  counter.store(counter.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}

template <typename Frame, typename F>
void for_each_object(Frame& f, F&& fn) noexcept {
  fn(f.ball);
  for (auto& o : f.blue) fn(o);
  for (auto& o : f.yellow) fn(o);
  for (auto& o : f.obstacles) fn(o);
}

std::uint64_t implausible(const shm::WorldFrame& f) noexcept {
  std::uint64_t n = 0;
  for_each_object(f, [&n](const shm::ObjectState& o) { n += o.found != 0 && !shm::plausible(o) ? 1 : 0; });
  return n;
}

}  // namespace

bool Controller::offer(std::unique_ptr<BehaviourSwap>& next) noexcept {
  if (!next || next->table == nullptr || next->contexts.size() != robots_.size() ||
      next->engines.size() != robots_.size()) {
    return false;
  }
  if (offered_.load(std::memory_order_acquire) != nullptr || retired_.load(std::memory_order_acquire) != nullptr) {
    return false;
  }
  offered_.store(next.release(), std::memory_order_release);
  return true;
}

std::unique_ptr<BehaviourSwap> Controller::retired() noexcept {
  return std::unique_ptr<BehaviourSwap>(retired_.exchange(nullptr, std::memory_order_acq_rel));
}

static_assert(std::is_nothrow_move_constructible_v<behaviours::EngineState> &&
                  std::is_nothrow_move_assignable_v<behaviours::EngineState>,
              "a swap at a cycle boundary moves engine states: no allocation, no throw");

// Control thread: pointer and vector swaps only (a moved-from vector owns nothing to free).
void Controller::swap_in(BehaviourSwap& next) noexcept {
  std::unique_ptr<const behaviours::Table> incoming = std::move(next.table);
  next.table = std::move(owned_table_);  // the old table if this controller owned it, else null
  owned_table_ = std::move(incoming);
  table_ = owned_table_.get();
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    std::swap(robots_[i]->context, next.contexts[i]);
    std::swap(robots_[i]->engine, next.engines[i]);
  }
  generation_.store(generation_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

CycleOutcome Controller::cycle(const shm::WorldFrame* frame, std::int64_t now_ns) noexcept {
  if (BehaviourSwap* next = offered_.load(std::memory_order_acquire);
      next != nullptr && retired_.load(std::memory_order_acquire) == nullptr) {
    swap_in(*next);
    retired_.store(next, std::memory_order_release);  // before offered_ is cleared: offer() waits for retired()
    offered_.store(nullptr, std::memory_order_release);
  }
  bump(cycles_);
  now_ns = std::max({now_ns, last_now_ns_, std::int64_t{0}});
  last_now_ns_ = now_ns;
  CycleOutcome outcome;
  bool future = false;
  if (frame != nullptr) {
    // now_ns >= 0: only a capture time near the bottom of the range overflows, an ancient frame.
    if (__builtin_sub_overflow(now_ns, frame->capture_time_ns, &outcome.frame_age_ns)) {
      outcome.frame_age_ns = std::numeric_limits<std::int64_t>::max();
    }
    future = outcome.frame_age_ns < -vision_timeout_ns_;
  }
  outcome.stale = frame == nullptr || future || outcome.frame_age_ns > vision_timeout_ns_;
  if (outcome.stale) bump(stale_cycles_);
  if (future) bump(future_frames_);
  if (!outcome.stale) {
    if (const std::uint64_t bad = implausible(*frame); bad != 0) {
      checked_ = *frame;
      for_each_object(checked_, [](shm::ObjectState& o) {
        if (!shm::plausible(o)) o.found = 0;
      });
      frame = &checked_;
      bump(implausible_objects_, bad);
    }
  }
  // A frame dated a little after the cycle (within the timeout) is taken as just captured.
  const std::int64_t age = std::max<std::int64_t>(outcome.frame_age_ns, 0);
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    RobotClient& r = *robots_[i];
    if (outcome.stale) {
      // Safe stop. The engine does not run: nothing it knows is current.
      r.generator->stop(r.command);
      r.motion = {};
      r.stopped = 1;
    } else {
      behaviours::step(*table_, r.context, *frame, now_ns, r.engine, r.decision);
      const float lookahead = static_cast<float>(age + actuation_delay_ns_) * 1e-9F;
      r.motion = behaviours::plan_motion(r.motion_params, r.decision.intent, *frame, r.context.team, r.context.id,
                                         &r.planner, lookahead);
      r.replans.store(r.planner.replans(), std::memory_order_relaxed);
      r.generator->generate(r.decision.intent, r.motion, r.command);
      r.stopped = 0;
    }
    r.command.sequence = ++r.sequence;
    r.command.created_ns = now_ns;
    r.command.robot = static_cast<std::uint16_t>(i);
  }
  return outcome;
}

void report_cycle(const Controller& c, const CycleOutcome& outcome, const shm::WorldFrame* frame,
                  std::int64_t release_ns, std::int64_t wake_ns, CycleReport& out) noexcept {
  const std::size_t n = std::min(c.robot_count(), out.robots.size());
  CycleHeader& h = out.header;
  h.cycle = c.cycles();
  h.release_ns = release_ns;
  h.wake_ns = wake_ns;
  h.frame_number = frame != nullptr ? frame->frame_number : 0;
  h.frame_age_ns = outcome.frame_age_ns;
  h.stale = outcome.stale ? 1 : 0;
  h.robot_count = static_cast<std::uint8_t>(n);
  h.have_frame = frame != nullptr ? 1 : 0;
  h.behaviours_generation = static_cast<std::uint8_t>(c.generation());
  for (std::size_t i = 0; i < n; ++i) {
    const RobotClient& robot = c.robot(i);
    out.robots[i].decision = robot.decision;
    out.robots[i].command = robot.command;
    out.robots[i].stopped = robot.stopped;
  }
}

}  // namespace archangel::rt
