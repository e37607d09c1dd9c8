#pragma once
// The system configuration: field, robot kinds, robots, task-manager weights, perception, control
// timing, links, and (for the simulator) the vision model and a challenge scenario. Plain structs
// with defaults (STYLE 2); loaded from XML by load_config() with located diagnostics.
//
// File format (root <archangel>; every element optional, every attribute optional unless noted):
//   <include file="PATH"/>          read another file first (relative to this one; depth <= 8)
//   <field .../> <task_manager .../> <perception .../> <control .../> <simulation .../>
//   <vision .../> <shm .../>        the daemon's world-frame source and shared memory
//   <robot_kind name="K" ...> <offsets .../> <probability .../> <potential_fields .../> </robot_kind>
//   <robot name="R" team=".." id=".." kind="K" root="B" [x y orientation]> <link .../> </robot>
//   <behaviours path="P"/>          behaviour files or directories (repeatable), or
//   <table file="F"/>               a table made by `archangel flatten`
//   <challenge ...> ... </challenge> a simulator scenario (config/challenges/)
// A later element overrides an earlier one attribute by attribute; robot kinds and robots are
// matched by name. docs/configuration.md lists every attribute with its unit and default.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <archangel/shm/capacities.hpp>
#include <archangel/shm/messages.hpp>

#include "archangel/config/diagnostics.hpp"
#include "archangel/config/hash.hpp"

namespace archangel::config {

struct Vec2 {
  float x = 0;
  float y = 0;
};

struct Rect {
  float x = 0;
  float y = 0;
  float width = 0;
  float height = 0;
  [[nodiscard]] bool contains(float px, float py) const noexcept {
    return px >= x && px <= x + width && py >= y && py <= y + height;
  }
};

// Field geometry in the behaviour frame: origin at a corner, x towards their goal (thesis figures).
struct FieldConfig {
  float length = 2740;
  float width = 1520;
  float goal_width = 650;
  float goal_depth = 180;
  float robot_radius = 90;     // thesis 3.2.2 bounding radii by object type
  float obstacle_radius = 100;
  float ball_radius = 40;
  Vec2 our_kicker_kickoff{1120, 760};
  Vec2 our_goalkeeper_kickoff{150, 760};
  [[nodiscard]] float goal_low() const noexcept { return (width - goal_width) / 2; }
  [[nodiscard]] float goal_high() const noexcept { return (width + goal_width) / 2; }
};

struct TaskManagerConfig {
  float weight_applicability = 1.0F;  // A in activation = A*applicability + B*reward (thesis eq. 3.1)
  float weight_reward = 0.5F;         // B
  float hysteresis = 0.05F;           // a challenger must beat the incumbent by more than this
};

struct PerceptionConfig {
  std::uint32_t lost_timeout_us = 250'000;  // an object not seen this long is lost
  std::uint32_t ball_hold_us = 500'000;     // an occluded ball is held this long (thesis 4.2)
  std::uint32_t velocity_window = 6;        // frames of a camera the velocity and turn-rate fits take (perception.cpp, window())
  float max_ball_speed = 8000;              // mm/s; faster jumps are outliers
  float max_robot_speed = 4000;
  // Cameras' calibrations disagree by a few cm where they overlap: each camera's offset from the
  // others is learnt from the objects they see at one instant, and taken off its views.
  bool align_cameras = true;
};

enum class OverrunPolicy : std::uint8_t { skip, resync };

struct ControlConfig {
  std::uint32_t period_us = 10'000;          // control cycle
  std::uint32_t vision_timeout_us = 200'000;  // older newest frame: every robot is stopped
  // Every robot stood this long for want of a fresh frame: said (with why), and again when frames return.
  std::uint32_t standstill_warning_us = 2'000'000;
  OverrunPolicy overrun = OverrunPolicy::skip;
  int priority = 80;                          // SCHED_FIFO priority of the control thread
  int cpu = -1;                               // CPU to pin to, -1: none
  int sender_priority = 70;                   // SCHED_FIFO priority of the sender threads (below the control thread)
  int sender_cpu = -1;
};

enum class Drive : std::uint8_t { holonomic, differential };

struct PotentialFieldConfig {
  float attraction_gain = 4.0F;   // 1/s: commanded speed = gain * distance, before saturation
  float obstacle_gain = 600.0F;   // mm/s at 100 mm clearance from an obstacle ...
  float obstacle_range = 250.0F;  // ... fading to 0 at this clearance (mm, surface to surface)
  float robot_gain = 600.0F;
  float robot_range = 250.0F;
  float ball_gain = 700.0F;
  float ball_range = 180.0F;
  float wall_gain = 300.0F;
  float wall_range = 100.0F;
  float tangential = 0.8F;        // share of each repulsion turned sideways, towards the goal
  bool avoid_ball = false;        // defaults a <control_command> overrides per goto
  bool avoid_obstacles = true;
  bool avoid_robots = true;
};

struct RobotKindConfig {
  std::string name;
  Drive drive = Drive::holonomic;
  float radius = 90;
  float max_speed = 1000;       // mm/s
  float max_accel = 2000;       // mm/s^2
  float max_omega = 6.0F;       // rad/s
  float max_alpha = 30.0F;      // rad/s^2
  float min_turn_radius = 0;    // mm; differential drives that cannot turn on the spot: > 0
  float turn_gain = 6.0F;       // 1/s, heading controller
  float goto_tolerance = 20;    // mm, when a <goto> has no `within`
  bool kicker = false;          // false: a kick is a burst of driving (the thesis's Lego robots)
  float kick_speed = 0;         // mm/s of the ball for a kicker
  std::uint32_t kick_duration_us = 150'000;
  std::array<float, 7> offsets{140, 160, 300, 140, 160, 300, 0};  // behaviours::OffsetLevel order
  std::array<float, 5> probability{0.1F, 0.3F, 0.5F, 0.7F, 0.9F};  // behaviours::ProbabilityLevel order
  float alignment_tolerance_rad = 0.2618F;  // 15 degrees
  float facing_tolerance_rad = 0.5236F;     // 30 degrees
  PotentialFieldConfig fields;
  Location loc;  // the last <robot_kind> element that set it
};

enum class LinkType : std::uint8_t { none, sim, grsim, serial, power_functions, rcx, ssl_sim };

struct LinkConfig {
  LinkType type = LinkType::none;
  std::string device;       // tty or LIRC device
  std::string address = "127.0.0.1";
  std::uint16_t port = 20011;              // grsim; ssl_sim: 10301 blue, 10302 yellow unless port_set
  bool port_set = false;                    // <link port> was given
  // grsim: where grSim says the team's robots' status (ball contact, kicks): 30011 blue, 30012
  // yellow unless status_port_set; 0 (<link status_port="0">): not read.
  std::uint16_t status_port = 0;
  bool status_port_set = false;
  std::uint32_t baud = 115200;
  std::uint8_t channel = 0;                 // Power Functions / RCX channel
  std::uint32_t sequencing = 0;             // queued commands a sender runs in order; 0 = latest only
  std::uint32_t interval_us = 20'000;       // sender period
  std::uint32_t keep_alive_us = 500'000;    // no new command this long: resend the last
  std::uint32_t stop_after_us = 1'000'000;  // no new command this long: send stop
  std::string sender;                       // robots with the same sender name share one thread
};

// Where `archangel run` gets its world frames (they always reach the control thread through
// shared memory): `udp` - a vision thread of `run` receives SSL-Vision / grSim packets and
// publishes the frames; `shm` - another process (`archangel vision`) publishes them; `sim` - the
// field simulator runs inside `run` as the world (the embedded default; links of type sim).
enum class VisionSource : std::uint8_t { udp, shm, sim };

struct VisionConfig {
  VisionSource source = VisionSource::udp;
  std::string address = "224.5.23.2";  // ssl-vision's multicast group; 127.0.0.1 or a unicast address also work
  std::uint16_t port = 10006;          // ssl-vision 10006, grSim 10020
  std::string interface = "0.0.0.0";   // multicast: the interface's IPv4 address
  // The vision system's address: datagrams from any other are dropped (counted). Empty: the first
  // sender of a wrapper packet is taken and the others dropped (two fields on one group and port).
  std::string sender;
  float scale = 1;                     // behaviour mm per vision mm; 0: fit the field from the geometry packets
  bool flip = false;                   // we attack towards the vision frame's -x
  std::uint32_t max_datagram = 65536;  // larger datagrams are dropped (counted)
  // A camera that has sent detections and then none for this long is silent (said, and in the status).
  // Its range in ms fits the 16 bits the vision process's status holds it in.
  static constexpr std::uint32_t kCameraSilentMinMs = 100, kCameraSilentMaxMs = 60'000;
  std::uint32_t camera_silent_us = 1'000'000;
  Location loc;
};

enum class RouDiMode : std::uint8_t { in_process, external };

struct ShmConfig {
  RouDiMode roudi = RouDiMode::in_process;  // external: the iox-roudi daemon (deployment)
  std::string app_name = "archangel";       // unique per process on one RouDi
};

struct RobotConfig {
  std::string name;
  shm::Team team = shm::Team::blue;
  std::uint32_t id = 0;
  std::string kind;     // a RobotKindConfig name
  std::string root;     // behaviour the robot starts from
  Vec2 start{};         // simulator start pose
  float start_orientation = 0;  // rad
  LinkConfig link;
  Location loc;
};

struct SimulationConfig {
  std::uint64_t seed = 1;
  std::uint32_t physics_hz = 1000;
  std::uint32_t vision_hz = 60;
  std::uint32_t vision_latency_us = 20'000;
  // Each camera frame arrives up to this much later again (uniform, per frame, from its own stream of
  // the seed), as an image takes its camera's processing longer or shorter: frames of cameras that
  // capture less than this apart may then arrive out of the order they were captured in.
  std::uint32_t vision_jitter_us = 0;
  float position_noise_mm = 2.0F;
  float orientation_noise_rad = 0.01F;
  float dropout = 0.01F;               // chance an object is missing from a frame
  bool occlusion = true;               // robots hide the ball from an angled camera
  float camera_x = 1370;               // the one camera's place (cameras = 1)
  float camera_y = -1200;
  float camera_height = 2500;          // mm above the field
  // 1: the one angled camera at camera_x/y; 2, 4, 6 or 8: overhead cameras in a grid of cells over
  // the field (2 x 1, 2 x 2, 3 x 2, 4 x 2), each seeing its cell and camera_overlap_mm into each
  // neighbour's, each with its own fixed calibration error (per seed).
  std::uint32_t cameras = 1;
  float camera_overlap_mm = 300;
  float camera_calibration_mm = 0;     // the error's standard deviation, per axis
  std::uint32_t camera_skew_us = 0;    // camera k captures k times this after camera 0 (0: synchronised)
  float robot_height = 150;
  float ball_rolling_friction = 300;   // mm/s^2
  float ball_restitution = 0.3F;       // ball off a robot
  float wall_restitution = 0.6F;       // ball off a wall
};

enum class ChallengeKind : std::uint8_t { racetrack, treasure_hunt, obstacle_run, goal_scoring, passing };

struct RandomObjects {
  std::uint32_t count = 0;
  Rect region;
  float min_separation = 300;  // mm between centres (and from robots' start poses)
};

struct PassingSide {
  std::string robot;
  Rect half;
  Rect dribble_quadrant;  // where the ball must have been since receiving it
};

struct ChallengeConfig {
  std::string name;
  ChallengeKind kind = ChallengeKind::goal_scoring;
  double seconds = 120;
  std::optional<Vec2> ball;                  // start position
  std::optional<Rect> ball_region;           // random placements (goal scoring: after a goal)
  std::uint32_t replace_delay_us = 1'000'000;
  // A ball that has not moved for this long (and is in no goal) is put at a random free spot of
  // ball_region, as the person at the field frees a ball stuck in a corner. 0: never.
  std::uint32_t stuck_ball_us = 0;
  std::vector<Vec2> obstacles;               // fixed
  RandomObjects random_obstacles;
  RandomObjects treasures;
  float treasure_radius = 100;               // on a treasure = centre within this
  std::uint32_t dwell_us = 5'000'000;
  std::vector<Vec2> checkpoints;             // racetrack gates, in order
  float checkpoint_radius = 150;
  std::vector<Rect> islands;                 // racetrack: entering one is a corner cut
  std::vector<Rect> zones;                   // obstacle run end zones
  std::vector<RobotConfig> static_robots;    // e.g. a static goalkeeper
  std::vector<PassingSide> passing;
  Location loc;
};

struct SystemConfig {
  FieldConfig field;
  TaskManagerConfig task_manager;
  PerceptionConfig perception;
  ControlConfig control;
  SimulationConfig simulation;
  VisionConfig vision;
  ShmConfig shm;
  std::vector<RobotKindConfig> kinds;
  std::vector<RobotConfig> robots;
  std::vector<std::string> behaviour_paths;  // resolved relative to the file that names them
  std::string table_file;
  std::optional<ChallengeConfig> challenge;
  std::vector<std::string> files;  // every file read, in order
  // Over the content of every file read, in order (config::fnv1a64): names this configuration in
  // recordings, so a replay can say when it is given another.
  std::uint64_t source_hash = fnv1a64("archangel-configuration");

  [[nodiscard]] const RobotKindConfig* kind(const std::string& name) const noexcept;
};

// Loads a configuration file (and its includes). Returns nothing when it has errors (reported).
struct LoadOptions {
  // Whether the command loads the behaviours the configuration names (its <behaviours path>s or
  // <table file>): then one that is not there is a warning at its attribute. False for a command
  // given other behaviours instead, or needing none (vision, record).
  bool behaviours = true;
};
[[nodiscard]] std::optional<SystemConfig> load_config(const std::string& path, Diagnostics& diags,
                                                      const LoadOptions& options = {});
// The same from text, for tests; includes resolve relative to `base_dir`.
[[nodiscard]] std::optional<SystemConfig> parse_config(const std::string& name, const std::string& text,
                                                       const std::string& base_dir, Diagnostics& diags);

}  // namespace archangel::config
