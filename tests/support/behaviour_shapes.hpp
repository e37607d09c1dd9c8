#pragma once
// Behaviour sets of a given shape, as XML text, for the tests and benchmarks of how the checker
// grows with a set (chains, lattices of shared children, long lists of siblings, long names).
#include <string>
#include <vector>

namespace archangel::test {

// One behaviour: a list of `kids` (or, with none, a goto), applicability from a robot test
// within `within` mm of one point; with `min_exec` a minimum execution time (no oscillation
// warnings between siblings).
inline std::string behaviour_xml(const std::string& name, const std::vector<std::string>& kids, int within,
                                 bool min_exec = true) {
  std::string x = "<behaviour name=\"" + name + "\"" + (min_exec ? " minExecMicroSecs=\"1000\"" : "") + ">";
  if (!kids.empty()) {
    x += "<behaviour_list>";
    for (const auto& k : kids) x += "<behaviour_ref name=\"" + k + "\"/>";
    x += "</behaviour_list>";
  }
  x += "<applicability><condition><robot within=\"" + std::to_string(within) +
       "\"><absolute_position x=\"1\" y=\"2\"/><add value=\"0.5\"/></robot></condition></applicability>";
  x += kids.empty() ? "<execute><goto><absolute_position x=\"1000\" y=\"760\"/></goto></execute>"
                    : "<execute useBehaviourList=\"true\"/>";
  return x + "</behaviour>\n";
}

// b0 lists b1, which lists b2, ... (one behaviour each).
inline std::vector<std::string> chain_behaviours(int length) {
  std::vector<std::string> out;
  for (int i = 0; i < length; ++i) {
    out.push_back(behaviour_xml("b" + std::to_string(i),
                                i + 1 < length ? std::vector<std::string>{"b" + std::to_string(i + 1)}
                                               : std::vector<std::string>{},
                                1 + i % 1000));
  }
  return out;
}

// The names of level d of a lattice: Ld_0 .. Ld_{width-1}.
inline std::vector<std::string> lattice_level(int d, int width) {
  std::vector<std::string> names;
  for (int i = 0; i < width; ++i) names.push_back("L" + std::to_string(d) + "_" + std::to_string(i));
  return names;
}

// A root over `levels` levels of `width` behaviours, each listing all of the next: width^levels
// paths. Every behaviour's test is distinct.
inline std::vector<std::string> lattice_behaviours(int width, int levels) {
  std::vector<std::string> out{behaviour_xml("root", lattice_level(1, width), 1)};
  for (int d = 1; d <= levels; ++d) {
    for (int i = 0; i < width; ++i) {
      out.push_back(behaviour_xml(lattice_level(d, width)[static_cast<std::size_t>(i)],
                                  d < levels ? lattice_level(d + 1, width) : std::vector<std::string>{},
                                  10 * d + i + 2));
    }
  }
  return out;
}

// A root listing `count` behaviours whose names are 120 letters long and differ only in their
// first few; with `misspelt`, every reference has its last letter wrong (a near miss of one name,
// and of the same length as all of them: the dearest search for the name it meant).
inline std::vector<std::string> long_named_behaviours(int count, bool misspelt) {
  const auto name = [](int i) {
    std::string n = "b" + std::to_string(i);
    return n + std::string(120 - n.size(), 'a');
  };
  std::vector<std::string> refs;
  for (int i = 0; i < count; ++i) {
    refs.push_back(name(i));
    if (misspelt) refs.back().back() = 'z';
  }
  std::vector<std::string> out{behaviour_xml("root", refs, 1)};
  for (int i = 0; i < count; ++i) out.push_back(behaviour_xml(name(i), {}, 2 + i % 1000));
  return out;
}

// Behaviours as one document.
inline std::string as_document(const std::vector<std::string>& behaviours) {
  std::string xml = "<behaviours>\n";
  for (const auto& b : behaviours) xml += b;
  return xml + "</behaviours>\n";
}

}  // namespace archangel::test
