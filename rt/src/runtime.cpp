#include "archangel/rt/runtime.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include "archangel/rt/clock.hpp"

namespace archangel::rt {

Runtime::Runtime(Controller& controller, VisionSource& vision, const std::vector<RobotLink>& links, RuntimeConfig cfg)
    : controller_(controller),
      vision_(vision),
      cfg_(std::move(cfg)),
      control_(cfg_.control),
      ring_(std::make_unique<RecordRing<kTelemetryBytes>>()),
      report_(std::make_unique<CycleReport>()),
      popped_(std::make_unique<unsigned char[]>(sizeof(CycleReport) + sizeof(shm::WorldFrame))) {
  if (links.size() != controller_.robot_count()) {
    throw std::invalid_argument("runtime: " + std::to_string(links.size()) + " links for " +
                                std::to_string(controller_.robot_count()) + " robots");
  }
  for (std::size_t i = 0; i < links.size(); ++i) queues_.push_back(std::make_unique<RobotCommandQueue>());
  // Group the robots by sender; a sender runs at its robots' interval (they must agree).
  std::map<std::string, std::vector<std::size_t>> groups;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].transport == nullptr) throw std::invalid_argument("runtime: robot " + std::to_string(i) + " has no transport");
    const std::string key = links[i].sender.empty() ? "robot-" + std::to_string(i) : links[i].sender;
    if (groups.find(key) == groups.end()) order.push_back(key);
    groups[key].push_back(i);
  }
  for (const auto& key : order) {
    std::vector<SenderRobot> robots;
    const auto& members = groups[key];
    const std::int64_t interval = links[members.front()].interval_ns;
    for (const auto i : members) {
      if (links[i].interval_ns != interval) {
        throw std::invalid_argument("runtime: the robots of sender '" + key + "' have different intervals (" +
                                    std::to_string(interval / 1000) + " and " +
                                    std::to_string(links[i].interval_ns / 1000) + " us)");
      }
      robots.push_back(SenderRobot{i, queues_[i].get(), links[i].transport, links[i].sequencer});
    }
    senders_.push_back(std::make_unique<Sender>(key, interval, robots));
  }
}

Runtime::~Runtime() {
  if (started_) stop_and_join();
}

std::vector<std::string> Runtime::start() {
  std::vector<std::string> warnings;
  const auto add = [&](std::vector<std::string> w) { warnings.insert(warnings.end(), w.begin(), w.end()); };
  for (std::size_t s = 0; s < senders_.size(); ++s) {
    auto t = std::make_unique<RtThread>();
    Sender* sender = senders_[s].get();
    const ThreadPolicy policy{"archangel-tx" + std::to_string(s), cfg_.sender_priority, cfg_.sender_cpu};
    add(t->start(policy, cfg_.fifo_allowed, [this, sender] {
      if (cfg_.on_rt_thread_start) cfg_.on_rt_thread_start();
      sender->run(sender_stop_);
      if (cfg_.on_rt_thread_stop) cfg_.on_rt_thread_stop();
    }));
    sender_threads_.push_back(std::move(t));
  }
  add(control_thread_.start(cfg_.control_thread, cfg_.fifo_allowed, [this] {
    if (cfg_.on_rt_thread_start) cfg_.on_rt_thread_start();
    control_.run(control_stop_,
                 [this](std::int64_t release, std::int64_t wake) noexcept { return control_step(release, wake); });
    if (cfg_.on_rt_thread_stop) cfg_.on_rt_thread_stop();
  }));
  started_ = true;
  return warnings;
}

bool Runtime::control_step(std::int64_t release, std::int64_t wake) noexcept {
  if (cfg_.idle != nullptr && cfg_.idle->load(std::memory_order_relaxed)) return false;
  const bool have = vision_.latest(frame_);
  const CycleOutcome outcome = controller_.cycle(have ? &frame_ : nullptr, wake);
  const std::size_t n = controller_.robot_count();
  for (std::size_t i = 0; i < n; ++i) queues_[i]->push(controller_.robot(i).command);
  if (!cfg_.telemetry) return true;
  CycleReport& r = *report_;
  report_cycle(controller_, outcome, have ? &frame_ : nullptr, release, wake, r);
  const bool attach = cfg_.attach_frames && attacher_.wants(have ? &frame_ : nullptr);
  r.header.frame_attached = attach ? 1 : 0;
  r.header.step_end_ns = monotonic_ns();
  // Full: dropped and counted, the RT side never waits. A frame is remembered as carried only
  // when its report got in, so the next report carries it again otherwise.
  if (attach) {
    if (ring_->try_push(&r, r.bytes(), &frame_, static_cast<std::uint32_t>(sizeof frame_))) attacher_.carried(frame_);
  } else {
    (void)ring_->try_push(&r, r.bytes());
  }
  return true;
}

bool Runtime::pop_report(CycleReport& out, shm::WorldFrame* frame) noexcept {
  // Without attach_frames no record is longer than a report: straight into `out`.
  if (!cfg_.attach_frames) return ring_->try_pop(&out, static_cast<std::uint32_t>(sizeof out)) != 0;
  constexpr auto kMax = static_cast<std::uint32_t>(sizeof(CycleReport) + sizeof(shm::WorldFrame));
  const std::uint32_t n = ring_->try_pop(popped_.get(), kMax);
  if (n < sizeof(CycleHeader)) return false;  // (the control thread pushes nothing shorter)
  std::memcpy(&out.header, popped_.get(), sizeof out.header);
  const std::uint32_t report = std::min({out.bytes(), n, static_cast<std::uint32_t>(sizeof out)});
  std::memcpy(&out, popped_.get(), report);
  if (out.header.frame_attached != 0 && frame != nullptr && n == report + sizeof(shm::WorldFrame)) {
    std::memcpy(frame, popped_.get() + report, sizeof *frame);
  }
  return true;
}

void Runtime::stop_and_join() {
  if (!started_) return;
  request_stop();
  control_thread_.join();
  sender_stop_.store(true, std::memory_order_release);
  for (auto& t : sender_threads_) t->join();
  started_ = false;
}

std::string Runtime::summary() const {
  std::string out;
  char line[512];
  const auto& c = control_.stats();
  const auto w = c.wakeup.summary();
  const auto run = c.runtime.summary();
  std::snprintf(line, sizeof line,
                "control: %llu cycles of %s, %llu deadline misses, %llu overruns (%llu releases skipped, %llu resyncs)\n",
                static_cast<unsigned long long>(c.cycles.load()), format_ns(control_.config().period_ns).c_str(),
                static_cast<unsigned long long>(c.deadline_misses.load()),
                static_cast<unsigned long long>(c.overruns.load()),
                static_cast<unsigned long long>(c.skipped_releases.load()),
                static_cast<unsigned long long>(c.resyncs.load()));
  out += line;
  std::snprintf(line, sizeof line, "  wake-up latency: min %s  mean %s  p50 %s  p99 %s  p99.9 %s  max %s\n",
                format_ns(w.min_ns).c_str(), format_ns(static_cast<std::int64_t>(w.mean_ns)).c_str(),
                format_ns(w.p50_ns).c_str(), format_ns(w.p99_ns).c_str(), format_ns(w.p999_ns).c_str(),
                format_ns(w.max_ns).c_str());
  out += line;
  std::snprintf(line, sizeof line, "  run time:        min %s  mean %s  p50 %s  p99 %s  p99.9 %s  max %s\n",
                format_ns(run.min_ns).c_str(), format_ns(static_cast<std::int64_t>(run.mean_ns)).c_str(),
                format_ns(run.p50_ns).c_str(), format_ns(run.p99_ns).c_str(), format_ns(run.p999_ns).c_str(),
                format_ns(run.max_ns).c_str());
  out += line;
  std::snprintf(line, sizeof line, "  vision: %llu cycles without a fresh frame (robots stopped)\n",
                static_cast<unsigned long long>(controller_.stale_cycles()));
  out += line;
  for (const auto& s : senders_) {
    const auto& l = s->loop_stats();
    const auto lw = l.wakeup.summary();
    std::snprintf(line, sizeof line, "sender %s: every %s, %llu intervals, wake-up p99 %s max %s\n", s->name().c_str(),
                  format_ns(s->interval_ns()).c_str(), static_cast<unsigned long long>(l.cycles.load()),
                  format_ns(lw.p99_ns).c_str(), format_ns(lw.max_ns).c_str());
    out += line;
    for (std::size_t k = 0; k < s->robot_count(); ++k) {
      const auto& st = s->stats(k);
      const auto& q = *queues_[s->robot(k)];
      std::snprintf(line, sizeof line,
                    "  robot %s: %llu written, %llu would block, %llu failed, %llu keep-alives, %llu starvation stops, "
                    "queue %llu in / %llu overflowed / %llu superseded, final stop %s\n",
                    controller_.robot(s->robot(k)).name.c_str(), static_cast<unsigned long long>(st.writes.load()),
                    static_cast<unsigned long long>(st.would_block.load()),
                    static_cast<unsigned long long>(st.failed.load()),
                    static_cast<unsigned long long>(st.keep_alives.load()),
                    static_cast<unsigned long long>(st.starvation_stops.load()),
                    static_cast<unsigned long long>(q.pushed()), static_cast<unsigned long long>(q.overflowed()),
                    static_cast<unsigned long long>(q.dropped()),
                    st.final_stop_written.load() != 0 ? "written" : "NOT written");
      out += line;
    }
  }
  std::snprintf(line, sizeof line, "telemetry: %llu reports, %llu dropped (ring full)\n",
                static_cast<unsigned long long>(ring_->pushed()), static_cast<unsigned long long>(ring_->dropped()));
  out += line;
  return out;
}

}  // namespace archangel::rt
