// Reading and writing the parameter set as YAML (yaml-cpp). Every key is a
// dotted parameter of core::paramTable(), written as `group: {name: value}`.
// Missing keys keep their defaults (the paper's values); unknown keys, values
// that are not numbers and violated rules are all errors.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "conav/core/params.hpp"

namespace conav::config {

/// A file that cannot be used: every problem found, each naming the key.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string source, std::vector<std::string> problems);
  const std::string& source() const { return source_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::string source_;
  std::vector<std::string> problems_;
};

/// Parses YAML text; `source` names it in messages. Throws ConfigError.
core::Params parseParams(const std::string& yaml_text, const std::string& source = "<string>");

/// Reads and validates a YAML file. Throws ConfigError.
core::Params loadParams(const std::string& path);

/// The parameter set as YAML that parseParams reads back to the same values.
std::string dumpParams(const core::Params& params);

}  // namespace conav::config
