// A command-line option that names one of a fixed set of choices (plant, operator, planner, condition): the
// text is checked against the names and parsed into the enum as it comes in, so the code past the command
// line holds the enum alone. --help shows the names and the default as for a plain string option.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "conav/io/episode_spec.hpp"

namespace conav::app {

template <class E>
CLI::Option* addChoiceOption(CLI::App* app, const std::string& flag, E& value, E (*parse)(const std::string&),
                             const std::vector<std::string>& names, const std::string& help) {
  return app->add_option_function<std::string>(flag, [&value, parse](const std::string& s) { value = parse(s); }, help)
      ->check(CLI::IsMember(names))
      ->default_str(io::name(value));
}

}  // namespace conav::app
