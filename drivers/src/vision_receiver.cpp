#include "archangel/drivers/vision_receiver.hpp"

#include <bit>
#include <cstdio>
#include <stdexcept>

#include <unistd.h>

#include <archangel/rt/clock.hpp>

#include "text.hpp"

namespace archangel::drivers {

VisionReceiverConfig vision_receiver_config(const config::SystemConfig& cfg) {
  VisionReceiverConfig vc;
  vc.endpoint = {cfg.vision.address, cfg.vision.port, cfg.vision.interface};
  vc.transform = {cfg.field.length, cfg.field.width, cfg.vision.scale, cfg.vision.flip};
  vc.perception = cfg.perception;
  vc.max_datagram = cfg.vision.max_datagram;
  vc.sender = cfg.vision.sender;
  vc.camera_silent_ns = static_cast<std::int64_t>(cfg.vision.camera_silent_us) * 1000;
  return vc;
}

std::string describe_nothing_heard(const config::VisionConfig& v) {
  std::string out = "is grSim or ssl-vision sending there (grSim's vision port is 10020, ssl-vision's 10006)? The "
                    "firewall must let UDP " + std::to_string(v.port) + " in";
  if (is_multicast(v.address)) {
    out += ", and a multicast group is joined on one network interface: <vision interface=\"...\"> names it by its "
           "IPv4 address (now " + v.interface +
           (v.interface == "0.0.0.0" ? ": the one the kernel's routes choose)" : ")");
  }
  return out;
}

void fill_vision_status(VisionProcessStatus& out, const VisionReceiver& r, const config::VisionConfig& v,
                        std::int64_t now_ns, std::uint64_t published, std::uint64_t unpublished) {
  const VisionStats& s = r.stats();
  out.pid = static_cast<std::int32_t>(::getpid());
  out.time_ns = now_ns;
  out.packets = s.ssl.packets + s.oversized;  // as a daemon's vision thread counts them
  out.malformed = s.ssl.malformed;
  out.oversized = s.oversized;
  out.frames = published;
  out.unpublished = unpublished;
  out.foreign = s.foreign;
  out.unfitted = s.ssl.unfitted;
  out.sender = s.sender;
  out.other_sender = s.other_sender;
  out.sender_configured = s.sender_configured ? 1 : 0;
  out.cameras = s.cameras;
  out.cameras_silent = silent_cameras(s, now_ns);
  out.camera_silent_ms = static_cast<std::uint16_t>(s.camera_silent_ns / 1'000'000);
  const FarCameras far = far_cameras(r.camera_offsets());
  out.cameras_far = far.mask;
  out.camera_far_mm = far.worst_mm;
  if (out.endpoint[0] == '\0') {  // the same for the process's life
    detail::copy_text(out.endpoint, r.describe());
    detail::copy_text(out.nothing_heard, describe_nothing_heard(v));
  }
}

std::string describe_sender(std::uint32_t sender, bool configured) {
  if (sender == 0) return "none yet";
  return ipv4_text(sender) + (configured ? " (configured)" : " (the first heard)");
}

std::string describe_foreign(std::uint64_t foreign, std::uint32_t other_sender, std::uint32_t sender,
                             bool configured) {
  if (foreign == 0) return {};
  std::string out = std::to_string(foreign) + " datagram" + (foreign == 1 ? "" : "s") + " from another sender (" +
                    ipv4_text(other_sender) + ") dropped: ";
  if (configured) return out + "not the configured <vision sender=\"" + ipv4_text(sender) + "\">";
  return out + "two vision systems send to this group and port, and the frames come from the first heard (" +
         ipv4_text(sender) + "); say which is this field's with <vision sender=\"...\">";
}

std::string why_from_heard(const VisionHeard& h, bool ever_fresh) {
  const std::uint64_t packets = h.now.packets - h.then.packets;
  if (packets == 0 && h.now.foreign == h.then.foreign) {
    if (ever_fresh) {
      return "nothing has come on " + h.at + " since the last fresh frame: the vision system (ssl-vision, grSim) "
             "stopped sending, or the network between";
    }
    return "nothing has come on " + h.at + ": " + h.nothing_heard;
  }
  if (packets == 0) return "only datagrams of another sender came on " + h.at + ": " + h.foreign;
  if (h.now.bad - h.then.bad >= packets) {
    return "none of the " + std::to_string(packets) + " datagrams on " + h.at +
           " was an SSL-Vision packet (malformed or oversized): is another program sending to this port?";
  }
  if (const std::uint64_t failed = h.now.unpublished - h.then.unpublished; failed > 0) {
    return std::to_string(failed) + " frames found no shared-memory chunk: RouDi's pools are used up (its "
           "configuration: config/roudi.toml)";
  }
  if (const std::uint64_t unfitted = h.now.unfitted - h.then.unfitted; unfitted > 0) {
    return std::to_string(unfitted) + " detections came on " + h.at +
           " but no geometry packet to fit them onto the behaviour field (<vision scale=\"0\">): they are dropped "
           "until one comes. grSim sends its geometry every 120 frames; does the vision system send it? Else give "
           "<vision scale>";
  }
  if (h.cameras == 0) {
    return std::to_string(packets) + " SSL-Vision packets came on " + h.at +
           " but none with a detection (geometry only: is ssl-vision's capture running?)";
  }
  if ((h.cameras_silent & h.cameras) == h.cameras) {
    return describe_silent_cameras(h.cameras, h.cameras, h.camera_silent_ms);
  }
  return {};
}

VisionCounts counts_of(const VisionProcessStatus& v) noexcept {
  return {v.pid, v.packets, v.malformed + v.oversized, v.foreign, v.unpublished, v.unfitted};
}

std::string describe_vision_process(const VisionProcessStatus& v) {
  return "the vision process (pid " + std::to_string(v.pid) + (v.running != 0 ? "" : ", stopped") + ") on " +
         v.endpoint.data() + ": " + std::to_string(v.frames) + " frames from " + std::to_string(v.packets) +
         " packets, " + std::to_string(v.malformed) + " malformed, " + std::to_string(v.oversized) + " oversized, " +
         std::to_string(v.unpublished) + " not published; sender " + describe_sender(v.sender, v.sender_configured != 0) +
         "; cameras " + camera_list(v.cameras) +
         (v.cameras_far != 0 ? "; " + describe_far_cameras(v.cameras_far, v.camera_far_mm, v.cameras) : std::string());
}

VisionHeard heard_from(const VisionProcessStatus& v, const VisionCounts& then) {
  return {v.endpoint.data(),
          counts_of(v),
          then.pid == v.pid ? then : VisionCounts{v.pid},
          v.cameras,
          v.cameras_silent,
          v.camera_silent_ms,
          describe_foreign(v.foreign, v.other_sender, v.sender, v.sender_configured != 0),
          v.nothing_heard.data()};
}

std::uint32_t silent_cameras(const VisionStats& s, std::int64_t now_ns) noexcept {
  std::uint32_t out = 0;
  for (std::uint32_t c = 0; c < s.camera_last_ns.size(); ++c) {
    if ((s.cameras & (1u << c)) != 0 && now_ns - s.camera_last_ns[c] >= s.camera_silent_ns) out |= 1u << c;
  }
  return out;
}

std::string camera_list(std::uint32_t mask) {
  std::string out;
  for (std::uint32_t c = 0; c < 32; ++c) {
    if ((mask & (1u << c)) != 0) out += (out.empty() ? "" : " ") + std::to_string(c);
  }
  return out.empty() ? "none" : out;
}

std::string seconds_text(std::uint32_t ms) {
  char out[32];
  std::snprintf(out, sizeof out, "%g s", static_cast<double>(ms) / 1000.0);
  return out;
}

std::string describe_far_cameras(std::uint32_t mask, float worst_mm, std::uint32_t cameras) {
  if (mask == 0) return {};
  if (far_pair(mask, cameras)) {  // each is half their difference off their mean
    const auto a = static_cast<unsigned>(std::countr_zero(mask));
    const auto b = static_cast<unsigned>(31 - std::countl_zero(mask));
    char by[40];
    std::snprintf(by, sizeof by, worst_mm > 0 ? "%.0f mm" : "over %.0f mm",
                  static_cast<double>(2 * (worst_mm > 0 ? worst_mm : kFarCameraOffsetMm)));
    return "cameras " + std::to_string(a) + " and " + std::to_string(b) + " disagree by " + by +
           " where they overlap: calibrate one of them again (with two cameras it cannot be told which is off; "
           "meanwhile the filter takes half the difference off each one's views; the log gives it)";
  }
  const bool one = std::has_single_bit(mask);
  char far[48];
  if (worst_mm > 0) {
    std::snprintf(far, sizeof far, "%s%.0f mm", one ? "" : "up to ", static_cast<double>(worst_mm));
  } else {  // not known (a status that did not say)
    std::snprintf(far, sizeof far, "over %.0f mm", static_cast<double>(kFarCameraOffsetMm));
  }
  return (one ? "camera " + camera_list(mask) + "'s calibration is " : "cameras " + camera_list(mask) + "' calibrations are ") +
         far + " off the cameras' mean: calibrate " + (one ? "it" : "them") +
         " again (meanwhile the filter takes the offsets off their views; the log gives each)";
}

std::string describe_silent_cameras(std::uint32_t silent, std::uint32_t seen, std::uint32_t silent_ms) {
  if (silent == 0) return {};
  const bool one = (silent & (silent - 1)) == 0;
  const std::string what = (one ? "camera " : "cameras ") + camera_list(silent);
  const std::string over = seconds_text(silent_ms);
  if (silent == seen) {
    return what + " silent for over " + over + ": the vision system sends no detections (is ssl-vision running, its "
                  "capture started?)";
  }
  return what + (one ? " has" : " have") + " sent no detection for over " + over + " while the others send: " +
         (one ? "its" : "their") + " part of the field is not seen (a camera stopped: its cable, its driver, "
                                   "ssl-vision's capture of it)";
}

VisionReceiver::VisionReceiver(const VisionReceiverConfig& cfg)
    : socket_(cfg.endpoint), decoder_(cfg.transform), filter_(cfg.perception), buffer_(cfg.max_datagram) {
  if (!cfg.sender.empty() && !parse_ipv4(cfg.sender, configured_)) {
    throw std::runtime_error("vision sender '" + cfg.sender + "' is not an IPv4 address (expected a.b.c.d)");
  }
  stats_.sender = configured_;
  stats_.sender_configured = configured_ != 0;
  stats_.camera_silent_ns = cfg.camera_silent_ns;
}

bool VisionReceiver::poll(int timeout_ms) {
  bool news = false;
  int wait = timeout_ms;
  for (int k = 0; k < kPerPoll; ++k) {
    const auto d = socket_.receive(buffer_.data(), buffer_.size(), wait);
    if (!d.ready) break;
    wait = 0;  // after the first, only what is already waiting
    if (stats_.sender != 0 && d.from != stats_.sender) {
      ++stats_.foreign;
      stats_.other_sender = d.from;
      continue;
    }
    const std::int64_t now = rt::monotonic_ns();
    stats_.last_packet_ns = now;
    if (d.truncated) {
      ++stats_.oversized;
      continue;
    }
    RawDetection det;
    const auto result = decoder_.decode(buffer_.data(), d.size, now, det);
    if (result != SslDecoder::Result::malformed && stats_.sender == 0) stats_.sender = d.from;
    if (result == SslDecoder::Result::detection) {
      if (det.camera < stats_.camera_last_ns.size()) {
        stats_.cameras |= 1u << det.camera;
        stats_.camera_last_ns[det.camera] = now;
      }
      filter_.add(det);
      ++stats_.frames;
      news = true;
    }
  }
  stats_.ssl = decoder_.stats();
  stats_.ssl.oversized = stats_.oversized;
  stats_.doubled = filter_.doubled();
  return news;
}

}  // namespace archangel::drivers
