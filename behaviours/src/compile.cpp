#include "archangel/behaviours/compile.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

namespace archangel::behaviours {

namespace {

class Flattener {
 public:
  Flattener(const BehaviourSet& set, const Resolution& res) : set_(set), res_(res) {}

  Table run() {
    t_.source_hash = set_.source_hash;
    for (std::uint32_t k = 0; k < set_.files.size(); ++k) {
      t_.files.push_back(set_.files[k].path);
      file_index_.emplace(set_.files[k].file_id, k);
    }
    const auto n = static_cast<std::uint32_t>(set_.behaviours.size());
    // Target-list slots, in behaviour order.
    slot_of_owner_.assign(n, kNoIndex);
    for (std::uint32_t i = 0; i < n; ++i) {
      const auto& decl = set_.behaviours[i].target_list;
      if (!decl) continue;
      slot_of_owner_[i] = static_cast<std::uint32_t>(t_.target_lists.size());
      t_.target_lists.push_back({i, decl->of_type, decl->sort_by, static_cast<std::uint8_t>(decl->updatable)});
    }
    // Behaviour names first so that name index i is behaviour i; states are laid out contiguously
    // per behaviour before any transition refers to them.
    t_.behaviours.resize(n);
    std::uint32_t next_state = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      t_.behaviours[i].name = intern(set_.behaviours[i].name);
      const auto count = static_cast<std::uint32_t>(set_.behaviours[i].execute.states.size());
      t_.behaviours[i].states = {next_state, count};
      next_state += count;
    }
    t_.states.resize(next_state);
    for (std::uint32_t i = 0; i < n; ++i) behaviour(i);
    t_.roots = res_.roots;
    return std::move(t_);
  }

 private:
  std::uint32_t intern(const std::string& s) {
    const auto [it, fresh] = names_.emplace(s, static_cast<std::uint32_t>(t_.names.size()));
    if (fresh) t_.names.push_back(s);
    return it->second;
  }

  SourceRef src(const Location& l) const {
    const auto it = file_index_.find(l.file);
    return {it == file_index_.end() ? kNoIndex : it->second, l.line, l.column};
  }

  std::uint32_t position(const Position& p) {
    FlatPosition f;
    f.kind = p.kind;
    switch (p.kind) {
      case PositionKind::absolute:
        f.x = static_cast<float>(p.x);
        f.y = static_cast<float>(p.y);
        if (p.orientation_deg) {
          f.flags |= flag::kHasOrientation;
          f.orientation = static_cast<float>(*p.orientation_deg * std::numbers::pi / 180.0);
        }
        break;
      case PositionKind::reference:
        f.reference = p.reference;
        break;
      case PositionKind::relative_ref_focus:
      case PositionKind::relative_abs_focus:
        f.reference = p.reference;
        if (p.kind == PositionKind::relative_ref_focus) {
          f.focus_ref = p.focus_ref;
        } else {
          f.x = static_cast<float>(p.focus_x);
          f.y = static_cast<float>(p.focus_y);
        }
        if (p.offset.is_level) {
          f.flags |= flag::kOffsetIsLevel;
          f.offset_level = p.offset.level;
        } else {
          f.offset_mm = static_cast<float>(p.offset.mm);
        }
        break;
    }
    const std::string key = position_key(p);
    const auto [it, fresh] = positions_.emplace(key, static_cast<std::uint32_t>(t_.positions.size()));
    if (fresh) t_.positions.push_back(f);
    return it->second;
  }

  std::uint32_t test(const Test& x) {
    FlatTest f;
    f.subject = x.subject;
    if (x.subject == TestSubject::shot_on_goal) {
      if (x.facing_goal) f.flags |= flag::kFacing;
      if (x.probability.is_level) {
        f.flags |= flag::kProbabilityIsLevel;
        f.level = x.probability.level;
      } else {
        f.probability = static_cast<float>(x.probability.value);
      }
    } else {
      if (x.position) f.position = position(*x.position);
      if (x.within) {
        f.flags |= flag::kWithin;
        f.within = static_cast<float>(*x.within);
      }
      if (x.farther_than) {
        f.flags |= flag::kFarther;
        f.farther = static_cast<float>(*x.farther_than);
      }
      if (x.rect) {
        f.flags |= flag::kRect;
        if (x.rect->inside) f.flags |= flag::kRectInside;
        f.x0 = static_cast<float>(x.rect->x);
        f.y0 = static_cast<float>(x.rect->y);
        f.x1 = static_cast<float>(x.rect->x + x.rect->width);
        f.y1 = static_cast<float>(x.rect->y + x.rect->height);
      }
      if (x.is_found) f.flags |= *x.is_found ? flag::kFoundTrue : flag::kFoundFalse;
    }
    std::string key = test_key(x);
    if (f.position != kNoIndex) key += "#" + std::to_string(f.position);
    const auto [it, fresh] = tests_.emplace(key, static_cast<std::uint32_t>(t_.tests.size()));
    if (fresh) t_.tests.push_back(f);
    return it->second;
  }

  Span conditions(const std::vector<Condition>& cs) {
    // Tests first (they may add positions), then the conditions as one contiguous run.
    std::vector<FlatCondition> flat;
    for (const auto& c : cs) {
      FlatCondition f;
      f.met = c.met ? 1 : 0;
      f.tests.first = static_cast<std::uint32_t>(t_.condition_tests.size());
      double delta = 0;
      for (const auto& x : c.tests) {
        t_.condition_tests.push_back(test(x));
        delta += x.delta;
      }
      f.tests.count = static_cast<std::uint32_t>(c.tests.size());
      f.delta = static_cast<float>(delta);
      flat.push_back(f);
    }
    const Span s{static_cast<std::uint32_t>(t_.conditions.size()), static_cast<std::uint32_t>(flat.size())};
    t_.conditions.insert(t_.conditions.end(), flat.begin(), flat.end());
    return s;
  }

  Span actions(const std::vector<Action>& as) {
    std::vector<FlatAction> flat;
    for (const auto& a : as) {
      FlatAction f;
      f.kind = a.kind;
      f.direction = a.direction;
      f.kick = a.kick;
      if (a.kind == ActionKind::go_to || a.kind == ActionKind::turn) f.position = position(a.target);
      if (a.within) {
        f.control |= flag::kWithinSet;
        f.within = static_cast<float>(*a.within);
      }
      if (a.control) {
        const auto& c = *a.control;
        if (c.avoid_ball) f.control |= flag::kAvoidBallSet | (*c.avoid_ball ? flag::kAvoidBall : 0);
        if (c.avoid_obstacles) f.control |= flag::kAvoidObstaclesSet | (*c.avoid_obstacles ? flag::kAvoidObstacles : 0);
        if (c.avoid_robots) f.control |= flag::kAvoidRobotsSet | (*c.avoid_robots ? flag::kAvoidRobots : 0);
        if (c.max_speed) {
          f.control |= flag::kMaxSpeedSet;
          f.max_speed = static_cast<float>(*c.max_speed);
        }
      }
      flat.push_back(f);
    }
    const Span s{static_cast<std::uint32_t>(t_.actions.size()), static_cast<std::uint32_t>(flat.size())};
    t_.actions.insert(t_.actions.end(), flat.begin(), flat.end());
    return s;
  }

  Span draw(const std::vector<DrawItem>& items) {
    const Span s{static_cast<std::uint32_t>(t_.draw.size()), static_cast<std::uint32_t>(items.size())};
    for (const auto& d : items) {
      t_.draw.push_back({d.kind, d.colour, static_cast<float>(d.a), static_cast<float>(d.b), static_cast<float>(d.c),
                         static_cast<float>(d.d)});
    }
    return s;
  }

  std::uint32_t transition(const Transition& x, const std::unordered_map<std::string, std::uint32_t>& states) {
    FlatTransition f;
    switch (x.kind) {
      case TransitionKind::next_state: f.kind = FlatTransitionKind::next_state; break;
      case TransitionKind::trigger_state: f.kind = FlatTransitionKind::trigger_state; break;
      case TransitionKind::trigger_child: f.kind = FlatTransitionKind::trigger_child; break;
    }
    if (x.kind == TransitionKind::trigger_child) {
      for (const auto c : res_.children[current_]) {
        if (set_.behaviours[c].name == x.target) f.target = c;
      }
    } else {
      f.target = states.at(x.target);
    }
    if (f.target == kNoIndex) throw std::logic_error("unresolved transition target after check: " + x.target);
    f.conditions = conditions(x.conditions);
    t_.transitions.push_back(f);
    return static_cast<std::uint32_t>(t_.transitions.size() - 1);
  }

  void behaviour(std::uint32_t i) {
    current_ = i;
    const Behaviour& b = set_.behaviours[i];
    FlatBehaviour& f = t_.behaviours[i];
    f.min_exec_ns = b.min_exec_us * 1000u;
    f.src = src(b.name_loc);
    f.base = static_cast<float>(b.applicability.value.value_or(0.0));
    f.reward = static_cast<float>(b.reward.value_or(0.0));
    const bool from_children = !b.applicability.value && b.applicability.conditions.empty() && b.has_list;
    if (from_children) f.flags |= flag::kFromChildren;
    if (b.execute.use_list) f.flags |= flag::kUseList;
    if (b.execute.auto_reset) f.flags |= flag::kAutoReset;
    if (b.target_list) f.flags |= flag::kOwnsTargetList;
    f.target_list = slot_of_owner_[i];
    f.draw = draw(b.draw);
    f.conditions = conditions(b.applicability.conditions);
    f.children = {static_cast<std::uint32_t>(t_.children.size()), static_cast<std::uint32_t>(res_.children[i].size())};
    t_.children.insert(t_.children.end(), res_.children[i].begin(), res_.children[i].end());
    f.actions = actions(b.execute.actions);

    std::unordered_map<std::string, std::uint32_t> by_name;
    for (std::uint32_t k = 0; k < b.execute.states.size(); ++k) by_name.emplace(b.execute.states[k].name, f.states.first + k);
    if (!b.execute.states.empty()) {
      f.initial_state = b.execute.initial_state ? by_name.at(*b.execute.initial_state) : f.states.first;
    }
    for (std::uint32_t k = 0; k < b.execute.states.size(); ++k) {
      const State& s = b.execute.states[k];
      const std::uint32_t index = f.states.first + k;
      FlatState fs;
      fs.name = intern(s.name);
      fs.behaviour = i;
      fs.min_exec_ns = s.min_exec_us * 1000u;
      fs.max_exec_ns = s.max_exec_us * 1000u;
      fs.src = src(s.name_loc);
      fs.draw = draw(s.draw);
      fs.actions = actions(s.actions);
      for (const auto& a : s.actions) {
        if (a.kind == ActionKind::mark_complete) fs.flags |= flag::kMarksComplete;
      }
      fs.triggers.first = static_cast<std::uint32_t>(t_.transitions.size());
      for (const auto& x : s.triggers) (void)transition(x, by_name);
      fs.triggers.count = static_cast<std::uint32_t>(t_.transitions.size()) - fs.triggers.first;
      fs.next = transition(*s.next, by_name);
      if (t_.transitions[fs.next].target == index) fs.flags |= flag::kEndState;
      t_.states[index] = fs;
    }
  }

  const BehaviourSet& set_;
  const Resolution& res_;
  Table t_;
  std::uint32_t current_ = 0;
  std::unordered_map<std::uint32_t, std::uint32_t> file_index_;
  std::unordered_map<std::string, std::uint32_t> names_;
  std::unordered_map<std::string, std::uint32_t> positions_;
  std::unordered_map<std::string, std::uint32_t> tests_;
  std::vector<std::uint32_t> slot_of_owner_;
};

}  // namespace

std::optional<Table> compile(const BehaviourSet& set, config::Diagnostics& diags, const CheckOptions& options,
                             CheckResult* check_out) {
  CheckResult checked = check(set, diags, options);
  std::optional<Table> table;
  if (checked.ok && !diags.has_errors()) {
    table = Flattener(set, checked.resolution).run();
    if (auto size = over_capacity(*table)) {
      // A set the checker passes may still be too large for one table (e.g. tens of thousands of
      // tests): that is the input's fault, said as such, not a failure of the flattening.
      const config::Location where{set.files.empty() ? 0U : set.files.front().file_id, 0, 0};
      diags.error(where, "too-large", "the behaviour set does not fit one table: it makes " + *size);
      table.reset();
    } else if (auto problem = validate(*table)) {
      throw std::logic_error("compiled table failed validation: " + *problem);
    }
  }
  if (check_out != nullptr) *check_out = std::move(checked);
  return table;
}

}  // namespace archangel::behaviours
