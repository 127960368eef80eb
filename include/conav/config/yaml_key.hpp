#pragma once
// Map keys in the YAML files conav reads (configs, scenarios, sweep variants) are plain names; a key
// that is itself a map or a list (`{a: 1}: 2`, legal YAML) is a mistake to report, not to convert.
#include <string>

#include <yaml-cpp/yaml.h>

namespace conav::config {

/// The key's text when it is a scalar; otherwise false and `why` says what it was and where.
inline bool scalarKey(const YAML::Node& key, std::string& text, std::string& why) {
  if (key.IsScalar()) {
    text = key.Scalar();
    return true;
  }
  why = std::string("a key must be a plain name, not a ") + (key.IsMap() ? "map" : key.IsSequence() ? "list" : "null") +
        (key.Mark().line >= 0 ? " (line " + std::to_string(key.Mark().line + 1) + ")" : "");
  return false;
}

}  // namespace conav::config
