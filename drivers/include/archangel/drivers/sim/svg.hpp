#pragma once
// A picture of a run (`archangel sim --svg FILE`, `archangel replay FILE --svg PICTURE`), for
// behaviour authors and for looking back at a run on the field: the field with
// the challenge's fixed parts (goals, track islands and checkpoints, end zones, obstacles,
// treasures, static robots), the ball's path, each robot's path coloured by the behaviour that
// drove it (a legend names them), where each robot started and ended, and every debug primitive
// the behaviours drew (draw_env) during the run. Positions are the simulator's truth (or, from a
// recording, what vision saw), sampled every 100 ms and at every change of behaviour. Plain SVG
// 1.1: any browser shows it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/rt/controller.hpp>

namespace archangel::drivers {
class RecordingReader;
}

namespace archangel::drivers::sim {

class Simulator;

class SvgPlot {
 public:
  SvgPlot(const config::SystemConfig& cfg, const behaviours::Table& table);

  // One moment of a run: where each robot is (not drawn while unseen), whether it was stopped
  // for want of a fresh frame, its decision (what runs, what it drew); and the ball.
  struct RobotAt {
    bool seen = false;
    float x = 0;
    float y = 0;
    float theta = 0;
    bool stopped = false;
    const behaviours::Decision* decision = nullptr;
  };
  struct Obstacle {
    float x = 0;
    float y = 0;
    float radius = 0;
    bool solid = true;  // treasures are not
  };
  // The obstacles, treasures and static robots, once, before the first moment.
  void fixed(const std::vector<Obstacle>& obstacles);
  // `robots` in the configuration's order (its names label them).
  void moment(double t, const std::vector<RobotAt>& robots, bool ball_seen, float ball_x, float ball_y);

  // A simulated run, after each control cycle (RunOptions::on_cycle): the simulator's truth.
  void cycle(double t, const rt::Controller& controller, const Simulator& sim);
  // A recording of control cycles as it was recorded: what vision saw of each robot (found by the
  // configuration's team and id for its name) and what ran on it; the obstacles of its first frame.
  // Streamed: the reader fresh from its head, read to its end (or its first damaged record).
  void recording(RecordingReader& reader);
  // A replay of world frames (`archangel record`), after each of its control cycles: what vision
  // saw of each robot (the configuration's team and id) and what the replay's controller decided
  // on it; the obstacles of the first frame.
  void replayed(double t, const rt::Controller& controller, const shm::WorldFrame* frame);

  // The picture, with its title.
  [[nodiscard]] std::string finish(const std::string& title) const;

 private:
  struct Point {
    float x = 0;
    float y = 0;
  };
  struct Segment {  // a stretch of one robot's path under one behaviour
    std::size_t behaviour = 0;  // index into behaviours_
    std::vector<Point> points;
  };
  // The obstacles a frame shows, as the fixed parts (once); a robot as a frame shows it.
  void fixed_from(const shm::WorldFrame& f);
  static RobotAt seen_in(const shm::WorldFrame* f, const config::RobotConfig* robot, bool stopped,
                         const behaviours::Decision* decision);
  struct Path {
    std::string name;
    shm::Team team = shm::Team::blue;
    std::vector<Segment> segments;
    Point end;
    float end_theta = 0;
  };

  const config::SystemConfig& cfg_;
  const behaviours::Table& table_;
  double next_sample_ = 0;
  bool fixed_taken_ = false;
  bool fixed_from_frame_ = false;  // fixed_from() has drawn a frame's obstacles
  std::vector<Path> robots_;
  std::vector<std::vector<Point>> ball_;  // broken where it was put elsewhere by hand (after a goal)
  std::vector<std::string> behaviours_;  // the leaf behaviours seen, in order of appearance
  std::vector<Obstacle> obstacles_;
  std::vector<RobotAt> scratch_;  // cycle()'s moment, kept so a run does not allocate one per cycle
  std::vector<behaviours::DrawPrimitive> drawn_;  // every distinct primitive drawn, at most kMaxDrawn
  static constexpr std::size_t kMaxDrawn = 256;
};

}  // namespace archangel::drivers::sim
