#include "archangel/behaviours/dump.hpp"

#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "archangel/behaviours/table_io.hpp"

namespace archangel::behaviours {

namespace {

std::string num(float v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return buf;
}

std::string idx(std::uint32_t i) { return i == kNoIndex ? std::string("-") : std::to_string(i); }

std::string src(const Table& t, const SourceRef& s) {
  if (s.file == kNoIndex || s.file >= t.files.size()) return "-";
  return t.files[s.file] + ":" + std::to_string(s.line) + ":" + std::to_string(s.column);
}

std::string position_text(const FlatPosition& p) {
  std::string s = std::string(to_string(p.kind));
  const auto offset = [&] {
    return (p.flags & flag::kOffsetIsLevel) != 0 ? std::string(to_string(p.offset_level)) : num(p.offset_mm) + "mm";
  };
  switch (p.kind) {
    case PositionKind::absolute:
      s += " (" + num(p.x) + ", " + num(p.y) + ")";
      if ((p.flags & flag::kHasOrientation) != 0) s += " orientation " + num(p.orientation) + "rad";
      break;
    case PositionKind::reference:
      s += " " + std::string(to_string(p.reference));
      break;
    case PositionKind::relative_ref_focus:
      s += " " + offset() + " " + std::string(to_string(p.reference)) + " focus " + std::string(to_string(p.focus_ref));
      break;
    case PositionKind::relative_abs_focus:
      s += " " + offset() + " " + std::string(to_string(p.reference)) + " focus (" + num(p.x) + ", " + num(p.y) + ")";
      break;
  }
  return s;
}

std::string test_text(const FlatTest& t) {
  std::string s = std::string(to_string(t.subject));
  if (t.subject == TestSubject::shot_on_goal) {
    s += (t.flags & flag::kFacing) != 0 ? " facing" : " any-heading";
    s += " probability ";
    s += (t.flags & flag::kProbabilityIsLevel) != 0 ? std::string(to_string(t.level)) : num(t.probability);
    return s;
  }
  if ((t.flags & flag::kFoundTrue) != 0) s += " found";
  if ((t.flags & flag::kFoundFalse) != 0) s += " not-found";
  if ((t.flags & flag::kWithin) != 0) s += " within " + num(t.within);
  if ((t.flags & flag::kFarther) != 0) s += " farther-than " + num(t.farther);
  if (t.position != kNoIndex) s += " of pos " + std::to_string(t.position);
  if ((t.flags & flag::kRect) != 0) {
    s += (t.flags & flag::kRectInside) != 0 ? " inside" : " outside";
    s += " [" + num(t.x0) + ", " + num(t.x1) + "] x [" + num(t.y0) + ", " + num(t.y1) + "]";
  }
  return s;
}

std::string action_text(const FlatAction& a) {
  std::string s;
  switch (a.kind) {
    case ActionKind::go_to: s = "goto pos " + idx(a.position); break;
    case ActionKind::turn: s = "turn " + std::string(to_string(a.direction)) + " pos " + idx(a.position); break;
    case ActionKind::kick: s = "kick " + std::string(to_string(a.kick)); break;
    case ActionKind::mark_complete: s = "mark_complete closestTarget"; break;
  }
  if ((a.control & flag::kWithinSet) != 0) s += " within " + num(a.within);
  if ((a.control & flag::kAvoidBallSet) != 0) s += (a.control & flag::kAvoidBall) != 0 ? " avoid-ball" : " no-avoid-ball";
  if ((a.control & flag::kAvoidObstaclesSet) != 0) {
    s += (a.control & flag::kAvoidObstacles) != 0 ? " avoid-obstacles" : " no-avoid-obstacles";
  }
  if ((a.control & flag::kAvoidRobotsSet) != 0) s += (a.control & flag::kAvoidRobots) != 0 ? " avoid-robots" : " no-avoid-robots";
  if ((a.control & flag::kMaxSpeedSet) != 0) s += " max-speed " + num(a.max_speed);
  return s;
}

std::string draw_text(const FlatDraw& d) {
  switch (d.kind) {
    case DrawKind::pen: return "pen " + std::string(to_string(d.colour));
    case DrawKind::line: return "line (" + num(d.a) + ", " + num(d.b) + ") - (" + num(d.c) + ", " + num(d.d) + ")";
    case DrawKind::rect: return "rect (" + num(d.a) + ", " + num(d.b) + ") " + num(d.c) + " x " + num(d.d);
  }
  return "?";
}

std::string span_text(const Span& s) {
  return s.count == 0 ? std::string("none") : std::to_string(s.first) + "+" + std::to_string(s.count);
}

std::string kind_text(FlatTransitionKind k) {
  switch (k) {
    case FlatTransitionKind::next_state: return "next";
    case FlatTransitionKind::trigger_state: return "trigger";
    case FlatTransitionKind::trigger_child: return "trigger-child";
  }
  return "?";
}

std::string behaviour_flags(std::uint8_t f) {
  std::string s;
  if ((f & flag::kUseList) != 0) s += " use-list";
  if ((f & flag::kAutoReset) != 0) s += " auto-reset";
  if ((f & flag::kFromChildren) != 0) s += " applicability-from-children";
  if ((f & flag::kOwnsTargetList) != 0) s += " owns-target-list";
  return s;
}

}  // namespace

void dump_text(std::ostream& out, const Table& t) {
  out << "archangel behaviour table, format " << kTableFormatVersion << "\n";
  out << "source-hash " << hex64(t.source_hash) << "\n";
  out << "files " << t.files.size() << "\n";
  for (std::size_t i = 0; i < t.files.size(); ++i) out << "  [" << i << "] " << t.files[i] << "\n";
  out << "roots";
  for (auto r : t.roots) out << " " << r << ":" << t.behaviour_name(r);
  out << "\n";
  out << "behaviours " << t.behaviours.size() << "\n";
  for (std::size_t i = 0; i < t.behaviours.size(); ++i) {
    const auto& b = t.behaviours[i];
    out << "  [" << i << "] " << t.name(b.name) << "  (" << src(t, b.src) << ")\n";
    out << "      min-exec " << b.min_exec_ns << "ns  base " << num(b.base) << "  reward " << num(b.reward)
        << behaviour_flags(b.flags) << "\n";
    out << "      applicability conditions " << span_text(b.conditions) << "  target-list " << idx(b.target_list) << "\n";
    out << "      children";
    for (std::uint32_t k = b.children.first; k < b.children.end(); ++k) {
      out << " " << t.children[k] << ":" << t.behaviour_name(t.children[k]);
    }
    out << "\n      states " << span_text(b.states) << "  initial " << idx(b.initial_state) << "  actions "
        << span_text(b.actions) << "  draw " << span_text(b.draw) << "\n";
  }
  out << "states " << t.states.size() << "\n";
  for (std::size_t i = 0; i < t.states.size(); ++i) {
    const auto& s = t.states[i];
    out << "  [" << i << "] " << t.behaviour_name(s.behaviour) << "." << t.name(s.name) << "  (" << src(t, s.src)
        << ")\n";
    out << "      min-exec " << s.min_exec_ns << "ns";
    if (s.max_exec_ns != 0) out << "  max-exec " << s.max_exec_ns << "ns";
    out << "  actions " << span_text(s.actions) << "  draw "
        << span_text(s.draw) << "  triggers " << span_text(s.triggers) << "  next " << idx(s.next)
        << ((s.flags & flag::kMarksComplete) != 0 ? "  marks-complete" : "")
        << ((s.flags & flag::kEndState) != 0 ? "  end-state" : "") << "\n";
  }
  out << "transitions " << t.transitions.size() << "\n";
  for (std::size_t i = 0; i < t.transitions.size(); ++i) {
    const auto& x = t.transitions[i];
    const std::string target = x.kind == FlatTransitionKind::trigger_child
                                   ? std::string(t.behaviour_name(x.target))
                                   : std::string(t.state_name(x.target));
    out << "  [" << i << "] " << kind_text(x.kind) << " -> " << idx(x.target) << ":" << target << " when any of conditions "
        << span_text(x.conditions) << "\n";
  }
  out << "conditions " << t.conditions.size() << "\n";
  for (std::size_t i = 0; i < t.conditions.size(); ++i) {
    const auto& c = t.conditions[i];
    out << "  [" << i << "] " << (c.met != 0 ? "met " : "") << "delta " << num(c.delta) << " tests";
    for (std::uint32_t k = c.tests.first; k < c.tests.end(); ++k) out << " " << t.condition_tests[k];
    out << "\n";
  }
  out << "tests " << t.tests.size() << "\n";
  for (std::size_t i = 0; i < t.tests.size(); ++i) out << "  [" << i << "] " << test_text(t.tests[i]) << "\n";
  out << "positions " << t.positions.size() << "\n";
  for (std::size_t i = 0; i < t.positions.size(); ++i) out << "  [" << i << "] " << position_text(t.positions[i]) << "\n";
  out << "actions " << t.actions.size() << "\n";
  for (std::size_t i = 0; i < t.actions.size(); ++i) out << "  [" << i << "] " << action_text(t.actions[i]) << "\n";
  out << "draw " << t.draw.size() << "\n";
  for (std::size_t i = 0; i < t.draw.size(); ++i) out << "  [" << i << "] " << draw_text(t.draw[i]) << "\n";
  out << "target-lists " << t.target_lists.size() << "\n";
  for (std::size_t i = 0; i < t.target_lists.size(); ++i) {
    const auto& l = t.target_lists[i];
    out << "  [" << i << "] owner " << l.owner << ":" << t.behaviour_name(l.owner) << "  of-type "
        << to_string(l.of_type) << "  sort " << to_string(l.sort_by) << (l.updatable != 0 ? "  updatable" : "") << "\n";
  }
}

std::string dump_json(const Table& t) {
  using nlohmann::json;
  const auto span = [](const Span& s) { return json{{"first", s.first}, {"count", s.count}}; };
  const auto index = [](std::uint32_t i) { return i == kNoIndex ? json(nullptr) : json(i); };
  json j;
  j["format"] = kTableFormatVersion;
  j["source_hash"] = hex64(t.source_hash);
  j["files"] = t.files;
  j["roots"] = t.roots;
  j["behaviours"] = json::array();
  for (const auto& b : t.behaviours) {
    std::vector<std::uint32_t> kids(t.children.begin() + b.children.first, t.children.begin() + b.children.end());
    j["behaviours"].push_back({{"name", t.name(b.name)},
                               {"source", src(t, b.src)},
                               {"min_exec_ns", b.min_exec_ns},
                               {"base", b.base},
                               {"reward", b.reward},
                               {"use_list", (b.flags & flag::kUseList) != 0},
                               {"auto_reset", (b.flags & flag::kAutoReset) != 0},
                               {"applicability_from_children", (b.flags & flag::kFromChildren) != 0},
                               {"owns_target_list", (b.flags & flag::kOwnsTargetList) != 0},
                               {"conditions", span(b.conditions)},
                               {"children", kids},
                               {"states", span(b.states)},
                               {"initial_state", index(b.initial_state)},
                               {"actions", span(b.actions)},
                               {"draw", span(b.draw)},
                               {"target_list", index(b.target_list)}});
  }
  j["states"] = json::array();
  for (const auto& s : t.states) {
    j["states"].push_back({{"name", t.name(s.name)},
                           {"behaviour", s.behaviour},
                           {"source", src(t, s.src)},
                           {"min_exec_ns", s.min_exec_ns},
                           {"max_exec_ns", s.max_exec_ns},
                           {"actions", span(s.actions)},
                           {"draw", span(s.draw)},
                           {"triggers", span(s.triggers)},
                           {"next", s.next},
                           {"marks_complete", (s.flags & flag::kMarksComplete) != 0},
                           {"end_state", (s.flags & flag::kEndState) != 0}});
  }
  j["transitions"] = json::array();
  for (const auto& x : t.transitions) {
    j["transitions"].push_back({{"kind", kind_text(x.kind)}, {"target", x.target}, {"conditions", span(x.conditions)}});
  }
  j["conditions"] = json::array();
  for (const auto& c : t.conditions) {
    std::vector<std::uint32_t> tests(t.condition_tests.begin() + c.tests.first, t.condition_tests.begin() + c.tests.end());
    j["conditions"].push_back({{"met", c.met != 0}, {"delta", c.delta}, {"tests", tests}});
  }
  j["tests"] = json::array();
  for (const auto& x : t.tests) {
    json o{{"text", test_text(x)}, {"subject", to_string(x.subject)}, {"position", index(x.position)}};
    if ((x.flags & flag::kWithin) != 0) o["within"] = x.within;
    if ((x.flags & flag::kFarther) != 0) o["farther_than"] = x.farther;
    if ((x.flags & flag::kRect) != 0) {
      o["rect"] = {{"inside", (x.flags & flag::kRectInside) != 0}, {"x0", x.x0}, {"y0", x.y0}, {"x1", x.x1}, {"y1", x.y1}};
    }
    if ((x.flags & flag::kFoundTrue) != 0) o["is_found"] = true;
    if ((x.flags & flag::kFoundFalse) != 0) o["is_found"] = false;
    if (x.subject == TestSubject::shot_on_goal) {
      o["facing_goal"] = (x.flags & flag::kFacing) != 0;
      if ((x.flags & flag::kProbabilityIsLevel) != 0) {
        o["probability"] = to_string(x.level);
      } else {
        o["probability"] = x.probability;
      }
    }
    j["tests"].push_back(o);
  }
  j["positions"] = json::array();
  for (const auto& p : t.positions) {
    json o{{"text", position_text(p)}, {"kind", to_string(p.kind)}};
    j["positions"].push_back(o);
  }
  j["actions"] = json::array();
  for (const auto& a : t.actions) j["actions"].push_back({{"text", action_text(a)}, {"position", index(a.position)}});
  j["draw"] = json::array();
  for (const auto& d : t.draw) j["draw"].push_back(draw_text(d));
  j["target_lists"] = json::array();
  for (const auto& l : t.target_lists) {
    j["target_lists"].push_back({{"owner", l.owner},
                                 {"of_type", to_string(l.of_type)},
                                 {"sort_by", to_string(l.sort_by)},
                                 {"updatable", l.updatable != 0}});
  }
  // File names are whatever the file system holds: what is not UTF-8 becomes U+FFFD.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string hex64(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace archangel::behaviours
