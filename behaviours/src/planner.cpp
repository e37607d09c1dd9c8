#include "archangel/behaviours/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace archangel::behaviours {

namespace {

constexpr std::uint32_t kInfinite = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kBandFactor = 8;
constexpr int kLookahead = 30;  // cells

std::uint64_t mix(std::uint64_t h, std::uint64_t v) noexcept {
  h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return h;
}

}  // namespace

PathPlanner::PathPlanner(float field_length, float field_width, float robot_radius, float margin)
    : length_(field_length), width_(field_width), robot_radius_(robot_radius), margin_(margin) {
  cell_ = std::max(40.0F, std::max(field_length, field_width) / static_cast<float>(kMaxSide));
  nx_ = std::clamp(static_cast<int>(std::ceil(field_length / cell_)), 1, kMaxSide);
  ny_ = std::clamp(static_cast<int>(std::ceil(field_width / cell_)), 1, kMaxSide);
  stride_ = nx_ + 2;
  neighbour_ = {1, -1, stride_, -stride_, stride_ + 1, -stride_ + 1, stride_ - 1, -stride_ - 1};
  const auto n = static_cast<std::size_t>(stride_ * (ny_ + 2));
  // The walls, once: the robot's centre must stay a radius away; the band keeps it clear. The
  // border stays blocked.
  walls_.assign(n, kBlocked);
  const float wall_block = robot_radius_ + 5;
  const float wall_band = robot_radius_ + margin_;
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const Vec c = centre_of(index(x, y));
      const float d = std::min({c.x, length_ - c.x, c.y, width_ - c.y});
      walls_[static_cast<std::size_t>(index(x, y))] = d < wall_block ? kBlocked : (d < wall_band ? kBand : kFree);
    }
  }
  grid_ = walls_;
  cost_.assign(n, kInfinite);
  entries_.resize(8 * n + 1);
}

int PathPlanner::cell_of(Vec p) const noexcept {
  const int x = std::clamp(static_cast<int>(p.x / cell_), 0, nx_ - 1);
  const int y = std::clamp(static_cast<int>(p.y / cell_), 0, ny_ - 1);
  return index(x, y);
}

Vec PathPlanner::centre_of(int cell) const noexcept {
  return {(static_cast<float>(x_of(cell)) + 0.5F) * cell_, (static_cast<float>(y_of(cell)) + 0.5F) * cell_};
}

std::uint64_t PathPlanner::key(Vec goal, const Disc* discs, std::size_t count) const noexcept {
  std::uint64_t h = mix(0, static_cast<std::uint64_t>(cell_of(goal)));
  for (std::size_t i = 0; i < count; ++i) {
    h = mix(h, static_cast<std::uint64_t>(cell_of(discs[i].centre)));
    h = mix(h, static_cast<std::uint64_t>(discs[i].radius));
  }
  return mix(h, count);
}

void PathPlanner::rasterize(const Disc* discs, std::size_t count) noexcept {
  std::copy(walls_.begin(), walls_.end(), grid_.begin());
  for (std::size_t i = 0; i < count; ++i) {
    const Disc& disc = discs[i];
    const float block = disc.radius + robot_radius_ + 5;
    const float band = disc.radius + robot_radius_ + margin_;
    const int x0 = std::max(0, static_cast<int>((disc.centre.x - band) / cell_));
    const int x1 = std::min(nx_ - 1, static_cast<int>((disc.centre.x + band) / cell_));
    const int y0 = std::max(0, static_cast<int>((disc.centre.y - band) / cell_));
    const int y1 = std::min(ny_ - 1, static_cast<int>((disc.centre.y + band) / cell_));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const int cell = index(x, y);
        const float d = norm(centre_of(cell) - disc.centre);
        auto& g = grid_[static_cast<std::size_t>(cell)];
        if (d < block) {
          g = kBlocked;
        } else if (d < band && g == kFree) {
          g = kBand;
        }
      }
    }
  }
}

void PathPlanner::dijkstra(int goal) noexcept {
  std::fill(cost_.begin(), cost_.end(), kInfinite);
  buckets_.fill(-1);
  std::int32_t used = 0;
  std::int64_t pending = 0;  // entries not yet taken out
  const auto push = [&](std::int32_t cell, std::uint32_t cost) {
    auto& head = buckets_[cost % buckets_.size()];
    entries_[static_cast<std::size_t>(used)] = {cell, head};
    head = used++;
    ++pending;
  };
  cost_[static_cast<std::size_t>(goal)] = 0;
  push(goal, 0);
  static constexpr std::uint32_t kStep[8] = {5, 5, 5, 5, 7, 7, 7, 7};
  static_assert(7 * kBandFactor <= kMaxStep);
  // Every entry's cost lies in [d, d + kMaxStep] while bucket d is worked, so the ring never mixes
  // two costs in one bucket; cells come out in order of cost, as from a heap.
  for (std::uint32_t d = 0; pending > 0; ++d) {
    auto& head = buckets_[d % buckets_.size()];
    while (head >= 0) {
      const Entry e = entries_[static_cast<std::size_t>(head)];
      head = e.next;
      --pending;
      if (cost_[static_cast<std::size_t>(e.cell)] != d) continue;  // improved since: a stale entry
      for (int k = 0; k < 8; ++k) {
        const int next = e.cell + neighbour_[static_cast<std::size_t>(k)];  // the border is blocked
        const std::uint8_t g = grid_[static_cast<std::size_t>(next)];
        if (g == kBlocked) continue;
        const std::uint32_t c = d + kStep[k] * (g == kBand ? kBandFactor : 1u);
        if (c >= cost_[static_cast<std::size_t>(next)]) continue;
        cost_[static_cast<std::size_t>(next)] = c;
        push(next, c);
      }
    }
  }
}

bool PathPlanner::segment_clear(Vec a, Vec b) const noexcept {
  const float wall = robot_radius_ + margin_;
  if (b.x < wall || b.y < wall || b.x > length_ - wall || b.y > width_ - wall) return false;
  const Vec ab = b - a;
  const float ab2 = norm2(ab);
  for (std::size_t i = 0; i < disc_count_; ++i) {
    const Disc& d = discs_[i];
    const float band = d.radius + robot_radius_ + margin_;
    const float t = ab2 > 0 ? std::clamp(dot(d.centre - a, ab) / ab2, 0.0F, 1.0F) : 0.0F;
    const float closest = norm(d.centre - (a + ab * t));
    const float start = norm(d.centre - a);
    if (closest < band && closest < start - 1.0F) return false;
  }
  return true;
}

PathPlanner::Result PathPlanner::plan(Vec from, Vec goal, const Disc* discs, std::size_t count) noexcept {
  Result r;
  r.waypoint = goal;
  r.path_length = norm(goal - from);
  count = std::min(count, kMaxDiscs);
  // The straight way is clear when, for every disc it passes, it keeps the disc's safety band (the
  // band the grid costs, so "direct" and "planned" agree) — or only its hard core when the goal
  // itself lies beside the disc. Where the robot already is inside a band, only getting closer
  // than it is counts.
  bool blocked = false;
  const Vec ab = goal - from;
  const float ab2 = norm2(ab);
  for (std::size_t i = 0; i < count && !blocked; ++i) {
    const Disc& d = discs[i];
    const float band = d.radius + robot_radius_ + margin_;
    const float hard = d.radius + robot_radius_ + 5;
    const float reach = norm(goal - d.centre) < band ? hard : band;
    const float t = ab2 > 0 ? std::clamp(dot(d.centre - from, ab) / ab2, 0.0F, 1.0F) : 0.0F;
    const float closest = norm(d.centre - (from + ab * t));
    if (closest < reach && closest < norm(d.centre - from) - 1.0F) blocked = true;
  }
  if (!blocked) {
    has_committed_ = false;
    return r;
  }

  r.direct = false;
  std::copy(discs, discs + count, discs_.begin());
  disc_count_ = count;
  const std::uint64_t k = key(goal, discs, count);
  if (!valid_ || k != key_) {
    rasterize(discs, count);
    dijkstra(cell_of(goal));
    if (!valid_ || cell_of(goal) != cell_of(committed_goal_)) has_committed_ = false;
    key_ = k;
    valid_ = true;
    ++replans_;
  }
  committed_goal_ = goal;
  int cell = cell_of(from);
  if (cost_[static_cast<std::size_t>(cell)] == kInfinite) {
    // Pressed into an obstacle's core (or a wall's): start from the cheapest cell nearby, which
    // leads out of it.
    std::uint32_t best_cost = kInfinite;
    const int cx = x_of(cell);
    const int cy = y_of(cell);
    for (int dy = -4; dy <= 4; ++dy) {
      for (int dx = -4; dx <= 4; ++dx) {
        const int x = cx + dx;
        const int y = cy + dy;
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
        const int n = index(x, y);
        const std::uint32_t c = cost_[static_cast<std::size_t>(n)];
        if (c == kInfinite) continue;
        const auto ring = static_cast<std::uint32_t>(5 * std::max(std::abs(dx), std::abs(dy)));
        if (c + ring < best_cost) {
          best_cost = c + ring;
          cell = n;
        }
      }
    }
    if (best_cost == kInfinite) {
      r.found = false;
      return r;
    }
    r.waypoint = centre_of(cell);
    committed_ = r.waypoint;
    has_committed_ = true;
    r.path_length = static_cast<float>(best_cost) * cell_ / 5.0F;
    return r;
  }
  // Keep following the committed waypoint while it is in sight, still closer to the goal than the
  // robot, and not yet reached.
  if (has_committed_ && norm(committed_ - from) > 2.0F * cell_ && segment_clear(from, committed_) &&
      cost_at(committed_) < cost_[static_cast<std::size_t>(cell)]) {
    r.waypoint = committed_;
    r.path_length = static_cast<float>(cost_[static_cast<std::size_t>(cell)]) * cell_ / 5.0F;
    return r;
  }
  Vec best = centre_of(cell);
  for (int step = 0; step < kLookahead; ++step) {
    const std::uint32_t here = cost_[static_cast<std::size_t>(cell)];
    if (here == 0) {
      best = goal;
      break;
    }
    int next = cell;
    std::uint32_t lowest = here;
    for (int d = 0; d < 8; ++d) {
      const int n = cell + neighbour_[static_cast<std::size_t>(d)];  // the border's cost is infinite
      if (cost_[static_cast<std::size_t>(n)] < lowest) {
        lowest = cost_[static_cast<std::size_t>(n)];
        next = n;
      }
    }
    if (next == cell) break;
    cell = next;
    const Vec c = centre_of(cell);
    if (segment_clear(from, c)) best = c;
  }
  r.waypoint = best;
  committed_ = best;
  has_committed_ = true;
  r.path_length = static_cast<float>(cost_[static_cast<std::size_t>(cell_of(from))]) * cell_ / 5.0F;
  return r;
}

}  // namespace archangel::behaviours
