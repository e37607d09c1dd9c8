#pragma once
// `archangel status`: the daemon's StatusReport and newest CycleReport as another process received
// them from shared memory. They are checked before they are shown (the publisher may run another
// version of archangel, or be faulty), then shown as text or JSON.
#include <cstdint>
#include <string>

#include <archangel/drivers/control_pc.hpp>
#include <archangel/drivers/vision_receiver.hpp>
#include <archangel/rt/telemetry.hpp>

namespace archangel::drivers {

// `size` bytes of `s` came from the publisher. Empty when they are a whole status of this version;
// then its robot count is clamped to the capacity and its texts are terminated, so showing it reads
// nothing outside it. Else what is wrong, said for the user.
[[nodiscard]] std::string check_status(StatusReport& s, std::uint32_t size);
// The same for what the daemon published on kDaemonTopic: empty when it is whole and of this
// version (its texts then terminated, a configuration path that was cut emptied), else what is wrong.
[[nodiscard]] std::string check_daemon_info(DaemonInfo& d, std::uint32_t size);
// The same for what a vision process published on kVisionStatusTopic: empty when it is whole and
// of this version (its texts then terminated), else what is wrong.
[[nodiscard]] std::string check_vision_status(VisionProcessStatus& v, std::uint32_t size);
// Whether `size` bytes of `c` are a whole cycle report: a header, at most the capacity of robots,
// and every robot it counts.
[[nodiscard]] bool check_cycle_report(const rt::CycleReport& c, std::uint32_t size) noexcept;

// What `archangel status` prints; `cycle`: the newest cycle report (its commands), or null;
// `daemon`: what the daemon runs (its configuration; shown when it is of the status's pid), or null.
[[nodiscard]] std::string status_text(const StatusReport& s, const rt::CycleReport* cycle,
                                      const DaemonInfo* daemon = nullptr);
[[nodiscard]] std::string status_json(const StatusReport& s, const rt::CycleReport* cycle,
                                      const DaemonInfo* daemon = nullptr);

}  // namespace archangel::drivers
