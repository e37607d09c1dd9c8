#pragma once
// The cycle report (DESIGN.md data flow): what one control cycle decided and how long it took,
// pushed by the control thread into a RecordRing that a non-RT thread drains (for status,
// recording, the simulator's scorer). A record holds the header and one RobotReport per robot
// client, so a record's size grows with the robots actually controlled.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <archangel/behaviours/engine.hpp>
#include <archangel/shm/capacities.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::rt {

struct CycleHeader {
  std::uint64_t cycle = 0;
  std::int64_t release_ns = 0;   // when the cycle was due
  std::int64_t wake_ns = 0;      // when the control thread woke (the engine's cycle time)
  std::int64_t step_end_ns = 0;  // when the robots were done (before this report was pushed)
  std::uint64_t frame_number = 0;
  std::int64_t frame_age_ns = -1;  // wake - capture time of the frame used; -1: none
  std::uint8_t stale = 0;          // safe stop: no fresh frame
  std::uint8_t robot_count = 0;
  std::uint8_t have_frame = 0;     // the cycle had a frame (fresh or stale); 0: none had come yet
  // RuntimeConfig::attach_frames: the record in the ring carries the frame the cycle used, after
  // the robots, because it differs from the last one attached (a recording needs each frame once).
  std::uint8_t frame_attached = 0;
  // Behaviour sets swapped in before this cycle (Controller::generation(), mod 256): a report of
  // another generation than the last names behaviours of another table.
  std::uint8_t behaviours_generation = 0;
  std::uint8_t reserved[3] = {};
};

struct RobotReport {
  behaviours::Decision decision;
  shm::Command command;
  std::uint8_t stopped = 0;  // safe stop this cycle
  std::uint8_t reserved[7] = {};
};

// A whole report, as a consumer receives it (robots[0..header.robot_count)).
struct CycleReport {
  CycleHeader header;
  std::array<RobotReport, capacity::kRobotClients> robots;

  [[nodiscard]] std::uint32_t bytes() const noexcept {
    return static_cast<std::uint32_t>(sizeof header + header.robot_count * sizeof(RobotReport));
  }
};
static_assert(offsetof(CycleReport, robots) == sizeof(CycleHeader), "a record is the header then the robots");

// Which reports carry their cycle's frame (CycleHeader::frame_attached): the first one to use a
// frame, so a recording has each frame once. A report that was not kept (a full ring, a failed
// write) is not told carried(), so the next report carries its frame instead. Allocates nothing.
class FrameAttacher {
 public:
  [[nodiscard]] bool wants(const shm::WorldFrame* frame) const noexcept {
    return frame != nullptr && (!any_ || std::memcmp(frame, &last_, sizeof *frame) != 0);
  }
  void carried(const shm::WorldFrame& frame) noexcept {
    last_ = frame;
    any_ = true;
  }

 private:
  shm::WorldFrame last_{};
  bool any_ = false;
};

}  // namespace archangel::rt
