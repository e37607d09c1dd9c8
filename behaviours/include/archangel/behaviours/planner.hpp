#pragma once
// The path planner (thesis 3.2.3, "action sequencing": an on-demand component that finds the way
// from the robot to a destination). Potential fields alone have local minima — a robot can be
// trapped in a pocket between an obstacle and a wall — so when the straight way to the goal is
// blocked, motion asks this planner where to head instead:
//
//  - the field is a grid (cells of at least 40 mm, at most 128 x 128); every object the robot must
//    avoid is a disc inflated by the robot's radius: cells inside (radius + 5 mm) are impassable,
//    cells within a further safety band cost 8x, so paths keep clear where they can and a robot
//    that starts inside the band can still get out;
//  - Dijkstra from the goal cell (8-connected, costs 5 and 7; a ring of buckets for its queue, as
//    the costs are small integers) gives every cell its distance to the goal: a navigation
//    function without local minima;
//  - the robot heads for the farthest cell of its descent path (up to 1.2 m ahead) that it can
//    reach in a straight line keeping every safety band ("string pulling").
// The distance field depends only on the goal and the obstacles, so it is kept until either
// changes (a static obstacle course is planned once per goal). A waypoint, once chosen, is kept
// while it stays in sight and downhill of the robot: where both ways round an obstacle cost about
// the same, the robot does not switch sides from one cycle to the next.
//
// Threading: one planner per robot, used by the control thread; everything is allocated in the
// constructor; waypoint() is noexcept and does not allocate.
#include <array>
#include <cstdint>
#include <vector>

#include "archangel/behaviours/geometry.hpp"

namespace archangel::behaviours {

struct Disc {
  Vec centre;
  float radius = 0;  // the object's own radius
};

class PathPlanner {
 public:
  static constexpr std::size_t kMaxDiscs = 64;
  static constexpr int kMaxSide = 128;

  // `robot_radius`: the planning robot's; `margin`: the safety band beyond contact.
  PathPlanner(float field_length, float field_width, float robot_radius, float margin);

  struct Result {
    bool direct = true;   // the straight way is clear: head for the goal itself
    bool found = true;    // a way exists (otherwise head for the goal and let the field cope)
    Vec waypoint;
    float path_length = 0;  // mm along the planned way (for braking)
  };

  [[nodiscard]] Result plan(Vec from, Vec goal, const Disc* discs, std::size_t count) noexcept;

  [[nodiscard]] std::uint64_t replans() const noexcept { return replans_; }

  // The grid of the last replan, for tests and diagnostics: columns x rows cells of cell_size()
  // mm; a cell is 0 free, 1 in a safety band (its steps cost 8x), 2 blocked; its distance to the
  // goal in steps of 5 (side) and 7 (diagonal), or UINT32_MAX where the goal cannot be reached.
  [[nodiscard]] int columns() const noexcept { return nx_; }
  [[nodiscard]] int rows() const noexcept { return ny_; }
  [[nodiscard]] float cell_size() const noexcept { return cell_; }
  [[nodiscard]] int cell_kind(int x, int y) const noexcept { return grid_[static_cast<std::size_t>(index(x, y))]; }
  [[nodiscard]] std::uint32_t distance(int x, int y) const noexcept { return cost_[static_cast<std::size_t>(index(x, y))]; }

 private:
  enum Cell : std::uint8_t { kFree = 0, kBand = 1, kBlocked = 2 };
  // The grid has a border of blocked cells around the field, so a cell's 8 neighbours are fixed
  // offsets (kNeighbour order: +x, -x, +y, -y, then the diagonals) with no bounds to check.
  [[nodiscard]] int index(int x, int y) const noexcept { return (y + 1) * stride_ + x + 1; }
  [[nodiscard]] int x_of(int cell) const noexcept { return cell % stride_ - 1; }
  [[nodiscard]] int y_of(int cell) const noexcept { return cell / stride_ - 1; }
  [[nodiscard]] int cell_of(Vec p) const noexcept;
  [[nodiscard]] Vec centre_of(int cell) const noexcept;
  // The straight segment keeps every disc's safety band and stays on the field (analytic, not on
  // the grid, so a path cannot cut into a band by a cell's width). A disc `a` already lies in
  // only counts where the segment gets closer to it than `a` is.
  [[nodiscard]] bool segment_clear(Vec a, Vec b) const noexcept;
  [[nodiscard]] std::uint32_t cost_at(Vec p) const noexcept { return cost_[static_cast<std::size_t>(cell_of(p))]; }
  void rasterize(const Disc* discs, std::size_t count) noexcept;
  void dijkstra(int goal) noexcept;
  [[nodiscard]] std::uint64_t key(Vec goal, const Disc* discs, std::size_t count) const noexcept;

  float length_;
  float width_;
  float robot_radius_;
  float margin_;
  float cell_;
  int nx_;
  int ny_;
  int stride_;                       // nx_ + 2: a row of the bordered grid
  std::array<int, 8> neighbour_{};   // index offsets of the 8 neighbours
  std::vector<std::uint8_t> walls_;  // the grid with the walls alone (made once)
  std::vector<std::uint8_t> grid_;
  std::vector<std::uint32_t> cost_;
  // Dijkstra's queue: the step costs are small integers (at most kMaxStep), so a ring of
  // kMaxStep + 1 buckets of equal cost (Dial's algorithm) replaces a heap. Entries are cells in
  // lists threaded through entries_ (a cell is entered again when its cost improves; the stale
  // entry is skipped when its bucket comes up). At most 8 entries per cell settled, plus the goal.
  static constexpr std::uint32_t kMaxStep = 7 * 8;
  struct Entry {
    std::int32_t cell;
    std::int32_t next;  // index into entries_, -1: end of the bucket
  };
  std::vector<Entry> entries_;
  std::array<std::int32_t, kMaxStep + 1> buckets_{};  // first entry of each bucket, -1: empty
  std::array<Disc, kMaxDiscs> discs_{};
  std::size_t disc_count_ = 0;
  std::uint64_t key_ = 0;
  bool valid_ = false;
  Vec committed_;  // the waypoint being followed, kept while visible and downhill
  Vec committed_goal_;
  bool has_committed_ = false;
  std::uint64_t replans_ = 0;
};

}  // namespace archangel::behaviours
