#pragma once
// Checks of a behaviour set beyond its grammar: references, duplicates, cycles, FSA reachability,
// target-list scopes, and the warnings no DTD can give (unreachable and dead-end states, behaviours
// that can never be applicable, siblings that can tie or oscillate), plus a bound on the work one
// cycle can do. Every finding is a located diagnostic.
#include <cstdint>
#include <string>
#include <vector>

#include <archangel/config/diagnostics.hpp>

#include "archangel/behaviours/ast.hpp"

namespace archangel::behaviours {

struct CheckOptions {
  // Behaviours a robot starts from. Empty: every behaviour no <behaviour_list> refers to.
  std::vector<std::string> roots;
  // Task-manager parameters used by the oscillation warning (the defaults of config/).
  double weight_applicability = 1.0;  // A in activation = A*applicability + B*reward
  double weight_reward = 0.5;         // B
  double hysteresis = 0.05;
};

// The worst case of one decision cycle for one robot, counted along the most expensive path
// through the behaviour tree (each candidate's applicability, the running states' transitions,
// the actions run).
struct WorkBound {
  std::size_t tests = 0;
  std::size_t positions = 0;
  std::size_t actions = 0;
  std::size_t candidates = 0;
  std::vector<std::string> path;
  std::string not_computed;  // why there is no bound (then the rest is empty): the set cannot run
};

struct SetStats {
  std::size_t files = 0;
  std::size_t behaviours = 0;
  std::size_t states = 0;
  std::size_t conditions = 0;
  std::size_t tests = 0;
  std::size_t distinct_tests = 0;
  std::size_t distinct_positions = 0;
  std::size_t actions = 0;
  std::size_t transitions = 0;
  std::size_t draw_items = 0;
  std::vector<std::string> roots;
  WorkBound worst;
};

// What the checker resolved, for the compiler.
struct Resolution {
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::vector<std::vector<std::uint32_t>> children;  // per behaviour: indices of its behaviour_list
  std::vector<std::uint32_t> roots;
};

struct CheckResult {
  bool ok = false;  // no errors (warnings allowed)
  SetStats stats;
  Resolution resolution;
};

[[nodiscard]] CheckResult check(const BehaviourSet& set, config::Diagnostics& diags, const CheckOptions& options = {});

// Canonical keys: two positions (tests) with the same key are the same computation.
[[nodiscard]] std::string position_key(const Position& p);
[[nodiscard]] std::string test_key(const Test& t);

}  // namespace archangel::behaviours
