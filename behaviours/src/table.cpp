#include "archangel/behaviours/table.hpp"

#include <cmath>
#include <functional>

#include <archangel/shm/capacities.hpp>

namespace archangel::behaviours {

std::uint32_t Table::find_behaviour(std::string_view n) const noexcept {
  for (std::uint32_t i = 0; i < behaviours.size(); ++i) {
    if (name(behaviours[i].name) == n) return i;
  }
  return kNoIndex;
}

namespace {

template <typename E>
bool enum_ok(E v, std::size_t count) {
  return static_cast<std::size_t>(v) < count;
}

bool finite(float v) { return std::isfinite(v); }

// A number of a place, a distance or a size: no more than XML allows (coordinates and sizes are
// within 10^6 mm, so a rectangle's far corner is within 2 x 10^6). A table file is untrusted:
// a finite 1e30 would overflow the path planner's grid arithmetic.
constexpr float kMaxTableMagnitude = 2e6F;
bool bounded(float v) { return v <= kMaxTableMagnitude && v >= -kMaxTableMagnitude; }  // NaN fails

bool span_ok(const Span& s, std::size_t size) {
  return s.first <= size && s.count <= size - s.first;
}

std::string at(std::string_view what, std::size_t i) { return std::string(what) + " " + std::to_string(i); }

// Well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF), as every name read from
// XML is.
bool utf8_ok(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    }
    if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
      cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (s.size() - i <= n) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0u) != 0x80u) return false;
      cp = (cp << 6) | (d & 0x3Fu);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF)) {
      return false;
    }
    i += n + 1;
  }
  return true;
}

}  // namespace

std::optional<std::string> over_capacity(const Table& t) {
  namespace cap = capacity;
  const struct {
    std::string_view what;
    std::size_t size;
    std::size_t max;
  } sizes[] = {
      {"behaviours", t.behaviours.size(), cap::kBehaviours},   {"states", t.states.size(), cap::kStates},
      {"positions", t.positions.size(), cap::kPositions},      {"tests", t.tests.size(), cap::kTests},
      {"condition tests", t.condition_tests.size(), cap::kTests * 4},
      {"conditions", t.conditions.size(), cap::kConditions},   {"transitions", t.transitions.size(), cap::kTransitions},
      {"actions", t.actions.size(), cap::kActions},            {"draw primitives", t.draw.size(), cap::kDrawOps},
      {"children", t.children.size(), cap::kBehaviours * 16},  {"target lists", t.target_lists.size(), cap::kTargetLists},
      {"roots", t.roots.size(), cap::kBehaviours},             {"files", t.files.size(), cap::kSourceFiles},
      {"names", t.names.size(), cap::kBehaviours + cap::kStates},
  };
  for (const auto& s : sizes) {
    if (s.size > s.max) {
      return std::to_string(s.size) + " " + std::string(s.what) + ": the limit is " + std::to_string(s.max);
    }
  }
  std::size_t bytes = 0;
  for (const auto& n : t.names) bytes += n.size();
  for (const auto& f : t.files) bytes += f.size();
  if (bytes > cap::kStringBytes) return "names and file names exceed " + std::to_string(cap::kStringBytes) + " bytes";
  return std::nullopt;
}

std::optional<std::string> validate(const Table& t) {
  if (auto problem = over_capacity(t)) return problem;
  for (std::size_t i = 0; i < t.names.size(); ++i) {
    if (!utf8_ok(t.names[i])) return at("name", i) + ": not UTF-8 (names are read from XML)";
  }

  const auto src_ok = [&](const SourceRef& s) { return s.file == kNoIndex || s.file < t.files.size(); };
  const auto list_ok = [&](std::uint32_t l) { return l == kNoIndex || l < t.target_lists.size(); };

  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    const auto& p = t.positions[i];
    if (!enum_ok(p.kind, kPositionElementNames.size()) || !enum_ok(p.reference, kReferenceNames.size()) ||
        !enum_ok(p.focus_ref, kReferenceNames.size()) || !enum_ok(p.offset_level, kOffsetLevels)) {
      return at("position", i) + ": enumerated value out of range";
    }
    if (!bounded(p.x) || !bounded(p.y) || !bounded(p.orientation) || !bounded(p.offset_mm)) {
      return at("position", i) + ": number is not finite or beyond 2e6";
    }
  }
  for (std::size_t i = 0; i < t.tests.size(); ++i) {
    const auto& x = t.tests[i];
    if (!enum_ok(x.subject, kTestNames.size()) || !enum_ok(x.level, kProbabilityLevels)) {
      return at("test", i) + ": enumerated value out of range";
    }
    if (x.position != kNoIndex && x.position >= t.positions.size()) return at("test", i) + ": position index out of range";
    if ((x.flags & (flag::kWithin | flag::kFarther)) != 0 && x.position == kNoIndex) {
      return at("test", i) + ": a distance test without a position";
    }
    for (const float v : {x.within, x.farther, x.x0, x.y0, x.x1, x.y1, x.probability}) {
      if (!bounded(v)) return at("test", i) + ": number is not finite or beyond 2e6";
    }
    if (x.within < 0 || x.farther < 0 || x.x1 < x.x0 || x.y1 < x.y0 || x.probability < 0 || x.probability > 1) {
      return at("test", i) + ": number out of range";
    }
  }
  for (std::size_t i = 0; i < t.condition_tests.size(); ++i) {
    if (t.condition_tests[i] >= t.tests.size()) return at("condition test", i) + ": test index out of range";
  }
  for (std::size_t i = 0; i < t.conditions.size(); ++i) {
    const auto& c = t.conditions[i];
    if (c.met > 1 || !finite(c.delta) || c.delta < -64 || c.delta > 64) return at("condition", i) + ": bad value";
    if (!span_ok(c.tests, t.condition_tests.size())) return at("condition", i) + ": test span out of range";
  }
  for (std::size_t i = 0; i < t.transitions.size(); ++i) {
    const auto& x = t.transitions[i];
    if (!enum_ok(x.kind, 3)) return at("transition", i) + ": kind out of range";
    if (!span_ok(x.conditions, t.conditions.size())) return at("transition", i) + ": condition span out of range";
    const std::size_t limit = x.kind == FlatTransitionKind::trigger_child ? t.behaviours.size() : t.states.size();
    if (x.target >= limit) return at("transition", i) + ": target index out of range";
  }
  for (std::size_t i = 0; i < t.actions.size(); ++i) {
    const auto& a = t.actions[i];
    if (!enum_ok(a.kind, 4) || !enum_ok(a.direction, kTurnNames.size()) || !enum_ok(a.kick, kKickNames.size() + 1)) {
      return at("action", i) + ": enumerated value out of range";
    }
    const bool positional = a.kind == ActionKind::go_to || a.kind == ActionKind::turn;
    if (positional && a.position >= t.positions.size()) return at("action", i) + ": position index out of range";
    if (!positional && a.position != kNoIndex) return at("action", i) + ": unexpected position";
    if (!bounded(a.within) || !bounded(a.max_speed) || a.within < 0 || a.max_speed < 0) {
      return at("action", i) + ": number out of range";
    }
  }
  for (std::size_t i = 0; i < t.draw.size(); ++i) {
    const auto& d = t.draw[i];
    if (!enum_ok(d.kind, 3) || !enum_ok(d.colour, kColourNames.size())) return at("draw primitive", i) + ": bad enum";
    if (!bounded(d.a) || !bounded(d.b) || !bounded(d.c) || !bounded(d.d)) {
      return at("draw primitive", i) + ": not finite or beyond 2e6";
    }
  }
  for (std::size_t i = 0; i < t.target_lists.size(); ++i) {
    const auto& l = t.target_lists[i];
    if (l.owner >= t.behaviours.size() || !enum_ok(l.of_type, kObjectTypeNames.size()) ||
        !enum_ok(l.sort_by, kSortNames.size()) || l.updatable > 1) {
      return at("target list", i) + ": bad value";
    }
  }
  for (std::size_t i = 0; i < t.children.size(); ++i) {
    if (t.children[i] >= t.behaviours.size()) return at("child", i) + ": behaviour index out of range";
  }
  // Behaviours before states: a state's checks read its behaviour's spans (its states, its children).
  for (std::size_t i = 0; i < t.behaviours.size(); ++i) {
    const auto& b = t.behaviours[i];
    if (b.name >= t.names.size()) return at("behaviour", i) + ": name index out of range";
    if (!span_ok(b.conditions, t.conditions.size()) || !span_ok(b.children, t.children.size()) ||
        !span_ok(b.states, t.states.size()) || !span_ok(b.actions, t.actions.size()) || !span_ok(b.draw, t.draw.size())) {
      return at("behaviour", i) + ": span out of range";
    }
    if (b.states.count == 0 ? b.initial_state != kNoIndex
                            : (b.initial_state < b.states.first || b.initial_state >= b.states.end())) {
      return at("behaviour", i) + ": initial state outside its states";
    }
    if (!finite(b.base) || !finite(b.reward) || b.base < 0 || b.base > 1 || b.reward < 0 || b.reward > 1) {
      return at("behaviour", i) + ": applicability or reward out of [0, 1]";
    }
    if (!list_ok(b.target_list) || !src_ok(b.src)) return at("behaviour", i) + ": index out of range";
    const bool owns = (b.flags & flag::kOwnsTargetList) != 0;
    if (owns != (b.target_list != kNoIndex) ||
        (owns && t.target_lists[b.target_list].owner != i)) {
      return at("behaviour", i) + ": target list does not match its owner";
    }
  }
  for (std::size_t i = 0; i < t.states.size(); ++i) {
    const auto& s = t.states[i];
    if (s.name >= t.names.size()) return at("state", i) + ": name index out of range";
    if (s.behaviour >= t.behaviours.size()) return at("state", i) + ": behaviour index out of range";
    const Span own = t.behaviours[s.behaviour].states;
    if (i < own.first || i >= own.end()) return at("state", i) + ": not inside its behaviour's states";
    if (!span_ok(s.actions, t.actions.size()) || !span_ok(s.draw, t.draw.size()) ||
        !span_ok(s.triggers, t.transitions.size())) {
      return at("state", i) + ": span out of range";
    }
    if (s.next >= t.transitions.size()) return at("state", i) + ": next_state index out of range";
    if (s.max_exec_ns != 0 && s.max_exec_ns < s.min_exec_ns) return at("state", i) + ": maxExec below minExec";
    if (!src_ok(s.src)) return at("state", i) + ": source file index out of range";
    const auto state_target_ok = [&](const FlatTransition& x) {
      if (x.kind == FlatTransitionKind::trigger_child) {
        const Span kids = t.behaviours[s.behaviour].children;
        for (std::uint32_t k = kids.first; k < kids.end(); ++k) {
          if (t.children[k] == x.target) return true;
        }
        return false;
      }
      return x.target >= own.first && x.target < own.end();
    };
    if (t.transitions[s.next].kind != FlatTransitionKind::next_state || !state_target_ok(t.transitions[s.next])) {
      return at("state", i) + ": next_state does not name a state of the same behaviour";
    }
    for (std::uint32_t k = s.triggers.first; k < s.triggers.end(); ++k) {
      if (t.transitions[k].kind == FlatTransitionKind::next_state || !state_target_ok(t.transitions[k])) {
        return at("state", i) + ": trigger target outside its behaviour";
      }
    }
  }
  for (std::size_t i = 0; i < t.roots.size(); ++i) {
    if (t.roots[i] >= t.behaviours.size()) return at("root", i) + ": behaviour index out of range";
  }
  // The engine recurses into children: the graph must be acyclic and shallow.
  std::vector<std::uint8_t> mark(t.behaviours.size(), 0);
  std::optional<std::string> problem;
  std::function<std::size_t(std::uint32_t, std::size_t)> height = [&](std::uint32_t v,
                                                                      std::size_t depth) -> std::size_t {
    if (depth > capacity::kBehaviourDepth) {
      problem = "behaviour tree deeper than " + std::to_string(capacity::kBehaviourDepth);
      return 0;
    }
    if (mark[v] == 1) {
      problem = "behaviour lists form a cycle through behaviour " + std::to_string(v);
      return 0;
    }
    if (mark[v] >= 2) {
      const std::size_t known = mark[v] - 1u;
      if (depth + known - 1 > capacity::kBehaviourDepth) {
        problem = "behaviour tree deeper than " + std::to_string(capacity::kBehaviourDepth);
      }
      return known;
    }
    mark[v] = 1;
    std::size_t h = 1;
    const Span kids = t.behaviours[v].children;
    for (std::uint32_t k = kids.first; k < kids.end() && !problem; ++k) {
      h = std::max(h, 1 + height(t.children[k], depth + 1));
    }
    if (problem) return 0;
    if (depth + h - 1 > capacity::kBehaviourDepth) {
      problem = "behaviour tree deeper than " + std::to_string(capacity::kBehaviourDepth);
      return 0;
    }
    mark[v] = static_cast<std::uint8_t>(h + 1);
    return h;
  };
  for (std::uint32_t i = 0; i < t.behaviours.size() && !problem; ++i) (void)height(i, 1);
  return problem;
}

}  // namespace archangel::behaviours
