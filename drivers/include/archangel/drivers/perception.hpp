#pragma once
// Perceptual processing (thesis 3.2.2): raw detections from one or more cameras -> the world
// model as a WorldFrame. Per object: found while seen within the lost timeout; the ball, when it
// disappears (occluded by a robot under an angled camera, thesis 4.2), is held at its last place
// for the hold time; velocities and turn rates come from a least-squares line fit over the
// samples of the last `velocity_window` frames of a camera (of the object's track: one lost and
// seen again starts a new one).
// Several cameras may see the same object in one frame (grSim: four overlapping cameras): robots
// merge by team and id, balls by nearness to the tracked ball, into the mean of the views of one
// instant (of their orientations, the mean on the circle); a view older than the object's newest
// sample (a camera whose frames come late) is left out, and of views of one instant too far
// apart to be one object, the one nearer where it was kept (the more confident when it was
// nowhere before).
// Cameras' calibrations disagree a little where they overlap (a few cm), so an object crossing
// from one camera's part of the field to another's would step, and its velocity with it: with
// `align_cameras`, each camera's offset from the others is learnt from the views of one instant
// that are merged (and, for cameras not synchronised, from a view by one camera against where
// another camera's last two samples of the object, a few ms before, say it is), and taken off every
// view of that camera (the offsets' mean is kept at zero: the field is where the cameras agree on
// average).
//
// Threading: one filter per vision thread; add() and frame() do not allocate.
#include <array>
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include <archangel/config/system.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::drivers {

struct RawObject {
  float x = 0;  // mm, behaviour frame
  float y = 0;
  float theta = 0;
  float confidence = 1;
  std::uint32_t id = 0;
  std::uint8_t has_theta = 0;
};

// What one camera saw at one instant.
struct RawDetection {
  std::int64_t capture_ns = 0;
  std::uint32_t camera = 0;
  std::uint64_t frame_number = 0;
  std::uint8_t ball_count = 0;
  std::uint8_t blue_count = 0;
  std::uint8_t yellow_count = 0;
  std::uint8_t obstacle_count = 0;
  std::array<RawObject, 8> balls{};
  std::array<RawObject, capacity::kRobotsPerTeam> blue{};
  std::array<RawObject, capacity::kRobotsPerTeam> yellow{};
  std::array<RawObject, capacity::kObstacles> obstacles{};
};

// Objects seen in two places at once (views of one instant more than kOneObjectMm apart): two
// robots wearing one pattern, a false ball. A bit per object (bit()): the ball 0, blue robots
// 1 + id, yellow 17 + id, obstacles 33 + id; `apart_mm` of each, as first seen doubled.
struct DoubledViews {
  enum Object : std::uint8_t { ball = 0, blue = 1, yellow = 2, obstacle = 3 };
  static constexpr unsigned kObjects = 49;
  std::uint64_t count = 0;  // doubled instants so far
  std::uint64_t seen = 0;
  std::array<float, kObjects> apart_mm{};
  [[nodiscard]] static unsigned index(Object o, std::uint32_t id) noexcept {
    return o == ball ? 0U : 1U + 16U * (static_cast<unsigned>(o) - 1U) + id % 16U;
  }
  [[nodiscard]] static std::uint64_t bit(Object o, std::uint32_t id) noexcept { return std::uint64_t{1} << index(o, id); }
};
// "blue robot 3 seen in two places at once (1.21 m apart): do two robots wear its pattern? ..."
[[nodiscard]] std::string describe_doubled(DoubledViews::Object object, std::uint32_t id, float apart_mm);
// One line each for the objects of `seen` not in `said` (which then has them), with how far apart
// `apart_mm` says its views were (0: not said).
[[nodiscard]] std::vector<std::string> doubled_news(std::uint64_t seen, const float* apart_mm, std::uint64_t& said);

class PerceptualFilter {
 public:
  explicit PerceptualFilter(const config::PerceptionConfig& cfg) noexcept;

  void add(const RawDetection& d) noexcept;
  // The world model at `now_ns` (objects not seen for too long are lost).
  [[nodiscard]] shm::WorldFrame frame(std::int64_t now_ns) const noexcept;
  void reset() noexcept;
  [[nodiscard]] const DoubledViews& doubled() const noexcept { return doubled_; }
  // What the filter has learnt of the cameras' calibrations (align_cameras): a camera's offset,
  // mm, in the behaviour frame, taken off its views; `pairs`, how many of its views were compared
  // with another camera's (at the same instant, or a few ms after): what the offsets are learnt from.
  struct CameraOffset {
    float x = 0;
    float y = 0;
    std::uint64_t pairs = 0;
  };
  static constexpr std::size_t kAlignedCameras = 32;  // camera ids 0..31 (ssl-vision's are small)
  [[nodiscard]] const std::array<CameraOffset, kAlignedCameras>& camera_offsets() const noexcept { return offsets_; }

 private:
  static constexpr std::size_t kHistory = 64;
  // Detections of one object less than this apart are one sample (cameras of one frame).
  static constexpr std::int64_t kSameInstantNs = 1'000'000;
  // Views of one instant farther apart than this are not one object (cameras' calibrations differ
  // by a few cm where they overlap; two robots side by side are a robot's diameter apart).
  static constexpr float kOneObjectMm = 150;
  // A view of another camera than the newest sample's, at most this after it, is compared with
  // where that camera's own last two samples put the object, to learn the cameras' offsets
  // (cameras not synchronised).
  static constexpr std::int64_t kAlignWithinNs = 20'000'000;
  struct Track {
    std::int64_t last_seen_ns = INT64_MIN;
    std::uint32_t id = 0;
    float theta = 0;
    float omega = 0;
    float vx = 0;
    float vy = 0;
    std::uint32_t count = 0;  // samples in history
    std::uint8_t views = 0;  // cameras' views of one instant merged into the newest sample
    std::uint8_t theta_views = 0;  // of them, the views with an orientation
    float confidence = 0;  // the newest sample's (of merged views, the most confident's)
    std::uint32_t count_before_jump = 0;  // the newest sample's jump started a new track: what it had
    std::uint32_t head = 0;
    std::array<std::int64_t, kHistory> t{};
    std::array<float, kHistory> x{};
    std::array<float, kHistory> y{};
    std::array<float, kHistory> th{};  // orientation (wrapped; the last one's when a view had none)
    std::array<std::uint32_t, kHistory> cams{};  // the cameras of each sample's views (a bit per id < 32)
  };
  // Returns how far apart two views of one instant were when they were too far to be one object, else 0.
  float observe(Track& tr, const RawObject& o, std::uint32_t camera, std::int64_t t, float max_speed) noexcept;
  // `camera`'s view differs by (dx, dy) from the mean of those of `others` (a bit per camera).
  void learn_offset(std::uint32_t camera, std::uint32_t others, float dx, float dy) noexcept;
  void doubled(DoubledViews::Object object, std::uint32_t id, float apart_mm) noexcept;
  // How many of the newest samples the fits take: `velocity_window` frames of a camera (fit()).
  [[nodiscard]] std::uint32_t window(const Track& tr) const noexcept;
  void fit(Track& tr) const noexcept;
  void fill(shm::ObjectState& out, const Track& tr, std::int64_t now, std::uint32_t lost_us) const noexcept;

  config::PerceptionConfig cfg_;
  Track ball_;
  std::array<Track, capacity::kRobotsPerTeam> blue_{};
  std::array<Track, capacity::kRobotsPerTeam> yellow_{};
  std::array<Track, capacity::kObstacles> obstacles_{};
  std::uint64_t frames_ = 0;
  std::int64_t latest_capture_ns_ = 0;
  DoubledViews doubled_;
  std::array<CameraOffset, kAlignedCameras> offsets_{};
  std::array<std::uint64_t, kAlignedCameras> learnt_{};  // views each offset has been moved by
  std::uint32_t cameras_seen_ = 0;  // a bit per camera id < 32 that has sent a detection
};

using CameraOffsets = std::array<PerceptualFilter::CameraOffset, PerceptualFilter::kAlignedCameras>;
// A camera this far off the others (once learnt from kSettledPairs views) is warned about: a few cm
// is what cameras calibrated one by one disagree by; more is a calibration to be done again.
inline constexpr float kFarCameraOffsetMm = 25;
inline constexpr std::uint64_t kSettledPairs = 100;
// "camera 0 +12/-3 mm from 842 views, camera 1 -12/+3 mm from 842 views (x/y, learnt from what two
// cameras see at once; taken off their views)", or empty when nothing has been learnt (one camera,
// or none overlap).
[[nodiscard]] std::string describe_camera_offsets(const CameraOffsets& offsets);
// The cameras over kFarCameraOffsetMm from the cameras' mean, once learnt (a bit per camera id), and
// the largest of their offsets, mm: what `archangel status` says of them.
struct FarCameras {
  std::uint32_t mask = 0;
  float worst_mm = 0;
};
[[nodiscard]] FarCameras far_cameras(const CameraOffsets& offsets) noexcept;
// For each camera over kFarCameraOffsetMm from the cameras' mean, not in `said` (which then has
// it), a warning: "camera 2's calibration is 41 mm off the cameras' mean (x +38, y -15 mm ...".
// When `cameras` (those sending, a bit per id) are two, and so both are as far off their mean, one
// warning for the two: "cameras 0 and 1 disagree by 70 mm where they overlap ...", since which of
// them is off cannot be told.
[[nodiscard]] std::vector<std::string> camera_offset_news(const CameraOffsets& offsets, std::uint32_t& said,
                                                          std::uint32_t cameras);
// Whether the far cameras `far` are the only two cameras there are (`cameras`): then they disagree
// with each other, and which is off cannot be told.
[[nodiscard]] constexpr bool far_pair(std::uint32_t far, std::uint32_t cameras) noexcept {
  return far == cameras && std::popcount(cameras) == 2;
}

}  // namespace archangel::drivers
