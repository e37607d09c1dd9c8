#include "archangel/rt/sender.hpp"

#include "archangel/rt/clock.hpp"

namespace archangel::rt {

namespace {
void bump(std::atomic<std::uint64_t>& c) noexcept { c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }
}  // namespace

Sender::Sender(std::string name, std::int64_t interval_ns, const std::vector<SenderRobot>& robots)
    : name_(std::move(name)), loop_(PeriodicConfig{interval_ns, 0, Overrun::skip, 0}) {
  robots_.reserve(robots.size());
  for (const auto& r : robots) robots_.push_back(std::make_unique<Robot>(r));
}

void Sender::write(Robot& r, const shm::Command& c) noexcept {
  switch (r.spec.transport->write(c)) {
    case WriteStatus::ok: bump(r.stats.writes); break;
    case WriteStatus::would_block: bump(r.stats.would_block); break;
    case WriteStatus::failed: bump(r.stats.failed); break;
  }
}

void Sender::tick(std::int64_t now) noexcept {
  for (auto& rp : robots_) {
    Robot& r = *rp;
    r.spec.queue->drain([&](const shm::Command& c) {
      r.last_sequence = c.sequence;
      r.sequencer.push(c, now);
    });
    shm::Command out;
    const auto before = r.sequencer.stats();
    if (r.sequencer.next(now, out)) write(r, out);
    const auto& after = r.sequencer.stats();
    if (after.keep_alives != before.keep_alives) bump(r.stats.keep_alives);
    if (after.starvation_stops != before.starvation_stops) bump(r.stats.starvation_stops);
  }
}

void Sender::run(const std::atomic<bool>& stop) noexcept {
  loop_.run(stop, [this](std::int64_t, std::int64_t wake) noexcept { tick(wake); });
  write_stops(monotonic_ns());
}

void Sender::write_stops(std::int64_t now) noexcept {
  for (auto& rp : robots_) {
    Robot& r = *rp;
    shm::Command c;
    c.kind = shm::CommandKind::stop;
    c.robot = static_cast<std::uint16_t>(r.spec.robot);
    c.sequence = r.last_sequence + 1;
    c.created_ns = now;
    // A transport that would block gets a few more chances, a millisecond apart.
    for (int attempt = 0; attempt < 5; ++attempt) {
      const WriteStatus s = r.spec.transport->write(c);
      if (s == WriteStatus::ok) {
        bump(r.stats.writes);
        r.stats.final_stop_written.store(1, std::memory_order_release);
        break;
      }
      if (s == WriteStatus::failed) {
        bump(r.stats.failed);
        break;
      }
      bump(r.stats.would_block);
      sleep_until(monotonic_ns() + 1'000'000);
    }
  }
}

}  // namespace archangel::rt
