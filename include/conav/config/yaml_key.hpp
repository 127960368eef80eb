#pragma once
// The helpers every YAML reader of conav shares (configs, scenarios, suites, sweep variants): where a node
// stands in its file, and map keys that must be plain names from a known set. A key that is itself a map
// or a list (`{a: 1}: 2`, legal YAML) is a mistake to report, not to convert.
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace conav::config {

/// " (line N)" for a node read from a file; empty for one without a position.
inline std::string yamlLine(const YAML::Node& n) {
  return n.Mark().line >= 0 ? " (line " + std::to_string(n.Mark().line + 1) + ")" : "";
}

/// "SOURCE: N problems" and one indented line per problem: the text of a file's ConfigError or ScenarioError.
inline std::string problemsText(const std::string& source, const std::vector<std::string>& problems) {
  std::string s = source + ": " + std::to_string(problems.size()) + (problems.size() == 1 ? " problem" : " problems");
  for (const auto& p : problems) s += "\n  " + p;
  return s;
}

/// The key's text when it is a scalar; otherwise false and `why` says what it was and where.
inline bool scalarKey(const YAML::Node& key, std::string& text, std::string& why) {
  if (key.IsScalar()) {
    text = key.Scalar();
    return true;
  }
  why = std::string("a key must be a plain name, not a ") + (key.IsMap() ? "map" : key.IsSequence() ? "list" : "null") +
        yamlLine(key);
  return false;
}

/// Appends to `problems` one message per key of `map` that is not a plain name or not in `allowed`,
/// each starting with `where`: "WHERE unknown key 'k' (line N) (allowed: a, b)".
inline void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& where,
                      std::vector<std::string>& problems) {
  for (const auto& kv : map) {
    std::string k, why;
    if (!scalarKey(kv.first, k, why)) {
      problems.push_back(where + why);
      continue;
    }
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      problems.push_back(where + "unknown key '" + k + "'" + yamlLine(kv.first) + " (allowed: " + list + ")");
    }
  }
}

}  // namespace conav::config
