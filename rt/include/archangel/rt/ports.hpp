#pragma once
// The ports between the real-time core and the outside (DESIGN.md layering): interfaces in rt/,
// implemented in drivers/. Every method says which thread calls it; none may allocate or block
// unless it says so.
#include <cstdint>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::rt {

// Where the control thread gets the world model.
class VisionSource {
 public:
  virtual ~VisionSource() = default;
  // Control thread. Copies the newest frame into `out` if there is one; never blocks.
  [[nodiscard]] virtual bool latest(shm::WorldFrame& out) noexcept = 0;
};

// Turns a robot's intent and planned motion into a command for its kind of robot (thesis 3.2.3:
// "changing actuators means a change in only how the higher level commands map to the low level").
class CommandGenerator {
 public:
  virtual ~CommandGenerator() = default;
  // Control thread.
  virtual void generate(const behaviours::Intent& intent, const behaviours::MotionOutput& motion,
                        shm::Command& out) const noexcept = 0;
  // Control thread: the command that stops the robot.
  virtual void stop(shm::Command& out) const noexcept = 0;
};

enum class WriteStatus : std::uint8_t { ok, would_block, failed };

// Carries encoded commands to the robots (IR tower, LIRC, serial bridge, UDP to grSim, simulator).
class Transport {
 public:
  virtual ~Transport() = default;
  // Sender thread: writes one robot's command. The only blocking call a sender makes.
  [[nodiscard]] virtual WriteStatus write(const shm::Command& command) noexcept = 0;
  // Any thread: a short description for start-up summaries and errors.
  [[nodiscard]] virtual const char* describe() const noexcept = 0;
};

}  // namespace archangel::rt
