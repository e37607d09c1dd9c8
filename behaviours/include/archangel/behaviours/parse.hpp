#pragma once
// Behaviour XML → AST. The grammar (thesis appendix A, plus what its figures use; `?` optional,
// `*` any number, `+` at least one, `|` choice, `&` either order). Attribute meanings, units and
// ranges are in docs/behaviour-language.md; behaviours/archangel.dtd and archangel.xsd say the same.
//
//   file            := behaviour | behaviours
//   behaviours      := behaviour+
//   behaviour       := init? draw_env? behaviour_list? reward? applicability execute
//                      @name  @minExecMicroSecs?
//   init            := target_list?
//   target_list     := EMPTY  @src=World::videoObjects @ofType? @updatable? @sortBy?
//   draw_env        := (pen | line | rect)*
//   pen             := EMPTY  @colour
//   line            := EMPTY  @x1 @y1 @x2 @y2
//   rect            := EMPTY  @x @y @width @height
//   behaviour_list  := behaviour_ref*
//   behaviour_ref   := EMPTY  @name
//   reward          := EMPTY  @value?
//   applicability   := condition*  @value?
//   execute         := (state | goto | kick | turn)*  @initialState? @autoResetFSM? @useBehaviourList?
//   state           := (draw_env | goto | kick | turn | mark_complete)* next_state trigger_set?
//                      @name @minExecMicroSecs? @maxExecMicroSecs?
//   goto            := position & control_command?   @within?
//   control_command := EMPTY  @avoidBall? @avoidObstacles? @avoidRobots? @maxSpeed?
//   turn            := position  @direction
//   kick            := EMPTY  @type
//   mark_complete   := EMPTY  @target=closestTarget
//   next_state      := condition*  @name
//   trigger_set     := (trigger_next_state | trigger_child_behaviour)+
//   trigger_next_state      := condition+  @targetName
//   trigger_child_behaviour := condition+  @targetName
//   condition       := (robot | ball | shot_on_goal)*  @met?
//   robot           := position? (within_rect | not_within_rect)? (add | subtract)?  @within? @fartherThan?
//   ball            := position? (within_rect | not_within_rect)? (add | subtract)?
//                      @isFound? @within? @fartherThan?
//   shot_on_goal    := (add | subtract)?  (@facingGoal | @checkFacingGoal) @probability
//   within_rect, not_within_rect := EMPTY  @x @y @width @height
//   add, subtract   := EMPTY  @value
//   position        := absolute_position | reference_position
//                    | relative_ref_focus_position | relative_abs_focus_position
//   absolute_position           := EMPTY  @x @y @orientation?
//   reference_position          := EMPTY  @reference
//   relative_ref_focus_position := EMPTY  @reference @offsetPos @focusPoint
//   relative_abs_focus_position := EMPTY  @reference @offsetPos @focusPoint.x @focusPoint.y
//
// Character data is not allowed anywhere (comments are). Booleans are true|false|on|off|1|0.
#include <span>
#include <string>
#include <vector>

#include <archangel/config/diagnostics.hpp>
#include <archangel/config/hash.hpp>
#include <archangel/config/xml.hpp>

#include "archangel/behaviours/ast.hpp"

namespace archangel::behaviours {

// Reads every <behaviour> of one document into `out`; reports what is wrong in `diags`.
void parse_document(const config::XmlDocument& doc, config::Diagnostics& diags, std::vector<Behaviour>& out);

// Loads a behaviour set from files and directories (directories: every *.xml below, sorted by
// path). Names are global to the set. Reports I/O, XML and grammar errors; cross-reference checks
// are check()'s job.
[[nodiscard]] BehaviourSet load_behaviour_set(std::span<const std::string> paths, config::Diagnostics& diags);

// Parses a set from in-memory sources (name, content); used by tests, fuzzers and benchmarks.
struct SourceText {
  std::string name;
  std::string text;
};
[[nodiscard]] BehaviourSet parse_behaviour_set(std::span<const SourceText> sources, config::Diagnostics& diags);

using config::fnv1a64;

}  // namespace archangel::behaviours
