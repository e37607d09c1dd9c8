#pragma once
// A picture of a lockstep run (`archangel sim --svg FILE`), for behaviour authors: the field with
// the challenge's fixed parts (goals, track islands and checkpoints, end zones, obstacles,
// treasures, static robots), the ball's path, each robot's path coloured by the behaviour that
// drove it (a legend names them), where each robot started and ended, and every debug primitive
// the behaviours drew (draw_env) during the run. Positions are the simulator's truth, sampled
// every 100 ms and at every change of behaviour. Plain SVG 1.1: any browser shows it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/rt/controller.hpp>

namespace archangel::drivers::sim {

class Simulator;
struct Score;

class SvgPlot {
 public:
  SvgPlot(const config::SystemConfig& cfg, const behaviours::Table& table);
  // After each control cycle of the run (RunOptions::on_cycle).
  void cycle(double t, const rt::Controller& controller, const Simulator& sim);
  // The picture, titled with the score.
  [[nodiscard]] std::string finish(const Score& score) const;

 private:
  struct Point {
    float x = 0;
    float y = 0;
  };
  struct Segment {  // a stretch of one robot's path under one behaviour
    std::size_t behaviour = 0;  // index into behaviours_
    std::vector<Point> points;
  };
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
  std::vector<Path> robots_;
  std::vector<std::vector<Point>> ball_;  // broken where it was put elsewhere by hand (after a goal)
  std::vector<std::string> behaviours_;  // the leaf behaviours seen, in order of appearance
  struct Circle {
    Point c;
    float r = 0;
    bool solid = true;
  };
  std::vector<Circle> obstacles_;  // as placed at the start (treasures are not solid)
  std::vector<behaviours::DrawPrimitive> drawn_;  // every distinct primitive drawn, at most kMaxDrawn
  static constexpr std::size_t kMaxDrawn = 256;
};

}  // namespace archangel::drivers::sim
