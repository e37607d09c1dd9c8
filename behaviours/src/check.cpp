#include "archangel/behaviours/check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include <archangel/shm/capacities.hpp>

namespace archangel::behaviours {

using config::Diagnostics;

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string range_text(double lo, double hi) {
  char buf[64];
  if (std::abs(hi - lo) < 1e-9) {
    std::snprintf(buf, sizeof buf, "%.3g", lo);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g..%.3g", lo, hi);
  }
  return buf;
}

bool same_position(const Position& a, const Position& b) { return position_key(a) == position_key(b); }

bool same_rect(const Rect& a, const Rect& b) {
  return a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height;
}

// Whether a single test can ever hold; `why` says why not.
bool test_can_hold(const Test& t, std::string& why) {
  if (t.subject == TestSubject::shot_on_goal) return true;
  if (t.within && t.farther_than && *t.farther_than >= *t.within) {
    why = "'within=\"" + num(*t.within) + "\"' and 'fartherThan=\"" + num(*t.farther_than) +
          "\"' cannot both hold";
    return false;
  }
  if (t.subject == TestSubject::ball && t.is_found == false && (t.position || t.rect)) {
    why = "a ball that is not found is nowhere, so 'isFound=\"false\"' cannot hold together with a position or rectangle";
    return false;
  }
  if (t.rect && t.rect->inside && (t.rect->width == 0 || t.rect->height == 0)) {
    why = "<within_rect> has zero width or height";
    return false;
  }
  return true;
}

// Whether two tests can never hold at the same time (a sufficient, not a complete, check).
bool contradicts(const Test& a, const Test& b) {
  if (a.subject != b.subject || a.subject == TestSubject::shot_on_goal) return false;
  if (a.subject == TestSubject::ball) {
    const bool a_needs_found = a.is_found == true || a.position || a.rect;
    const bool b_needs_found = b.is_found == true || b.position || b.rect;
    if ((a.is_found == false && b_needs_found) || (b.is_found == false && a_needs_found)) return true;
  }
  // (The distances first: comparing positions formats their keys, and a checker may compare
  // millions of pairs.)
  const bool apart = (a.within && b.farther_than && *b.farther_than >= *a.within) ||
                     (b.within && a.farther_than && *a.farther_than >= *b.within);
  if (apart && a.position && b.position && same_position(*a.position, *b.position)) return true;
  if (a.rect && b.rect && same_rect(*a.rect, *b.rect) && a.rect->inside != b.rect->inside) return true;
  return false;
}

bool condition_can_hold(const Condition& c, std::string& why) {
  if (c.met) return true;
  if (c.tests.empty()) {
    why = "an empty <condition> never holds (write met=\"true\" to make it always hold)";
    return false;
  }
  for (const auto& t : c.tests) {
    if (!test_can_hold(t, why)) return false;
  }
  for (std::size_t i = 0; i < c.tests.size(); ++i) {
    for (std::size_t j = i + 1; j < c.tests.size(); ++j) {
      if (contradicts(c.tests[i], c.tests[j])) {
        why = "its tests at line " + std::to_string(c.tests[i].loc.line) + " and line " +
              std::to_string(c.tests[j].loc.line) + " contradict each other";
        return false;
      }
    }
  }
  return true;
}

double condition_delta(const Condition& c) {
  double s = 0;
  for (const auto& t : c.tests) s += t.delta;
  return s;
}

bool uses_closest_target(const Position& p) {
  return p.reference == Reference::closest_target ||
         (p.kind == PositionKind::relative_ref_focus && p.focus_ref == Reference::closest_target);
}

class Checker {
 public:
  Checker(const BehaviourSet& set, Diagnostics& diags, const CheckOptions& options)
      : set_(set), d_(diags), opt_(options), n_(set.behaviours.size()) {}

  CheckResult run() {
    CheckResult result;
    auto& res = result.resolution;
    res.children.assign(n_, {});
    index_names();
    if (n_ > capacity::kBehaviours) {
      d_.error(b(capacity::kBehaviours).name_loc, "too-many-behaviours",
               "'" + b(capacity::kBehaviours).name + "' is behaviour " + std::to_string(capacity::kBehaviours + 1) +
                   " of the set: a table holds at most " + std::to_string(capacity::kBehaviours) +
                   " behaviours (the set has " + std::to_string(n_) + ")");
    }
    for (std::uint32_t i = 0; i < n_; ++i) structure(i, res);
    find_cycles(res);
    find_roots(res);
    depth_limit(res);
    for (std::uint32_t i = 0; i < n_; ++i) fsa(i, res);
    applicability_ranges(res);
    target_lists(res);
    if (n_ <= capacity::kBehaviours) siblings(res);  // pairs: bounded by what a table can hold
    result.stats = stats(res);
    result.ok = d_.errors() == errors_before_;
    return result;
  }

 private:
  const Behaviour& b(std::uint32_t i) const { return set_.behaviours[i]; }

  void index_names() {
    errors_before_ = d_.errors();
    for (std::uint32_t i = 0; i < n_; ++i) {
      const auto [it, fresh] = index_.emplace(b(i).name, i);
      if (!fresh) {
        const Behaviour& first = b(it->second);
        d_.error(b(i).name_loc, "duplicate-name",
                 "duplicate behaviour name '" + b(i).name + "': names are global to the behaviour set");
        d_.note(first.name_loc, "duplicate-name", "'" + first.name + "' is first defined here");
      }
    }
    for (const auto& [name, i] : index_) names_.push_back(name);
    std::sort(names_.begin(), names_.end());
  }

  std::uint32_t find(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? Resolution::kNone : it->second;
  }

  bool is_duplicate(std::uint32_t i) const { return find(b(i).name) != i; }

  void one_of_each(const std::vector<Action>& actions, std::string_view where) {
    const Action* seen[4] = {nullptr, nullptr, nullptr, nullptr};
    for (const auto& a : actions) {
      const auto k = static_cast<std::size_t>(a.kind);
      if (seen[k] != nullptr) {
        static constexpr std::string_view kNames[] = {"goto", "turn", "kick", "mark_complete"};
        d_.error(a.loc, "conflicting-actions",
                 "more than one <" + std::string(kNames[k]) + "> in " + std::string(where) +
                     ": expected at most one per state (first at line " + std::to_string(seen[k]->loc.line) + ")");
      } else {
        seen[k] = &a;
      }
    }
  }

  void structure(std::uint32_t i, Resolution& res) {
    const Behaviour& x = b(i);
    const Execute& e = x.execute;
    if (e.use_list && !x.has_list) {
      d_.error(e.use_list_loc.line != 0 ? e.use_list_loc : e.loc, "no-behaviour-list",
               "useBehaviourList is true but '" + x.name +
                   "' has no <behaviour_list>: expected a <behaviour_list> or useBehaviourList=\"false\"");
    }
    if (x.has_list && x.children.empty()) {
      d_.warning(x.list_loc, "empty-behaviour-list", "<behaviour_list> of '" + x.name + "' is empty");
    }
    if (!e.states.empty() && !e.actions.empty()) {
      d_.error(e.actions.front().loc, "mixed-execute",
               "<execute> of '" + x.name +
                   "' mixes <state> elements and direct actions: expected the actions inside a <state>");
    }
    if (e.initial_state && e.states.empty()) {
      d_.error(e.initial_loc, "unknown-state",
               "initialState '" + *e.initial_state + "' names a state, but <execute> of '" + x.name +
                   "' has no <state> elements");
    }
    one_of_each(e.actions, "<execute>");
    std::unordered_map<std::string, const State*> states;
    for (const auto& s : e.states) {
      one_of_each(s.actions, "state '" + s.name + "'");
      const auto [it, fresh] = states.emplace(s.name, &s);
      if (!fresh) {
        d_.error(s.name_loc, "duplicate-name",
                 "duplicate state name '" + s.name + "' in '" + x.name + "' (first at line " +
                     std::to_string(it->second->loc.line) + ")");
      }
    }
    std::unordered_set<std::string> listed;
    for (const auto& ref : x.children) {
      if (!listed.insert(ref.name).second) {
        d_.error(ref.loc, "duplicate-child", "'" + ref.name + "' is listed twice in <behaviour_list> of '" + x.name + "'");
        continue;
      }
      const std::uint32_t c = find(ref.name);
      if (c == Resolution::kNone) {
        // (The suggestion compares the name with every name of the set: only for what is shown.)
        d_.error(ref.loc, "unknown-behaviour",
                 !d_.shown(config::Severity::error, ref.loc)
                     ? std::string()
                     : "unknown behaviour '" + ref.name + "' in <behaviour_list> of '" + x.name +
                           "': expected the name of a behaviour in the set" +
                           d_.did_you_mean(ref.loc, ref.name, names_));
        continue;
      }
      if (c == i) {
        d_.error(ref.loc, "behaviour-cycle", "'" + x.name + "' lists itself in its <behaviour_list>");
        continue;
      }
      res.children[i].push_back(c);
    }
    if (!is_duplicate(i)) {
      for (auto c : res.children[i]) ++referenced_[c];
    }
  }

  // Depth-first from every behaviour in index order, children in list order, with its own stack
  // (a hostile set may chain tens of thousands of behaviours). A back edge closes a cycle: it is
  // reported and removed, so the graph is a DAG from here on, and `order_` lists every behaviour
  // after all of its children (the order the bottom-up passes below take). Linear in the set: a
  // cycle's text is built only when it is shown, and the behaviours on cycles are marked as the
  // walk leaves them (a behaviour is on one when a back edge below it reaches its place or lower).
  void find_cycles(Resolution& res) {
    // Colours: 0 unvisited, 1 on the stack, 2 done.
    std::vector<std::uint8_t> colour(n_, 0);
    std::vector<std::uint32_t> stack;
    std::vector<std::size_t> place(n_, 0);  // where on the stack a behaviour coloured 1 is
    constexpr std::size_t kNoCycle = static_cast<std::size_t>(-1);
    struct Frame {
      std::uint32_t v;
      std::size_t next;  // the child to look at next
      std::size_t low;   // the lowest place a back edge from here or below reached
    };
    std::vector<Frame> frames;
    cyclic_.assign(n_, false);
    order_.clear();
    order_.reserve(n_);
    const auto enter = [&](std::uint32_t v) {
      colour[v] = 1;
      place[v] = stack.size();
      stack.push_back(v);
      frames.push_back({v, 0, kNoCycle});
    };
    for (std::uint32_t i = 0; i < n_; ++i) {
      if (colour[i] != 0) continue;
      enter(i);
      while (!frames.empty()) {
        const std::uint32_t v = frames.back().v;
        auto& kids = res.children[v];
        const std::size_t k = frames.back().next;
        if (k == kids.size()) {
          const std::size_t low = frames.back().low;
          const std::size_t here = stack.size() - 1;
          if (low <= here) cyclic_[v] = true;
          frames.pop_back();
          stack.pop_back();
          if (!frames.empty()) frames.back().low = std::min(frames.back().low, low);
          colour[v] = 2;
          order_.push_back(v);
          continue;
        }
        const std::uint32_t c = kids[k];
        if (colour[c] == 1) {
          // (Its reference is in the behaviour's file: that file's cap decides whether it is shown.)
          if (d_.shown(config::Severity::error, b(v).list_loc)) {
            const auto& ref = *std::find_if(b(v).children.begin(), b(v).children.end(),
                                            [&](const BehaviourRef& r) { return r.name == b(c).name; });
            std::string path;
            for (std::size_t at = place[c]; at < stack.size(); ++at) path += b(stack[at]).name + " -> ";
            d_.error(ref.loc, "behaviour-cycle", "cycle in behaviour lists: " + path + b(c).name);
          } else {
            d_.error(b(v).list_loc, "behaviour-cycle", {});
          }
          frames.back().low = std::min(frames.back().low, place[c]);
          kids.erase(kids.begin() + static_cast<std::ptrdiff_t>(k));  // keep the graph a DAG from here on
          continue;
        }
        ++frames.back().next;
        if (colour[c] == 0) enter(c);
      }
    }
  }

  void find_roots(Resolution& res) {
    if (!opt_.roots.empty()) {
      for (const auto& r : opt_.roots) {
        const std::uint32_t i = find(r);
        if (i == Resolution::kNone) {
          d_.error({}, "unknown-behaviour",
                   "unknown root behaviour '" + r + "': expected the name of a behaviour in the set" +
                       d_.did_you_mean({}, r, names_) +
                       (errors_before_ != 0 ? " (the set did not load whole: it may be in a file with errors)" : ""));
        } else if (std::find(res.roots.begin(), res.roots.end(), i) == res.roots.end()) {
          res.roots.push_back(i);
        }
      }
    } else {
      for (std::uint32_t i = 0; i < n_; ++i) {
        if (referenced_[i] == 0 && !is_duplicate(i)) res.roots.push_back(i);
      }
    }
    reachable_.assign(n_, false);
    std::vector<std::uint32_t> todo(res.roots.begin(), res.roots.end());
    while (!todo.empty()) {
      const auto v = todo.back();
      todo.pop_back();
      if (reachable_[v]) continue;
      reachable_[v] = true;
      for (auto c : res.children[v]) todo.push_back(c);
    }
    if (opt_.roots.empty()) return;
    std::string root_names;
    for (auto r : res.roots) root_names += (root_names.empty() ? "" : ", ") + b(r).name;
    for (std::uint32_t i = 0; i < n_; ++i) {
      if (!reachable_[i] && !is_duplicate(i)) {
        d_.warning(b(i).name_loc, "unreferenced-behaviour",
                   "behaviour '" + b(i).name + "' is never referenced from a root (" + root_names + ")");
      }
    }
  }

  void depth_limit(const Resolution& res) {
    height_.assign(n_, 1);
    for (const auto v : order_) {
      for (auto c : res.children[v]) height_[v] = std::max(height_[v], 1 + height_[c]);
    }
    for (auto r : res.roots) {
      if (height_[r] > capacity::kBehaviourDepth) {
        d_.error(b(r).name_loc, "too-deep",
                 "behaviour tree under '" + b(r).name + "' is " + std::to_string(height_[r]) +
                     " levels deep: expected at most " + std::to_string(capacity::kBehaviourDepth));
      }
    }
  }

  void transition_conditions(const Transition& t) {
    for (const auto& c : t.conditions) {
      if (c.broken) continue;
      std::string why;
      if (!condition_can_hold(c, why)) {
        d_.warning(c.loc, "never-holds", "this condition can never hold: " + why);
      }
      if (c.met && !c.tests.empty()) {
        d_.warning(c.loc, "ignored-tests", "met=\"true\" makes the tests inside this condition irrelevant");
      }
      for (const auto& test : c.tests) {
        if (test.has_delta) {
          d_.warning(test.delta_loc, "ignored-delta",
                     "<add>/<subtract> has no effect outside <applicability>");
        }
      }
    }
  }

  static bool can_fire(const Transition& t) {
    return std::any_of(t.conditions.begin(), t.conditions.end(), [](const Condition& c) {
      std::string why;
      return condition_can_hold(c, why);
    });
  }

  void fsa(std::uint32_t i, const Resolution& res) {
    const Behaviour& x = b(i);
    const auto& states = x.execute.states;
    bool uses_child_trigger = false;
    for (const auto& s : states) {
      for (const auto& t : s.triggers) uses_child_trigger = uses_child_trigger || t.kind == TransitionKind::trigger_child;
    }
    const bool from_children = !x.applicability.value && x.applicability.conditions.empty();
    if (x.has_list && !x.children.empty() && !x.execute.use_list && !uses_child_trigger && !from_children) {
      d_.warning(x.list_loc, "unused-behaviour-list",
                 "the <behaviour_list> of '" + x.name +
                     "' is never used: expected useBehaviourList=\"true\" or a <trigger_child_behaviour>");
    }
    if (states.empty()) return;
    std::unordered_map<std::string, std::size_t> by_name;
    std::vector<std::string> state_names;
    std::vector<bool> duplicate(states.size(), false);
    for (std::size_t k = 0; k < states.size(); ++k) {
      duplicate[k] = !by_name.emplace(states[k].name, k).second;
      state_names.push_back(states[k].name);
    }
    bool unresolved = false;  // an error already reported: reachability would only cascade
    std::size_t initial = 0;
    if (x.execute.initial_state) {
      const auto it = by_name.find(*x.execute.initial_state);
      if (it == by_name.end()) {
        d_.error(x.execute.initial_loc, "unknown-state",
                 "initialState '" + *x.execute.initial_state + "' is not a state of '" + x.name + "'" +
                     d_.did_you_mean(x.execute.initial_loc, *x.execute.initial_state, state_names));
        unresolved = true;
      } else {
        initial = it->second;
      }
    }
    const auto resolve_state = [&](const Transition& t) -> std::optional<std::size_t> {
      const auto it = by_name.find(t.target);
      if (it != by_name.end()) return it->second;
      d_.error(t.target_loc, "unknown-state",
               "'" + t.target + "' is not a state of '" + x.name + "'" +
                   d_.did_you_mean(t.target_loc, t.target, state_names));
      unresolved = true;
      return std::nullopt;
    };
    std::vector<std::vector<std::size_t>> edges(states.size());
    std::vector<bool> dead_end(states.size(), false);
    for (std::size_t k = 0; k < states.size(); ++k) {
      const State& s = states[k];
      bool can_leave = false;
      bool end_state = false;
      if (s.next) {
        transition_conditions(*s.next);
        if (const auto to = resolve_state(*s.next)) {
          end_state = *to == k;
          if (!end_state && s.next->conditions.empty() && s.max_exec_us == 0) {
            d_.warning(s.next->loc, "never-holds",
                       "<next_state> without a <condition> never fires: add <condition met=\"true\"/> to move on "
                       "unconditionally");
          }
          if (can_fire(*s.next) || s.max_exec_us != 0) {
            edges[k].push_back(*to);
            can_leave = can_leave || *to != k;
          }
          if (end_state && s.max_exec_us != 0) {
            d_.warning(s.max_exec_loc, "no-effect",
                       "maxExecMicroSecs on end state '" + s.name + "' has no effect: its <next_state> names itself");
          }
        }
      }
      for (const auto& t : s.triggers) {
        transition_conditions(t);
        if (t.kind == TransitionKind::trigger_child) {
          const std::uint32_t c = find(t.target);
          const auto& kids = res.children[i];
          if (c == Resolution::kNone || std::find(kids.begin(), kids.end(), c) == kids.end()) {
            std::vector<std::string> kid_names;
            for (auto kid : kids) kid_names.push_back(b(kid).name);
            d_.error(t.target_loc, "unknown-behaviour",
                     "trigger_child_behaviour target '" + t.target + "' is not in the <behaviour_list> of '" +
                         x.name + "'" + d_.did_you_mean(t.target_loc, t.target, kid_names));
          }
          continue;
        }
        if (const auto to = resolve_state(t); to && can_fire(t)) {
          edges[k].push_back(*to);
          can_leave = can_leave || *to != k;
        }
      }
      dead_end[k] = !can_leave && !end_state && s.next;
    }
    if (unresolved) return;
    for (std::size_t k = 0; k < states.size(); ++k) {
      if (!dead_end[k] || duplicate[k]) continue;
      d_.warning(states[k].name_loc, "dead-end-state",
                 "state '" + states[k].name + "' of '" + x.name +
                     "' can never be left: none of its transitions can fire (name the state itself in "
                     "<next_state> to mark an end state)");
    }
    std::vector<bool> seen(states.size(), false);
    std::vector<std::size_t> todo{initial};
    while (!todo.empty()) {
      const auto v = todo.back();
      todo.pop_back();
      if (seen[v]) continue;
      seen[v] = true;
      for (auto w : edges[v]) todo.push_back(w);
    }
    for (std::size_t k = 0; k < states.size(); ++k) {
      if (!seen[k] && !duplicate[k]) {
        d_.warning(states[k].name_loc, "unreachable-state",
                   "state '" + states[k].name + "' of '" + x.name + "' is unreachable from the initial state '" +
                       states[initial].name + "'");
      }
    }
  }

  struct Range {
    double lo = 0;
    double hi = 0;
    double lo_positive = 0;  // the least applicability above 0 it can have
    bool from_children = false;
    std::string never_why;
  };

  void applicability_ranges(const Resolution& res) {
    range_.assign(n_, {});
    const auto from_children = [&](std::uint32_t i) {
      const Applicability& app = b(i).applicability;
      return !app.value && app.conditions.empty() && b(i).has_list;
    };
    // A behaviour whose applicability is its children's is computed after them; the others
    // on their own (their warnings come in the order a depth-first walk from each index meets them).
    const auto compute = [&](std::uint32_t i) {
      const Behaviour& x = b(i);
      const Applicability& app = x.applicability;
      Range r;
      if (!app.value && app.conditions.empty()) {
        if (x.has_list) {
          r.from_children = true;
          bool any = false;
          for (auto c : res.children[i]) {
            if (!any) {
              r.lo = range_[c].lo;
              r.hi = range_[c].hi;
              r.lo_positive = range_[c].lo_positive;
              any = true;
            } else {
              r.lo = std::max(r.lo, range_[c].lo);
              r.hi = std::max(r.hi, range_[c].hi);
              r.lo_positive = std::min(r.lo_positive, range_[c].lo_positive);
            }
          }
          if (!any || r.hi <= 0) r.never_why = "it takes the maximum of its children and none can be applicable";
        } else {
          r.never_why = "its <applicability> has no value and no condition";
        }
        range_[i] = r;
        return;
      }
      const double base = app.value.value_or(0.0);
      double up = 0;
      double down = 0;
      for (const auto& c : app.conditions) {
        std::string why;
        const double delta = condition_delta(c);
        if (c.broken) {
          // Already reported as an error; assume it can hold so nothing cascades from it.
          up += std::max(delta, 0.0);
          down += std::min(delta, 0.0);
          continue;
        }
        if (delta == 0) {
          d_.warning(c.loc, "no-effect",
                     "this condition changes nothing: expected <add> or <subtract> in one of its tests");
        }
        if (!condition_can_hold(c, why)) {
          d_.warning(c.loc, "never-holds", "this condition can never hold: " + why);
          continue;
        }
        if (c.met) {
          // Always holds: shifts the base.
          up += delta;
          down += delta;
          continue;
        }
        if (delta > 0) up += delta;
        if (delta < 0) down += delta;
      }
      r.hi = std::clamp(base + up, 0.0, 1.0);
      r.lo = std::clamp(base + down, 0.0, 1.0);
      double least_gain = base > 0 ? 0.0 : 2.0;
      for (const auto& c : app.conditions) {
        const double delta = condition_delta(c);
        if (delta > 0 && !c.met) least_gain = std::min(least_gain, delta);
      }
      r.lo_positive = std::clamp(base + (least_gain > 1.5 ? 0.0 : least_gain) + down, 0.0, 1.0);
      if (r.lo_positive <= 0) r.lo_positive = std::min(r.hi, 0.01);
      const bool broken = std::any_of(app.conditions.begin(), app.conditions.end(),
                                      [](const Condition& c) { return c.broken; });
      if (broken && r.hi <= 0) r.hi = 1;  // unknown: do not warn on top of the error
      if (r.hi <= 0) {
        r.never_why = base == 0 && up == 0 ? "its base value is 0 and no condition that can hold adds to it"
                                           : "base value and additions never exceed 0";
      }
      range_[i] = r;
    };
    std::vector<std::uint8_t> done(n_, 0);
    std::vector<std::pair<std::uint32_t, std::size_t>> stack;  // behaviour, the child to look at next
    for (std::uint32_t i = 0; i < n_; ++i) {
      if (done[i] != 0) continue;
      done[i] = 1;
      stack.emplace_back(i, 0);
      while (!stack.empty()) {
        const auto [v, k] = stack.back();
        if (from_children(v) && k < res.children[v].size()) {
          ++stack.back().second;
          const std::uint32_t c = res.children[v][k];
          if (done[c] == 0) {
            done[c] = 1;
            stack.emplace_back(c, 0);
          }
          continue;
        }
        compute(v);
        stack.pop_back();
      }
    }
    for (std::uint32_t i = 0; i < n_; ++i) {
      if (range_[i].hi > 0 || is_duplicate(i) || cyclic_[i]) continue;
      if (std::find(res.roots.begin(), res.roots.end(), i) != res.roots.end()) continue;  // a root always runs
      d_.warning(b(i).applicability.loc, "never-applicable",
                 "behaviour '" + b(i).name + "' can never be applicable: " + range_[i].never_why);
    }
  }

  // closestTarget means the list of the nearest behaviour above that declares one. Within one
  // root's tree that must be a single list, and there must be one on every path.
  void target_lists(const Resolution& res) {
    std::vector<std::optional<Location>> use(n_);
    bool any_use = false;
    for (std::uint32_t i = 0; i < n_; ++i) {
      use[i] = first_closest_target_use(b(i));
      any_use = any_use || use[i].has_value();
    }
    if (!any_use) return;
    // The walks below go only where a use can be reached, and each root's walk touches only what
    // it reaches: a set of thousands of roots costs what it holds, not its square.
    std::vector<bool> leads(n_, false);
    for (const auto v : order_) {
      leads[v] = use[v].has_value() ||
                 std::any_of(res.children[v].begin(), res.children[v].end(), [&](std::uint32_t c) { return leads[c]; });
    }
    std::vector<bool> reported(n_, false);
    std::vector<std::set<std::uint32_t>> slots(n_);  // per behaviour: the lists above it under this root
    std::vector<std::uint32_t> touched;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> todo;  // behaviour, the list of the path to it
    for (const auto root : res.roots) {
      if (!leads[root]) continue;
      todo.emplace_back(root, Resolution::kNone);
      while (!todo.empty()) {
        auto [v, slot] = todo.back();
        todo.pop_back();
        if (b(v).target_list) slot = v;
        if (slots[v].empty()) touched.push_back(v);
        if (!slots[v].insert(slot).second) continue;
        for (auto c : res.children[v]) {
          if (leads[c]) todo.emplace_back(c, slot);
        }
      }
      std::sort(touched.begin(), touched.end());
      for (const std::uint32_t i : touched) {
        const auto& s = slots[i];
        if (!use[i] || reported[i]) continue;
        if (s.count(Resolution::kNone) != 0) {
          d_.error(*use[i], "no-target-list",
                   "closestTarget needs a target list: expected <init><target_list src=\"World::videoObjects\"/></init> "
                   "in '" + b(i).name + "'" +
                       (i == root ? std::string()
                                  : " or in every behaviour whose <behaviour_list> leads to it from '" + b(root).name + "'"));
          reported[i] = true;
        } else if (s.size() > 1) {
          std::string owners;
          for (auto o : s) owners += (owners.empty() ? "'" : ", '") + b(o).name + "'";
          d_.error(*use[i], "ambiguous-target-list",
                   "closestTarget in '" + b(i).name + "' is ambiguous: under root '" + b(root).name +
                       "' it is reached below different target lists (" + owners + ")");
          reported[i] = true;
        }
      }
      for (const std::uint32_t i : touched) slots[i].clear();
      touched.clear();
    }
  }

  static std::optional<Location> first_closest_target_use(const Behaviour& x) {
    std::optional<Location> first;
    const auto note = [&](const Location& l) {
      if (!first) first = l;
    };
    const auto conditions = [&](const std::vector<Condition>& cs) {
      for (const auto& c : cs) {
        for (const auto& t : c.tests) {
          if (t.position && uses_closest_target(*t.position)) note(t.position->loc);
        }
      }
    };
    const auto actions = [&](const std::vector<Action>& as) {
      for (const auto& a : as) {
        if (a.kind == ActionKind::mark_complete) note(a.loc);
        if ((a.kind == ActionKind::go_to || a.kind == ActionKind::turn) && uses_closest_target(a.target)) {
          note(a.target.loc);
        }
      }
    };
    conditions(x.applicability.conditions);
    actions(x.execute.actions);
    for (const auto& s : x.execute.states) {
      actions(s.actions);
      if (s.next) conditions(s.next->conditions);
      for (const auto& t : s.triggers) conditions(t.conditions);
    }
    return first;
  }

  // The conditions under which a behaviour's applicability is positive, for the exclusivity test.
  // Empty optional: cannot tell (a positive base, or applicability taken from children).
  std::optional<std::vector<const Condition*>> positive_conditions(std::uint32_t i) const {
    const auto& app = b(i).applicability;
    if (range_[i].from_children || app.value.value_or(0.0) > 0) return std::nullopt;
    std::vector<const Condition*> out;
    for (const auto& c : app.conditions) {
      if (c.met) return std::nullopt;
      if (condition_delta(c) > 0) out.push_back(&c);
    }
    return out;
  }

  using Positive = std::optional<std::vector<const Condition*>>;

  static bool exclusive(const Positive& pa, const Positive& pc) {
    if (!pa || !pc) return false;
    for (const auto* x : *pa) {
      for (const auto* y : *pc) {
        bool clash = false;
        for (const auto& tx : x->tests) {
          for (const auto& ty : y->tests) clash = clash || contradicts(tx, ty);
        }
        if (!clash) return false;
      }
    }
    return true;
  }

  // Every pair of siblings is looked at (a list of thousands makes millions of pairs): what each
  // pair needs is worked out once per behaviour, and a warning's text only when it is shown.
  void siblings(const Resolution& res) {
    const double A = opt_.weight_applicability;
    const double B = opt_.weight_reward;
    std::vector<Positive> positive(n_);
    std::vector<bool> known(n_, false);
    const auto positive_of = [&](std::uint32_t i) -> const Positive& {
      if (!known[i]) {
        positive[i] = positive_conditions(i);
        known[i] = true;
      }
      return positive[i];
    };
    std::unordered_map<std::string_view, const BehaviourRef*> refs;
    for (std::uint32_t p = 0; p < n_; ++p) {
      const auto& kids = res.children[p];
      refs.clear();
      for (std::size_t x = 0; x < kids.size(); ++x) {
        for (std::size_t y = x + 1; y < kids.size(); ++y) {
          const std::uint32_t u = kids[x];
          const std::uint32_t v = kids[y];
          if (b(u).min_exec_us != 0 || b(v).min_exec_us != 0) continue;
          const Range& ru = range_[u];
          const Range& rv = range_[v];
          if (ru.hi <= 0 || rv.hi <= 0) continue;
          const double lo_u = A * ru.lo_positive + B * b(u).reward.value_or(0.0);
          const double hi_u = A * ru.hi + B * b(u).reward.value_or(0.0);
          const double lo_v = A * rv.lo_positive + B * b(v).reward.value_or(0.0);
          const double hi_v = A * rv.hi + B * b(v).reward.value_or(0.0);
          const bool overlap = lo_u <= hi_v + opt_.hysteresis && lo_v <= hi_u + opt_.hysteresis;
          if (!overlap || exclusive(positive_of(u), positive_of(v))) continue;
          if (refs.empty()) {
            for (const auto& r : b(p).children) refs[r.name] = &r;  // the last of a name, as listed
          }
          const auto it = refs.find(b(v).name);
          const Location where = it != refs.end() ? it->second->loc : b(p).list_loc;
          d_.warning(where, "may-oscillate",
                     !d_.shown(config::Severity::warning, where)
                         ? std::string()
                         : "'" + b(u).name + "' and '" + b(v).name + "' in '" + b(p).name +
                               "' can tie or oscillate: neither has minExecMicroSecs, both can be applicable at "
                               "once, and their activations overlap within the hysteresis (" +
                               range_text(lo_u, hi_u) + " vs " + range_text(lo_v, hi_v) +
                               "); give one a minExecMicroSecs or make their applicability exclusive");
        }
      }
    }
  }

  // Work along one path, as sets of distinct test and position keys (each is evaluated once). The
  // keys are numbered (`Keys`) and each set is kept sorted.
  struct KeySet {
    std::vector<std::uint32_t> tests;
    std::vector<std::uint32_t> positions;
    void normalise() {
      for (auto* v : {&tests, &positions}) {
        std::sort(v->begin(), v->end());
        v->erase(std::unique(v->begin(), v->end()), v->end());
      }
    }
    void unite(const KeySet& o) {
      const auto one = [](std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
        std::vector<std::uint32_t> out;
        out.reserve(a.size() + b.size());
        std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
        a.swap(out);
      };
      one(tests, o.tests);
      one(positions, o.positions);
    }
    // How many keys of `o` this set lacks.
    [[nodiscard]] std::size_t lacks(const KeySet& o) const {
      const auto one = [](const std::vector<std::uint32_t>& mine, const std::vector<std::uint32_t>& theirs) {
        std::size_t n = 0;
        auto m = mine.begin();
        for (const auto k : theirs) {
          while (m != mine.end() && *m < k) ++m;
          if (m == mine.end() || *m != k) ++n;
        }
        return n;
      };
      return one(tests, o.tests) + one(positions, o.positions);
    }
    void clear() {
      std::vector<std::uint32_t>().swap(tests);
      std::vector<std::uint32_t>().swap(positions);
    }
  };

  struct Cost {
    KeySet keys;
    std::size_t actions = 0;
    std::size_t candidates = 0;
    [[nodiscard]] std::size_t weight() const { return keys.tests.size() + keys.positions.size() + actions; }
    // The weight of this path joined with `o`, without joining them.
    [[nodiscard]] std::size_t weight_with(const Cost& o) const { return weight() + keys.lacks(o.keys) + o.actions; }
    void merge(const Cost& o) {
      keys.unite(o.keys);
      actions += o.actions;
      candidates += o.candidates;
    }
  };

  class Keys {
   public:
    std::uint32_t test(const Test& t) { return id(tests_, test_key(t)); }
    std::uint32_t position(const Position& p) { return id(positions_, position_key(p)); }

   private:
    static std::uint32_t id(std::unordered_map<std::string, std::uint32_t>& m, std::string key) {
      return m.emplace(std::move(key), static_cast<std::uint32_t>(m.size())).first->second;
    }
    std::unordered_map<std::string, std::uint32_t> tests_;
    std::unordered_map<std::string, std::uint32_t> positions_;
  };

  static void add_conditions(const std::vector<Condition>& cs, KeySet& c, Keys& keys) {
    for (const auto& cond : cs) {
      for (const auto& t : cond.tests) {
        c.tests.push_back(keys.test(t));
        if (t.position) c.positions.push_back(keys.position(*t.position));
      }
    }
  }

  static void add_actions(const std::vector<Action>& as, Cost& c, Keys& keys) {
    c.actions += as.size();
    for (const auto& a : as) {
      if (a.kind == ActionKind::go_to || a.kind == ActionKind::turn) c.keys.positions.push_back(keys.position(a.target));
    }
  }

  // The most expensive path of one cycle from each root: at every behaviour, its running state's
  // transitions and actions (the most expensive state) or its direct actions, every child's
  // applicability (selection evaluates them all), then the child whose path adds the most. Computed
  // once per behaviour, children first (`order_`), each behaviour's sets freed once every parent
  // has used them: a set whose children are shared by many parents costs what it holds, not the
  // number of its paths. Only for a set the engine can run (no tree deeper than it descends).
  void worst_paths(const Resolution& res, SetStats& s) const {
    if (n_ > capacity::kBehaviours) {
      s.worst.not_computed = "the set has more behaviours than a table holds";
      return;
    }
    for (auto r : res.roots) {
      if (height_[r] > capacity::kBehaviourDepth) {
        s.worst.not_computed = "the tree under '" + b(r).name + "' is deeper than the engine descends";
        return;
      }
    }
    Keys keys;
    std::vector<KeySet> app(n_);  // the tests of a behaviour's applicability, its children's if it takes theirs
    std::vector<Cost> cost(n_);
    std::vector<std::uint32_t> next(n_, Resolution::kNone);  // the child the worst path goes on to
    std::vector<std::uint32_t> parents_left(n_, 0);
    std::vector<bool> is_root(n_, false);
    for (auto r : res.roots) is_root[r] = true;
    for (std::uint32_t v = 0; v < n_; ++v) {
      if (!reachable_[v]) continue;
      for (auto c : res.children[v]) ++parents_left[c];
    }
    for (const auto v : order_) {
      if (!reachable_[v]) continue;
      const Behaviour& x = b(v);
      add_conditions(x.applicability.conditions, app[v], keys);
      app[v].normalise();
      if (range_[v].from_children) {
        for (auto c : res.children[v]) app[v].unite(app[c]);
      }
      Cost& own = cost[v];
      Cost worst_state;
      for (const auto& st : x.execute.states) {
        Cost sc;
        if (st.next) add_conditions(st.next->conditions, sc.keys, keys);
        for (const auto& t : st.triggers) add_conditions(t.conditions, sc.keys, keys);
        add_actions(st.actions, sc, keys);
        sc.keys.normalise();
        if (sc.weight() > worst_state.weight()) worst_state = std::move(sc);
      }
      own.merge(worst_state);
      add_actions(x.execute.actions, own, keys);
      own.keys.normalise();
      const auto& kids = res.children[v];
      for (auto c : kids) {
        own.keys.unite(app[c]);
        ++own.candidates;
      }
      std::size_t best_weight = 0;
      for (auto c : kids) {
        const std::size_t w = own.weight_with(cost[c]);
        if (next[v] == Resolution::kNone || w > best_weight) {
          best_weight = w;
          next[v] = c;
        }
      }
      if (next[v] != Resolution::kNone) own.merge(cost[next[v]]);
      for (auto c : kids) {
        if (--parents_left[c] == 0 && !is_root[c]) {
          app[c].clear();
          cost[c] = Cost{};
        }
      }
    }
    for (auto r : res.roots) {
      const Cost& c = cost[r];
      if (!s.worst.path.empty() && c.weight() <= s.worst.tests + s.worst.positions + s.worst.actions) continue;
      s.worst = {c.keys.tests.size(), c.keys.positions.size(), c.actions, c.candidates, {}, {}};
      for (std::uint32_t v = r; v != Resolution::kNone; v = next[v]) s.worst.path.push_back(b(v).name);
    }
  }

  SetStats stats(const Resolution& res) const {
    SetStats s;
    s.files = set_.files.size();
    s.behaviours = n_;
    std::unordered_set<std::string> tests;
    std::unordered_set<std::string> positions;
    const auto conditions = [&](const std::vector<Condition>& cs) {
      for (const auto& c : cs) {
        ++s.conditions;
        for (const auto& t : c.tests) {
          ++s.tests;
          tests.insert(test_key(t));
          if (t.position) positions.insert(position_key(*t.position));
        }
      }
    };
    const auto actions = [&](const std::vector<Action>& as) {
      for (const auto& a : as) {
        ++s.actions;
        if (a.kind == ActionKind::go_to || a.kind == ActionKind::turn) positions.insert(position_key(a.target));
      }
    };
    for (const auto& x : set_.behaviours) {
      conditions(x.applicability.conditions);
      actions(x.execute.actions);
      s.draw_items += x.draw.size();
      s.states += x.execute.states.size();
      for (const auto& st : x.execute.states) {
        actions(st.actions);
        s.draw_items += st.draw.size();
        if (st.next) {
          ++s.transitions;
          conditions(st.next->conditions);
        }
        for (const auto& t : st.triggers) {
          ++s.transitions;
          conditions(t.conditions);
        }
      }
    }
    s.distinct_tests = tests.size();
    s.distinct_positions = positions.size();
    for (auto r : res.roots) s.roots.push_back(b(r).name);
    worst_paths(res, s);
    return s;
  }

  const BehaviourSet& set_;
  Diagnostics& d_;
  const CheckOptions& opt_;
  std::size_t n_;
  std::size_t errors_before_ = 0;
  std::unordered_map<std::string, std::uint32_t> index_;
  std::vector<std::string> names_;
  std::unordered_map<std::uint32_t, std::size_t> referenced_;
  std::vector<bool> cyclic_;
  std::vector<std::uint32_t> order_;  // every behaviour after its children (find_cycles)
  std::vector<std::size_t> height_;   // levels of the tree from each behaviour down, itself included
  std::vector<bool> reachable_;
  std::vector<Range> range_;
};

}  // namespace

std::string position_key(const Position& p) {
  std::string k = std::string(to_string(p.kind)) + "|";
  switch (p.kind) {
    case PositionKind::absolute:
      k += num(p.x) + "," + num(p.y) + "," + (p.orientation_deg ? num(*p.orientation_deg) : "-");
      break;
    case PositionKind::reference:
      k += to_string(p.reference);
      break;
    case PositionKind::relative_ref_focus:
    case PositionKind::relative_abs_focus:
      k += std::string(to_string(p.reference)) + "," +
           (p.offset.is_level ? std::string(to_string(p.offset.level)) : num(p.offset.mm)) + ",";
      k += p.kind == PositionKind::relative_ref_focus ? std::string(to_string(p.focus_ref))
                                                      : num(p.focus_x) + "," + num(p.focus_y);
      break;
  }
  return k;
}

std::string test_key(const Test& t) {
  std::string k = std::string(to_string(t.subject)) + "|";
  if (t.subject == TestSubject::shot_on_goal) {
    k += t.facing_goal ? "facing|" : "any|";
    k += t.probability.is_level ? std::string(to_string(t.probability.level)) : num(t.probability.value);
    return k;
  }
  k += t.position ? position_key(*t.position) : "-";
  k += "|" + (t.within ? num(*t.within) : "-") + "|" + (t.farther_than ? num(*t.farther_than) : "-");
  if (t.rect) {
    k += std::string("|") + (t.rect->inside ? "in" : "out") + num(t.rect->x) + "," + num(t.rect->y) + "," +
         num(t.rect->width) + "," + num(t.rect->height);
  }
  k += "|" + std::string(t.is_found ? (*t.is_found ? "found" : "lost") : "-");
  return k;
}

CheckResult check(const BehaviourSet& set, Diagnostics& diags, const CheckOptions& options) {
  return Checker(set, diags, options).run();
}

}  // namespace archangel::behaviours
