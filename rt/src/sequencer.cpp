#include "archangel/rt/sequencer.hpp"

#include <algorithm>

namespace archangel::rt {

CommandSequencer::CommandSequencer(const SequencerConfig& cfg) noexcept : cfg_(cfg) {
  cfg_.sequencing = std::min<std::uint32_t>(cfg_.sequencing, kMaxSequencing);
  active_.kind = shm::CommandKind::stop;
}

void CommandSequencer::push(const shm::Command& c, std::int64_t now) noexcept {
  ++stats_.received;
  last_received_ns_ = now;
  const std::uint32_t capacity = cfg_.sequencing == 0 ? 1 : cfg_.sequencing;
  if (size_ == capacity) {
    // Full: the oldest waiting command is the stalest, drop it (drop-oldest policy).
    head_ = (head_ + 1) % queue_.size();
    --size_;
    ++stats_.replaced;
  }
  queue_[(head_ + size_) % queue_.size()] = c;
  ++size_;
}

bool CommandSequencer::next(std::int64_t now, shm::Command& out) noexcept {
  if (now < busy_until_) return false;  // the running command still has time to run
  if (size_ > 0) {
    active_ = queue_[head_];
    head_ = (head_ + 1) % queue_.size();
    --size_;
    busy_until_ = active_.duration_us > 0 ? now + static_cast<std::int64_t>(active_.duration_us) * 1000 : now;
    last_sent_ns_ = now;
    stopped_ = active_.kind == shm::CommandKind::stop;
    ++stats_.sent;
    out = active_;
    return true;
  }
  // Starved: nothing new from the controller.
  if (last_received_ns_ == INT64_MIN || now - last_received_ns_ >= cfg_.stop_after_ns) {
    if (stopped_) return false;
    const auto seq = active_.sequence;
    const auto robot = active_.robot;
    active_ = shm::Command{};
    active_.kind = shm::CommandKind::stop;
    active_.sequence = seq;
    active_.robot = robot;
    active_.created_ns = now;
    busy_until_ = now;
    last_sent_ns_ = now;
    stopped_ = true;
    ++stats_.starvation_stops;
    ++stats_.sent;
    out = active_;
    return true;
  }
  if (!stopped_ && now - last_sent_ns_ >= cfg_.keep_alive_ns) {
    out = active_;
    out.kind = active_.kind == shm::CommandKind::stop ? shm::CommandKind::stop : shm::CommandKind::keep_alive;
    out.duration_us = 0;
    out.kick = shm::KickCommand::none;
    last_sent_ns_ = now;
    ++stats_.keep_alives;
    ++stats_.sent;
    return true;
  }
  return false;
}

}  // namespace archangel::rt
