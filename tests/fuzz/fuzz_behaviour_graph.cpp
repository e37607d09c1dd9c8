// libFuzzer target: the shape of a behaviour set rather than its text. A few hundred bytes make a
// set of up to 96 behaviours whose behaviour lists form any graph (chains, lattices of shared
// children, hubs, cycles, self-references, duplicates), each behaviour with one of the forms the
// checker's passes distinguish (applicability by value, by a test, from its children; minimum
// times; target lists and closestTarget; states and triggers). The XML front end must take each
// in work that grows with the set, not with its paths: a set that makes the checker, the
// flattening or the engine walk every path times out here (-timeout). Whatever compiles runs in
// the engine as fuzz_behaviour_xml runs it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

#include "run_engine.hpp"

namespace {

std::string name(std::size_t i) { return "b" + std::to_string(i); }

// flags: bits 0-1 the applicability (0 a value, 1 a robot test, 2 its children's, 3 a ball
// test), 2 minExecMicroSecs, 3 a target list, 4 a goto to closestTarget, 5 two states, 6 a
// trigger of its first child, 7 a behaviour list even when it lists nothing.
std::string behaviour(std::size_t i, std::uint8_t flags, const std::vector<std::size_t>& kids) {
  const bool list = !kids.empty() || (flags & 0x80) != 0;
  std::string x = "<behaviour name=\"" + name(i) + "\"" + ((flags & 0x04) != 0 ? " minExecMicroSecs=\"2000\"" : "") + ">";
  if ((flags & 0x08) != 0) x += "<init><target_list src=\"World::videoObjects\"/></init>";
  if (list) {
    x += "<behaviour_list>";
    for (auto k : kids) x += "<behaviour_ref name=\"" + name(k) + "\"/>";
    x += "</behaviour_list>";
  }
  switch (flags & 0x03) {
    case 0: x += "<applicability value=\"1\"/>"; break;
    case 1:
      x += "<applicability><condition><robot within=\"" + std::to_string(100 + 10 * i) +
           "\"><reference_position reference=\"World::ball\"/><add value=\"0.5\"/></robot></condition></applicability>";
      break;
    case 2: x += "<applicability/>"; break;
    default:
      x += "<applicability><condition><ball isFound=\"" + std::string(i % 2 == 0 ? "true" : "false") +
           "\"><add value=\"0.7\"/></ball></condition></applicability>";
      break;
  }
  const std::string target = (flags & 0x10) != 0 ? "<reference_position reference=\"closestTarget\"/>"
                                                 : "<absolute_position x=\"" + std::to_string(10 * i) + "\" y=\"500\"/>";
  if ((flags & 0x20) != 0) {
    const std::string trigger =
        (flags & 0x40) != 0 && !kids.empty()
            ? "<trigger_set><trigger_child_behaviour targetName=\"" + name(kids.front()) +
                  "\"><condition><ball isFound=\"true\"/></condition></trigger_child_behaviour></trigger_set>"
            : "";
    x += "<execute initialState=\"s0\"><state name=\"s0\" minExecMicroSecs=\"1000\"><goto>" + target +
         "</goto><next_state name=\"s1\"><condition><ball isFound=\"false\"/></condition></next_state>" + trigger +
         "</state><state name=\"s1\"><kick type=\"forward\"/><next_state name=\"s0\"><condition met=\"true\"/>"
         "</next_state></state></execute>";
  } else if (list && (flags & 0x10) == 0) {
    x += "<execute useBehaviourList=\"true\"/>";
  } else {
    x += "<execute><goto>" + target + "</goto></execute>";
  }
  return x + "</behaviour>\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::behaviours;
  if (size == 0) return 0;
  const std::size_t n = 1 + data[0] % 96;
  std::vector<std::uint8_t> flags(n, 0);
  for (std::size_t i = 0; i < n && 1 + i < size; ++i) flags[i] = data[1 + i];
  std::vector<std::vector<std::size_t>> kids(n);
  for (std::size_t k = 1 + n; k + 1 < size; k += 2) kids[data[k] % n].push_back(data[k + 1] % n);
  std::string xml = "<behaviours>\n";
  for (std::size_t i = 0; i < n; ++i) xml += behaviour(i, flags[i], kids[i]);
  xml += "</behaviours>\n";

  archangel::config::Diagnostics diags;
  const std::vector<SourceText> sources{{"graph.xml", xml}};
  const auto set = parse_behaviour_set(sources, diags);
  if (diags.has_errors()) std::abort();  // every generated document is well-formed and grammatical
  const auto table = compile(set, diags);
  if (table) archangel::fuzz::round_trip_and_run(*table, size);
  return 0;
}
