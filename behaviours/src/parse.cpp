#include "archangel/behaviours/parse.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <system_error>

#include <archangel/shm/capacities.hpp>

namespace archangel::behaviours {

using config::AttributeReader;
using config::Diagnostics;
using config::XmlDocument;
using config::XmlElement;

namespace {

constexpr AttributeReader::Range kCoordinate{-1e6, 1e6, "a coordinate in mm"};
constexpr AttributeReader::Range kDistance{0, 1e6, "a distance in mm"};
constexpr AttributeReader::Range kSize{0, 1e6, "a size in mm"};
constexpr AttributeReader::Range kOrientation{-360, 360, "an orientation in degrees"};
constexpr AttributeReader::Range kSpeed{1, 1e5, "a speed in mm/s"};
constexpr std::uint64_t kMaxMicros = 3'600'000'000ull;  // one hour
constexpr std::string_view kMicrosWhat = "a time in microseconds";

template <typename E, std::size_t N>
constexpr std::array<config::EnumName<E>, N> enum_names(const std::array<Spelling<E>, N>& s) {
  std::array<config::EnumName<E>, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = {s[i].name, s[i].value};
  return out;
}

constexpr auto kReferenceEnum = enum_names(kReferenceNames);
constexpr auto kKickEnum = enum_names(kKickNames);
constexpr auto kTurnEnum = enum_names(kTurnNames);
constexpr auto kColourEnum = enum_names(kColourNames);
constexpr auto kObjectEnum = enum_names(kObjectTypeNames);
constexpr auto kSortEnum = enum_names(kSortNames);
enum class Src : std::uint8_t { video_objects };
constexpr std::array<config::EnumName<Src>, 1> kSrcEnum{{{"World::videoObjects", Src::video_objects}}};
enum class MarkTarget : std::uint8_t { closest_target };
constexpr std::array<config::EnumName<MarkTarget>, 1> kMarkEnum{{{"closestTarget", MarkTarget::closest_target}}};

constexpr std::array<std::string_view, 4> kPositionNames{"absolute_position", "reference_position",
                                                         "relative_ref_focus_position",
                                                         "relative_abs_focus_position"};
bool is_position(std::string_view n) {
  return std::find(kPositionNames.begin(), kPositionNames.end(), n) != kPositionNames.end();
}

std::string join_names(std::span<const std::string_view> names, std::string_view last_sep = " or ") {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i != 0) s += i + 1 == names.size() ? std::string(last_sep) : std::string(", ");
    s += "<" + std::string(names[i]) + ">";
  }
  return s;
}

// One slot of a content model: which child names it takes and how many.
struct Slot {
  std::array<std::string_view, 5> names{};
  std::uint8_t count = 0;
  std::uint32_t min = 0;
  std::uint32_t max = 1;
  std::string_view label;  // for "missing ..." messages; defaults to the single name

  [[nodiscard]] bool takes(std::string_view n) const {
    return std::find(names.begin(), names.begin() + count, n) != names.begin() + count;
  }
  [[nodiscard]] std::span<const std::string_view> list() const { return {names.data(), count}; }
};

constexpr std::uint32_t kMany = 0xFFFFFFFFu;

Slot one_of(std::initializer_list<std::string_view> n, std::uint32_t min, std::uint32_t max,
            std::string_view label = {}) {
  Slot s;
  for (const auto& x : n) s.names[s.count++] = x;
  s.min = min;
  s.max = max;
  s.label = label;
  return s;
}

// Checks the children of one element against an ordered list of slots and reports unknown,
// out-of-order, repeated and missing children with what was expected.
class Sequence {
 public:
  Sequence(Diagnostics& diags, const XmlElement& parent, std::span<const Slot> slots)
      : diags_(diags), parent_(parent), slots_(slots), counts_(slots.size(), 0) {}

  // The slot the child belongs to, or -1 when it must be skipped (already reported).
  int accept(const XmlElement& child) {
    int s = -1;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      if (slots_[i].takes(child.name)) {
        s = static_cast<int>(i);
        break;
      }
    }
    if (s < 0) {
      std::vector<std::string_view> all;
      for (const auto& slot : slots_) {
        for (auto n : slot.list()) all.push_back(n);
      }
      diags_.error(child.loc, "unknown-element",
                   "unknown element <" + child.name + "> in <" + parent_.name + ">: " +
                       (all.empty() ? std::string("expected no child elements")
                                    : "expected " + join_names(all) +
                                          diags_.did_you_mean(child.loc, child.name, all, config::Spelling::element)));
      return -1;
    }
    const auto idx = static_cast<std::size_t>(s);
    if (counts_[idx] >= slots_[idx].max) {
      diags_.error(child.loc, "duplicate-element",
                   "more than one <" + child.name + "> in <" + parent_.name + ">: expected at most " +
                       std::to_string(slots_[idx].max));
      return -1;
    }
    if (idx < current_) {
      diags_.error(child.loc, "content-order",
                   "<" + child.name + "> is out of order in <" + parent_.name + ">: expected the order " +
                       order());
    } else {
      current_ = idx;
    }
    ++counts_[idx];
    return s;
  }

  void finish() {
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      if (counts_[i] >= slots_[i].min) continue;
      const std::string what = !slots_[i].label.empty() ? std::string(slots_[i].label) : join_names(slots_[i].list());
      diags_.error(parent_.loc, "missing-element", "<" + parent_.name + "> is missing " + what);
    }
  }

 private:
  std::string order() const {
    std::string s;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      if (i != 0) s += ", ";
      const auto names = slots_[i].list();
      std::string part;
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (k != 0) part += '|';
        part += names[k];
      }
      if (names.size() > 1) part = "(" + part + ")";
      if (slots_[i].min == 0 && slots_[i].max == 1) part += '?';
      if (slots_[i].max == kMany) part += slots_[i].min == 0 ? "*" : "+";
      s += part;
    }
    return s;
  }

  Diagnostics& diags_;
  const XmlElement& parent_;
  std::span<const Slot> slots_;
  std::vector<std::uint32_t> counts_;
  std::size_t current_ = 0;
};

class Parser {
 public:
  Parser(const XmlDocument& doc, Diagnostics& diags) : doc_(doc), diags_(diags) {}

  void document(std::vector<Behaviour>& out) {
    const XmlElement& root = doc_.root();
    if (root.name == "behaviour") {
      if (auto b = behaviour(root)) out.push_back(std::move(*b));
      return;
    }
    if (root.name != "behaviours") {
      diags_.error(root.loc, "unknown-element",
                   "unexpected root element <" + root.name + ">: expected <behaviour> or <behaviours>" +
                       diags_.did_you_mean(root.loc, root.name,
                                           std::array<std::string_view, 2>{"behaviour", "behaviours"},
                                           config::Spelling::element));
      return;
    }
    AttributeReader attrs(root, diags_);
    schema_attributes(attrs);
    attrs.finish();
    no_text(root);
    const std::array slots{one_of({"behaviour"}, 1, kMany, "a <behaviour>")};
    Sequence seq(diags_, root, slots);
    for (std::size_t i = 0; i < root.children.size(); ++i) {
      const XmlElement& c = doc_.child(root, i);
      if (seq.accept(c) < 0) continue;
      if (auto b = behaviour(c)) out.push_back(std::move(*b));
    }
    seq.finish();
  }

 private:
  // Editors validating against the shipped XSD put these on the root element; they mean nothing here.
  // (The DTD, which cannot say "on the root only", allows them on every <behaviours> and <behaviour>.)
  static void schema_attributes(AttributeReader& attrs) {
    (void)attrs.optional("xmlns:xsi");
    (void)attrs.optional("xsi:noNamespaceSchemaLocation");
  }

  void no_text(const XmlElement& e) {
    if (e.text.empty()) return;
    diags_.error(e.text_loc, "unexpected-text",
                 "unexpected text " + config::quote(e.text) + " in <" + e.name +
                     ">: expected only elements and comments");
  }

  void no_children(const XmlElement& e) {
    no_text(e);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      diags_.error(c.loc, "unknown-element",
                   "unexpected element <" + c.name + "> in <" + e.name + ">: expected <" + e.name +
                       "> to be empty");
    }
  }

  std::uint64_t micros(AttributeReader& attrs, std::string_view name) {
    return attrs.unsigned_number(name, false, kMaxMicros, kMicrosWhat).value_or(0);
  }

  std::optional<Behaviour> behaviour(const XmlElement& e) {
    Behaviour b;
    b.loc = e.loc;
    AttributeReader attrs(e, diags_);
    schema_attributes(attrs);  // as the DTD has them: on a <behaviour> inside <behaviours> too
    const auto name = attrs.identifier("name", true);
    if (const auto* a = e.attribute("name")) b.name_loc = a->value_loc;
    b.min_exec_us = micros(attrs, "minExecMicroSecs");
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"init"}, 0, 1),        one_of({"draw_env"}, 0, 1),
                           one_of({"behaviour_list"}, 0, 1), one_of({"reward"}, 0, 1),
                           one_of({"applicability"}, 1, 1), one_of({"execute"}, 1, 1)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      switch (seq.accept(c)) {
        case 0: init(c, b); break;
        case 1: draw_env(c, b.draw); break;
        case 2: behaviour_list(c, b); break;
        case 3: reward(c, b); break;
        case 4: applicability(c, b.applicability); break;
        case 5: execute(c, b.execute); break;
        default: break;
      }
    }
    seq.finish();
    if (!name) return std::nullopt;
    b.name = *name;
    return b;
  }

  void init(const XmlElement& e, Behaviour& b) {
    AttributeReader attrs(e, diags_);
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"target_list"}, 0, 1)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) == 0) b.target_list = target_list(c);
    }
    seq.finish();
  }

  TargetListDecl target_list(const XmlElement& e) {
    TargetListDecl t;
    t.loc = e.loc;
    AttributeReader attrs(e, diags_);
    (void)attrs.enumeration<Src>("src", true, kSrcEnum);
    t.of_type = attrs.enumeration<ObjectType>("ofType", false, kObjectEnum).value_or(ObjectType::obstacle);
    t.updatable = attrs.boolean("updatable", false).value_or(false);
    t.sort_by = attrs.enumeration<SortBy>("sortBy", false, kSortEnum).value_or(SortBy::distance_ascending);
    attrs.finish();
    no_children(e);
    return t;
  }

  void draw_env(const XmlElement& e, std::vector<DrawItem>& out) {
    AttributeReader attrs(e, diags_);
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"pen", "line", "rect"}, 0, kMany)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) < 0) continue;
      DrawItem d;
      d.loc = c.loc;
      AttributeReader a(c, diags_);
      bool ok = true;
      const auto get = [&](std::string_view n, const AttributeReader::Range& r) {
        const auto v = a.number(n, true, r);
        ok = ok && v.has_value();
        return v.value_or(0);
      };
      if (c.name == "pen") {
        d.kind = DrawKind::pen;
        const auto colour = a.enumeration<Colour>("colour", true, kColourEnum);
        ok = colour.has_value();
        d.colour = colour.value_or(Colour::black);
      } else if (c.name == "line") {
        d.kind = DrawKind::line;
        d.a = get("x1", kCoordinate);
        d.b = get("y1", kCoordinate);
        d.c = get("x2", kCoordinate);
        d.d = get("y2", kCoordinate);
      } else {
        d.kind = DrawKind::rect;
        d.a = get("x", kCoordinate);
        d.b = get("y", kCoordinate);
        d.c = get("width", kSize);
        d.d = get("height", kSize);
      }
      a.finish();
      no_children(c);
      if (ok) out.push_back(d);
    }
    seq.finish();
  }

  void behaviour_list(const XmlElement& e, Behaviour& b) {
    b.has_list = true;
    b.list_loc = e.loc;
    AttributeReader attrs(e, diags_);
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"behaviour_ref"}, 0, kMany)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) < 0) continue;
      AttributeReader a(c, diags_);
      const auto name = a.identifier("name", true);
      a.finish();
      no_children(c);
      if (name) {
        const auto* attr = c.attribute("name");
        b.children.push_back({*name, attr->value_loc});
      }
    }
    seq.finish();
  }

  void reward(const XmlElement& e, Behaviour& b) {
    AttributeReader attrs(e, diags_);
    b.reward = attrs.number("value", false, {0, 1, "a reward"}).value_or(0.0);
    attrs.finish();
    no_children(e);
  }

  void applicability(const XmlElement& e, Applicability& app) {
    app.loc = e.loc;
    AttributeReader attrs(e, diags_);
    app.value = attrs.number("value", false, {0, 1, "an applicability"});
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"condition"}, 0, kMany)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) == 0) app.conditions.push_back(condition(c));
    }
    seq.finish();
  }

  void execute(const XmlElement& e, Execute& x) {
    x.loc = e.loc;
    AttributeReader attrs(e, diags_);
    x.initial_state = attrs.identifier("initialState", false);
    if (const auto* a = e.attribute("initialState")) x.initial_loc = a->value_loc;
    x.auto_reset = attrs.boolean("autoResetFSM", false).value_or(false);
    x.use_list = attrs.boolean("useBehaviourList", false).value_or(false);
    if (const auto* a = e.attribute("useBehaviourList")) x.use_list_loc = a->value_loc;
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"state", "goto", "kick", "turn"}, 0, kMany)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) < 0) continue;
      if (c.name == "state") {
        if (auto s = state(c)) x.states.push_back(std::move(*s));
      } else if (auto act = action(c)) {
        x.actions.push_back(std::move(*act));
      }
    }
    seq.finish();
  }

  std::optional<State> state(const XmlElement& e) {
    State s;
    s.loc = e.loc;
    AttributeReader attrs(e, diags_);
    const auto name = attrs.identifier("name", true);
    if (const auto* a = e.attribute("name")) s.name_loc = a->value_loc;
    s.min_exec_us = micros(attrs, "minExecMicroSecs");
    s.max_exec_us = micros(attrs, "maxExecMicroSecs");
    if (const auto* a = e.attribute("maxExecMicroSecs")) {
      s.max_exec_loc = a->value_loc;
      if (s.max_exec_us == 0) {
        diags_.error(a->value_loc, "out-of-range",
                     "'maxExecMicroSecs' of <state> is 0: expected a time in microseconds greater than 0");
      } else if (s.max_exec_us < s.min_exec_us) {
        diags_.error(a->value_loc, "out-of-range",
                     "'maxExecMicroSecs' of <state> (" + std::to_string(s.max_exec_us) +
                         ") is less than its minExecMicroSecs (" + std::to_string(s.min_exec_us) + ")");
      }
    }
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"draw_env", "goto", "kick", "turn", "mark_complete"}, 0, kMany),
                           one_of({"next_state"}, 1, 1), one_of({"trigger_set"}, 0, 1)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      switch (seq.accept(c)) {
        case 0:
          if (c.name == "draw_env") {
            draw_env(c, s.draw);
          } else if (auto act = action(c)) {
            s.actions.push_back(std::move(*act));
          }
          break;
        case 1: s.next = transition(c, TransitionKind::next_state); break;
        case 2: trigger_set(c, s.triggers); break;
        default: break;
      }
    }
    seq.finish();
    if (!name) return std::nullopt;
    s.name = *name;
    return s;
  }

  void trigger_set(const XmlElement& e, std::vector<Transition>& out) {
    AttributeReader attrs(e, diags_);
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"trigger_next_state", "trigger_child_behaviour"}, 1, kMany,
                                  "a <trigger_next_state> or <trigger_child_behaviour>")};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) < 0) continue;
      auto t = transition(c, c.name == "trigger_next_state" ? TransitionKind::trigger_state
                                                            : TransitionKind::trigger_child);
      if (t) out.push_back(std::move(*t));
    }
    seq.finish();
  }

  std::optional<Transition> transition(const XmlElement& e, TransitionKind kind) {
    Transition t;
    t.kind = kind;
    t.loc = e.loc;
    AttributeReader attrs(e, diags_);
    const std::string_view attr = kind == TransitionKind::next_state ? "name" : "targetName";
    const auto target = attrs.identifier(attr, true);
    if (const auto* a = e.attribute(attr)) t.target_loc = a->value_loc;
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"condition"}, kind == TransitionKind::next_state ? 0u : 1u, kMany,
                                  "a <condition>")};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) == 0) t.conditions.push_back(condition(c));
    }
    seq.finish();
    if (!target) return std::nullopt;
    t.target = *target;
    return t;
  }

  Condition condition(const XmlElement& e) {
    Condition cond;
    cond.loc = e.loc;
    const std::size_t errors_before = diags_.errors();
    AttributeReader attrs(e, diags_);
    cond.met = attrs.boolean("met", false).value_or(false);
    attrs.finish();
    no_text(e);
    const std::array slots{one_of({"robot", "ball", "shot_on_goal"}, 0, kMany)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (seq.accept(c) < 0) continue;
      if (auto t = test(c)) cond.tests.push_back(std::move(*t));
    }
    seq.finish();
    cond.broken = diags_.errors() != errors_before;
    return cond;
  }

  // Reads an <add>/<subtract> child into the test.
  void delta(const XmlElement& c, Test& t) {
    AttributeReader a(c, diags_);
    const auto v = a.number("value", true, {0, 1, "an applicability change"});
    a.finish();
    no_children(c);
    if (!v) return;
    t.has_delta = true;
    t.delta = c.name == "add" ? *v : -*v;
    t.delta_loc = c.loc;
  }

  std::optional<Test> test(const XmlElement& e) {
    Test t;
    t.loc = e.loc;
    AttributeReader attrs(e, diags_);
    bool ok = true;
    if (e.name == "shot_on_goal") {
      t.subject = TestSubject::shot_on_goal;
      const auto* facing = attrs.optional("facingGoal");
      const auto* check_facing = attrs.optional("checkFacingGoal");
      if (facing != nullptr && check_facing != nullptr) {
        diags_.error(check_facing->loc, "duplicate-attribute",
                     "<shot_on_goal> has both 'facingGoal' and 'checkFacingGoal': expected one of them");
        ok = false;
      } else if (facing == nullptr && check_facing == nullptr) {
        diags_.error(e.loc, "missing-attribute",
                     "<shot_on_goal> needs the attribute 'checkFacingGoal' (or its appendix-A spelling "
                     "'facingGoal')");
        ok = false;
      } else {
        const auto* a = facing != nullptr ? facing : check_facing;
        const auto v = config::parse_bool(a->value);
        if (!v) {
          diags_.error(a->value_loc, "bad-enum",
                       "invalid value " + config::quote(a->value) + " for attribute '" + a->name +
                           "' of <shot_on_goal>: expected " + std::string(config::kBoolSpellings));
          ok = false;
        }
        t.facing_goal = v.value_or(false);
      }
      if (const auto* p = attrs.required("probability")) {
        if (const auto level = parse_name(kProbabilityNames, p->value)) {
          t.probability = {true, *level, 0};
        } else {
          std::string why;
          const auto v = config::parse_number(p->value, why);
          if (v && *v >= 0 && *v <= 1) {
            t.probability = {false, ProbabilityLevel::high, *v};
          } else {
            diags_.error(p->value_loc, v ? "out-of-range" : "bad-enum",
                         "invalid probability " + config::quote(p->value) +
                             ": expected veryLow, low, medium, high, veryHigh or a number in [0, 1]");
            ok = false;
          }
        }
      } else {
        ok = false;
      }
      attrs.finish();
      no_text(e);
      const std::array slots{one_of({"add", "subtract"}, 0, 1)};
      Sequence seq(diags_, e, slots);
      for (std::size_t i = 0; i < e.children.size(); ++i) {
        const XmlElement& c = doc_.child(e, i);
        if (seq.accept(c) == 0) delta(c, t);
      }
      seq.finish();
      if (!ok) return std::nullopt;
      return t;
    }

    t.subject = e.name == "robot" ? TestSubject::robot : TestSubject::ball;
    if (t.subject == TestSubject::ball) t.is_found = attrs.boolean("isFound", false);
    t.within = attrs.number("within", false, kDistance);
    t.farther_than = attrs.number("fartherThan", false, kDistance);
    ok = (e.attribute("within") == nullptr || t.within) && (e.attribute("fartherThan") == nullptr || t.farther_than) &&
         (e.attribute("isFound") == nullptr || t.is_found);
    attrs.finish();
    no_text(e);
    const std::array slots{
        one_of({"absolute_position", "reference_position", "relative_ref_focus_position",
                "relative_abs_focus_position"},
               0, 1),
        one_of({"within_rect", "not_within_rect"}, 0, 1), one_of({"add", "subtract"}, 0, 1)};
    Sequence seq(diags_, e, slots);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      switch (seq.accept(c)) {
        case 0:
          t.position = position(c);
          ok = ok && t.position.has_value();
          break;
        case 1:
          t.rect = rect(c);
          ok = ok && t.rect.has_value();
          break;
        case 2: delta(c, t); break;
        default: break;
      }
    }
    seq.finish();
    if (!ok) return std::nullopt;
    const bool measures = t.within.has_value() || t.farther_than.has_value();
    if (measures && !t.position) {
      diags_.error(e.loc, "missing-element",
                   "<" + e.name + "> with '" + (t.within ? "within" : "fartherThan") +
                       "' needs a position to measure from: expected " + join_names(kPositionNames));
      return std::nullopt;
    }
    if (t.position && !measures) {
      diags_.error(t.position->loc, "missing-attribute",
                   "a position inside <" + e.name + "> needs 'within' or 'fartherThan' on <" + e.name +
                       "> to say what to test");
      return std::nullopt;
    }
    if (!t.position && !t.rect && !t.is_found) {
      diags_.error(e.loc, "empty-test",
                   "<" + e.name + "> tests nothing: expected 'within'/'fartherThan' with a position, "
                   "<within_rect> or <not_within_rect>" +
                       std::string(t.subject == TestSubject::ball ? ", or 'isFound'" : ""));
      return std::nullopt;
    }
    return t;
  }

  std::optional<Rect> rect(const XmlElement& e) {
    Rect r;
    r.loc = e.loc;
    r.inside = e.name == "within_rect";
    AttributeReader a(e, diags_);
    const auto x = a.number("x", true, kCoordinate);
    const auto y = a.number("y", true, kCoordinate);
    const auto w = a.number("width", true, kSize);
    const auto h = a.number("height", true, kSize);
    a.finish();
    no_children(e);
    if (!x || !y || !w || !h) return std::nullopt;
    r.x = *x;
    r.y = *y;
    r.width = *w;
    r.height = *h;
    return r;
  }

  std::optional<Offset> offset(AttributeReader& attrs) {
    const auto* a = attrs.required("offsetPos");
    if (a == nullptr) return std::nullopt;
    if (const auto level = parse_name(kOffsetNames, a->value)) return Offset{true, *level, 0};
    std::string why;
    const auto v = config::parse_number(a->value, why);
    if (v && *v >= -1e5 && *v <= 1e5) return Offset{false, OffsetLevel::behind, *v};
    diags_.error(a->value_loc, v ? "out-of-range" : "bad-enum",
                 "invalid offsetPos " + config::quote(a->value) +
                     ": expected closeBehind, behind, farBehind, closeInFront, inFront, farInFront, midway, or a "
                     "distance in mm (positive = behind, negative = in front, |d| <= 100000)");
    return std::nullopt;
  }

  std::optional<Position> position(const XmlElement& e) {
    Position p;
    p.loc = e.loc;
    p.kind = *parse_name(kPositionElementNames, e.name);
    AttributeReader a(e, diags_);
    bool ok = true;
    const auto need = [&](auto v) {
      ok = ok && v.has_value();
      return v;
    };
    switch (p.kind) {
      case PositionKind::absolute: {
        p.x = need(a.number("x", true, kCoordinate)).value_or(0);
        p.y = need(a.number("y", true, kCoordinate)).value_or(0);
        p.orientation_deg = a.number("orientation", false, kOrientation);
        ok = ok && (e.attribute("orientation") == nullptr || p.orientation_deg);
        break;
      }
      case PositionKind::reference:
        p.reference = need(a.enumeration<Reference>("reference", true, kReferenceEnum)).value_or(Reference::self);
        break;
      case PositionKind::relative_ref_focus:
        p.reference = need(a.enumeration<Reference>("reference", true, kReferenceEnum)).value_or(Reference::self);
        p.offset = need(offset(a)).value_or(Offset{});
        p.focus_ref = need(a.enumeration<Reference>("focusPoint", true, kReferenceEnum)).value_or(Reference::self);
        break;
      case PositionKind::relative_abs_focus:
        p.reference = need(a.enumeration<Reference>("reference", true, kReferenceEnum)).value_or(Reference::self);
        p.offset = need(offset(a)).value_or(Offset{});
        p.focus_x = need(a.number("focusPoint.x", true, kCoordinate)).value_or(0);
        p.focus_y = need(a.number("focusPoint.y", true, kCoordinate)).value_or(0);
        break;
    }
    a.finish();
    no_children(e);
    if (!ok) return std::nullopt;
    return p;
  }

  std::optional<Action> action(const XmlElement& e) {
    Action act;
    act.loc = e.loc;
    AttributeReader attrs(e, diags_);
    bool ok = true;
    if (e.name == "kick") {
      act.kind = ActionKind::kick;
      const auto k = attrs.enumeration<KickType>("type", true, kKickEnum);
      ok = k.has_value();
      act.kick = k.value_or(KickType::forward);
      attrs.finish();
      no_children(e);
      if (!ok) return std::nullopt;
      return act;
    }
    if (e.name == "mark_complete") {
      act.kind = ActionKind::mark_complete;
      ok = attrs.enumeration<MarkTarget>("target", true, kMarkEnum).has_value();
      attrs.finish();
      no_children(e);
      if (!ok) return std::nullopt;
      return act;
    }
    if (e.name == "turn") {
      act.kind = ActionKind::turn;
      const auto d = attrs.enumeration<TurnDirection>("direction", true, kTurnEnum);
      ok = d.has_value();
      act.direction = d.value_or(TurnDirection::towards);
    } else {
      act.kind = ActionKind::go_to;
      act.within = attrs.number("within", false, kDistance);
      ok = e.attribute("within") == nullptr || act.within;
    }
    attrs.finish();
    no_text(e);
    // goto takes its position and an optional control_command in either order (appendix A puts
    // the command last, the thesis figures put it first).
    bool have_position = false;
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc_.child(e, i);
      if (is_position(c.name)) {
        if (have_position) {
          diags_.error(c.loc, "duplicate-element",
                       "more than one position in <" + e.name + ">: expected exactly one");
          ok = false;
          continue;
        }
        have_position = true;
        if (auto p = position(c)) {
          act.target = *p;
        } else {
          ok = false;
        }
      } else if (c.name == "control_command" && act.kind == ActionKind::go_to) {
        if (act.control) {
          diags_.error(c.loc, "duplicate-element", "more than one <control_command> in <goto>: expected at most 1");
          continue;
        }
        act.control = control_command(c);
        ok = ok && act.control.has_value();
      } else {
        diags_.error(c.loc, "unknown-element",
                     "unknown element <" + c.name + "> in <" + e.name + ">: expected " +
                         join_names(kPositionNames) +
                         (act.kind == ActionKind::go_to ? std::string(" and optionally <control_command>") : "") +
                         diags_.did_you_mean(c.loc, c.name, kPositionNames, config::Spelling::element));
      }
    }
    if (!have_position) {
      diags_.error(e.loc, "missing-element", "<" + e.name + "> is missing a position: expected " +
                                                 join_names(kPositionNames));
      ok = false;
    }
    if (!ok) return std::nullopt;
    return act;
  }

  std::optional<ControlCommand> control_command(const XmlElement& e) {
    ControlCommand c;
    c.loc = e.loc;
    AttributeReader a(e, diags_);
    c.avoid_ball = a.boolean("avoidBall", false);
    c.avoid_obstacles = a.boolean("avoidObstacles", false);
    c.avoid_robots = a.boolean("avoidRobots", false);
    c.max_speed = a.number("maxSpeed", false, kSpeed);
    a.finish();
    no_children(e);
    const bool bad = (e.attribute("avoidBall") != nullptr && !c.avoid_ball) ||
                     (e.attribute("avoidObstacles") != nullptr && !c.avoid_obstacles) ||
                     (e.attribute("avoidRobots") != nullptr && !c.avoid_robots) ||
                     (e.attribute("maxSpeed") != nullptr && !c.max_speed);
    if (bad) return std::nullopt;
    if (!c.avoid_ball && !c.avoid_obstacles && !c.avoid_robots && !c.max_speed) {
      diags_.error(e.loc, "missing-attribute",
                   "<control_command> sets nothing: expected avoidBall, avoidObstacles, avoidRobots or maxSpeed");
      return std::nullopt;
    }
    return c;
  }

  const XmlDocument& doc_;
  Diagnostics& diags_;
};

void add_source(BehaviourSet& set, const std::string& path, std::uint32_t file, std::string_view content) {
  const std::uint64_t h = fnv1a64(content);
  set.files.push_back({path, file, h});
  set.source_hash = config::fold_file_hash(set.source_hash, h);
}

}  // namespace

void parse_document(const XmlDocument& doc, Diagnostics& diags, std::vector<Behaviour>& out) {
  Parser(doc, diags).document(out);
}

BehaviourSet parse_behaviour_set(std::span<const SourceText> sources, Diagnostics& diags) {
  BehaviourSet set;
  set.source_hash = fnv1a64("archangel-behaviour-set");
  for (const auto& s : sources) {
    const std::uint32_t file = diags.add_file(s.name);
    add_source(set, s.name, file, s.text);
    if (auto doc = config::parse_xml(s.text, file, diags)) parse_document(*doc, diags, set.behaviours);
  }
  return set;
}

BehaviourSet load_behaviour_set(std::span<const std::string> paths, Diagnostics& diags) {
  namespace fs = std::filesystem;
  BehaviourSet set;
  set.source_hash = fnv1a64("archangel-behaviour-set");
  std::vector<std::string> files;
  for (const auto& p : paths) {
    std::error_code ec;
    const auto status = fs::status(p, ec);
    if (ec || !fs::exists(status)) {
      diags.error({diags.add_file(p), 0, 0}, "io", "no such file or directory" + config::missing_path_hint(p));
      continue;
    }
    if (!fs::is_directory(status)) {
      files.push_back(p);
      continue;
    }
    std::vector<std::string> found;
    for (fs::recursive_directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() != ".xml") continue;
      std::error_code entry_ec;  // about this entry only (a link to nothing has no status)
      const fs::file_type type = it->status(entry_ec).type();
      if (type == fs::file_type::regular) {
        found.push_back(it->path().string());
      } else if (type != fs::file_type::directory) {
        // Said, not silently left out: a set without it may still check clean.
        diags.warning({diags.add_file(it->path().string()), 0, 0}, "skipped-file",
                      type == fs::file_type::not_found ? "not read: a symbolic link to nothing"
                      : type == fs::file_type::unknown ? "not read: its type cannot be read: " + entry_ec.message()
                                                       : "not read: not a regular file (a FIFO, socket or device)");
      }
    }
    if (ec) {
      diags.error({diags.add_file(p), 0, 0}, "io", "cannot list directory: " + ec.message());
      continue;
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) diags.error({diags.add_file(p), 0, 0}, "io", "directory holds no .xml behaviour files");
    files.insert(files.end(), found.begin(), found.end());
  }
  if (files.size() > capacity::kSourceFiles) {
    diags.error({}, "too-many-files",
                std::to_string(files.size()) + " behaviour files: expected at most " +
                    std::to_string(capacity::kSourceFiles));
    return set;
  }
  for (const auto& f : files) {
    std::string content;
    auto doc = config::read_xml_file(f, diags, &content);
    add_source(set, f, static_cast<std::uint32_t>(diags.file_count() - 1), content);
    if (doc) parse_document(*doc, diags, set.behaviours);
  }
  return set;
}

}  // namespace archangel::behaviours
