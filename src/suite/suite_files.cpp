#include "conav/suite/suite.hpp"

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "conav/config/params_yaml.hpp"
#include "conav/config/yaml_key.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/scenario.hpp"
#include "conav/io/csv.hpp"
#include "conav/core/number_format.hpp"

namespace conav::suite {

namespace fs = std::filesystem;
using json = nlohmann::json;

const char* toString(VideoPolicy policy) {
  switch (policy) {
    case VideoPolicy::Changed: return "changed";
    case VideoPolicy::All: return "all";
    case VideoPolicy::None: return "none";
  }
  return "changed";
}

namespace {

VideoPolicy parseVideo(const std::string& s, const std::string& where) {
  for (const VideoPolicy p : {VideoPolicy::Changed, VideoPolicy::All, VideoPolicy::None})
    if (s == toString(p)) return p;
  throw SuiteError(where + "video: '" + s + "' (expected changed, all or none)");
}

std::string at(const YAML::Node& n) { return config::yamlLine(n); }

/// The keys of `map`, each checked to be a plain name in `allowed`; the first that is not throws.
void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& where) {
  std::vector<std::string> problems;
  config::checkKeys(map, allowed, where, problems);
  if (!problems.empty()) throw SuiteError(problems.front());
}

std::string scalar(const YAML::Node& n, const std::string& what) {
  if (!n.IsScalar()) throw SuiteError(what + ": expected a single value" + at(n));
  return n.Scalar();
}

std::uint64_t unsignedValue(const YAML::Node& n, const std::string& what) {
  const std::string s = scalar(n, what);
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    if (!s.empty() && s[0] != '-') v = std::stoull(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) throw SuiteError(what + ": '" + s + "' is not a whole number >= 0" + at(n));
  return v;
}

double number(const YAML::Node& n, const std::string& what) {
  const std::string s = scalar(n, what);
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  double v = 0.0;
  is >> v;
  if (is.fail() || !is.eof() || !std::isfinite(v) || v < 0.0)
    throw SuiteError(what + ": '" + s + "' is not a finite number >= 0" + at(n));
  return v;
}

/// `set:` as a map {KEY: VALUE} or a list of KEY=VALUE.
std::vector<std::string> readSets(const YAML::Node& n, const std::string& where) {
  std::vector<std::string> out;
  if (!n) return out;
  if (n.IsMap()) {
    for (const auto& kv : n) {
      std::string k, why;
      if (!config::scalarKey(kv.first, k, why)) throw SuiteError(where + "set: " + why);
      out.push_back(k + "=" + scalar(kv.second, where + "set." + k));
    }
  } else if (n.IsSequence()) {
    for (const auto& v : n) out.push_back(scalar(v, where + "set"));
  } else if (!n.IsNull()) {
    throw SuiteError(where + "set: expected {KEY: VALUE, ...} or a list of KEY=VALUE" + at(n));
  }
  return out;
}

std::vector<std::string> names(const YAML::Node& n, const std::string& what) {
  std::vector<std::string> out;
  if (n.IsSequence()) {
    for (const auto& v : n) out.push_back(scalar(v, what));
    if (out.empty()) throw SuiteError(what + ": an empty list" + at(n));
  } else {
    out.push_back(scalar(n, what));
  }
  return out;
}

void checkName(const std::string& name, const std::vector<std::string>& allowed, const std::string& what) {
  if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) return;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw SuiteError(what + ": '" + name + "' (expected one of: " + list + ")");
}

bool goodCaseName(const std::string& n) {
  if (n.empty() || n.size() > 100 || n[0] == '.' || n[0] == '-') return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
           c == '.';
  });
}

fs::path relativeTo(const fs::path& file, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : (file.parent_path() / path).lexically_normal();
}

/// The suite file's `tolerances:` into `tol` (keys left out keep their defaults).
void readTolerances(const YAML::Node& t, const std::string& src, Tolerances& tol) {
  if (!t.IsMap()) throw SuiteError(src + "tolerances: expected a map" + at(t));
  checkKeys(t, {"time_to_goal_s", "closest_approach_m", "final_goal_distance_m", "max_force", "plan_failures"},
            src + "tolerances: ");
  if (t["time_to_goal_s"]) tol.time_to_goal_s = number(t["time_to_goal_s"], src + "tolerances.time_to_goal_s");
  if (t["closest_approach_m"])
    tol.closest_approach_m = number(t["closest_approach_m"], src + "tolerances.closest_approach_m");
  if (t["final_goal_distance_m"])
    tol.final_goal_distance_m = number(t["final_goal_distance_m"], src + "tolerances.final_goal_distance_m");
  if (t["max_force"]) tol.max_force = number(t["max_force"], src + "tolerances.max_force");
  if (t["plan_failures"])
    tol.plan_failures = static_cast<int>(std::min<std::uint64_t>(
        unsignedValue(t["plan_failures"], src + "tolerances.plan_failures"), 1000000));
}

/// The names of a case's choices as the suite file gives them; each case checks and parses its own.
struct CaseNames {
  std::string plant, op, planner, condition;
};

/// `name` as `parse` reads it, or a SuiteError naming `what` and the allowed names.
template <class E>
E parseName(const std::string& name, E (*parse)(const std::string&), const std::vector<std::string>& allowed,
            const std::string& what) {
  checkName(name, allowed, what);
  return parse(name);
}

/// The suite file's `defaults:` (plant, operator, planner, condition) over EpisodeSpec's.
CaseNames readDefaults(const YAML::Node& d, const std::string& src) {
  const io::EpisodeSpec spec;
  CaseNames defaults{io::name(spec.plant), io::name(spec.op), io::name(spec.planner), io::name(spec.condition)};
  if (!d) return defaults;
  if (!d.IsMap()) throw SuiteError(src + "defaults: expected a map" + at(d));
  checkKeys(d, {"plant", "operator", "planner", "condition"}, src + "defaults: ");
  if (d["plant"]) defaults.plant = scalar(d["plant"], src + "defaults.plant");
  if (d["operator"]) defaults.op = scalar(d["operator"], src + "defaults.operator");
  if (d["planner"]) defaults.planner = scalar(d["planner"], src + "defaults.planner");
  if (d["condition"]) defaults.condition = scalar(d["condition"], src + "defaults.condition");
  return defaults;
}

}  // namespace

std::string Suite::identity() const {
  std::string s;
  for (const Case& c : cases)
    s += c.name + "\n" + io::dumpScenario(c.spec.scenario) + io::name(c.spec.plant) + " " + io::name(c.spec.op) +
         " " + io::name(c.spec.planner) + " " + io::name(c.spec.condition) + " " + std::to_string(c.spec.seed) + "\n" +
         config::dumpParams(c.spec.params) + "---\n";
  return s;
}

Suite loadSuite(const fs::path& file, const std::string& config, const std::vector<std::string>& sets) {
  const std::string src = file.string() + ": ";
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw SuiteError(file.string() + ": cannot read the suite file");
  } catch (const YAML::Exception& e) {
    throw SuiteError(file.string() + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw SuiteError(src + "the top level must be a map with `cases:` (see docs/suites.md)");
  checkKeys(root, {"config", "set", "video", "tolerances", "defaults", "cases"}, src);
  Suite s;
  s.file = file;
  if (!config.empty()) s.config_path = config;
  else if (root["config"]) s.config_path = relativeTo(file, scalar(root["config"], src + "config")).string();
  else throw SuiteError(src + "no `config:` (a parameter file, relative to the suite file) and no --config");
  s.sets = readSets(root["set"], src);
  s.sets.insert(s.sets.end(), sets.begin(), sets.end());
  try {
    s.params = config::loadParams(s.config_path);
    if (!s.sets.empty()) config::applyOverrides(s.params, s.sets);
  } catch (const std::exception& e) {
    throw SuiteError(src + e.what());
  }
  s.config_text = config::dumpParams(s.params);
  if (root["video"]) s.video = parseVideo(scalar(root["video"], src + "video"), src);
  if (const YAML::Node t = root["tolerances"]) readTolerances(t, src, s.tolerances);
  const CaseNames defaults = readDefaults(root["defaults"], src);
  const YAML::Node cases = root["cases"];
  if (!cases || !cases.IsSequence() || cases.size() == 0)
    throw SuiteError(src + "cases: expected a non-empty list of {name, scenario | random, ...}");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const YAML::Node c = cases[i];
    std::string where = src + "cases[" + std::to_string(i) + "]: ";
    if (!c.IsMap()) throw SuiteError(where + "expected a map" + at(c));
    checkKeys(c, {"name", "scenario", "random", "protocol", "seed", "plant", "plants", "operator", "planner",
                  "condition", "set"},
              where);
    if (!c["name"]) throw SuiteError(where + "no `name:`");
    const std::string name = scalar(c["name"], where + "name");
    if (!goodCaseName(name))
      throw SuiteError(where + "name '" + name + "': use letters, digits, '-', '_' and '.' (it names a folder)");
    where = src + "case " + name + ": ";
    if (c["scenario"].IsDefined() == c["random"].IsDefined())
      throw SuiteError(where + "give one of `scenario: FILE` and `random: SEED`");
    if (c["plant"] && c["plants"]) throw SuiteError(where + "give `plant:` or `plants:`, not both");
    Case base;
    base.sets = readSets(c["set"], where);
    base.spec.params = s.params;
    try {
      if (c["protocol"]) {
        // The preset replaces the file's protocol section; the suite's and the case's sets still apply after it.
        if (!c["random"]) throw SuiteError(where + "`protocol:` draws random scenes; it needs `random: SEED`");
        base.spec.params = config::loadParams(s.config_path);
        base.spec.params.protocol = core::protocolPreset(scalar(c["protocol"], where + "protocol"));
        if (!s.sets.empty()) config::applyOverrides(base.spec.params, s.sets);
      }
      if (!base.sets.empty()) config::applyOverrides(base.spec.params, base.sets);
    } catch (const SuiteError&) {
      throw;
    } catch (const std::exception& e) {
      throw SuiteError(where + e.what());
    }
    try {
      if (c["random"]) {
        const std::uint64_t scene = unsignedValue(c["random"], where + "random");
        base.spec.scenario = io::randomScenario(scene, base.spec.params);
        base.scene = "random seed " + std::to_string(scene);
        base.spec.seed = scene;  // as `conav run --seed N`
      } else {
        const fs::path f = relativeTo(file, scalar(c["scenario"], where + "scenario"));
        base.spec.scenario = io::loadScenario(f.string(), base.spec.params);
        base.scene = f.string();
      }
    } catch (const SuiteError&) {
      throw;
    } catch (const std::exception& e) {
      throw SuiteError(where + e.what());
    }
    if (c["seed"]) base.spec.seed = unsignedValue(c["seed"], where + "seed");
    const std::string op = c["operator"] ? scalar(c["operator"], where + "operator") : defaults.op;
    const std::string planner = c["planner"] ? scalar(c["planner"], where + "planner") : defaults.planner;
    const std::string condition = c["condition"] ? scalar(c["condition"], where + "condition") : defaults.condition;
    base.spec.op = parseName(op, io::parseOperator, io::operatorNames(), where + "operator");
    base.spec.planner = parseName(planner, io::parsePlanner, io::plannerNames(), where + "planner");
    base.spec.condition = parseName(condition, io::parseCondition, io::conditionNames(), where + "condition");
    const bool several = static_cast<bool>(c["plants"]);
    const std::vector<std::string> plants =
        several ? names(c["plants"], where + "plants")
                : std::vector<std::string>{c["plant"] ? scalar(c["plant"], where + "plant") : defaults.plant};
    for (const std::string& plant : plants) {
      Case k = base;
      k.spec.plant = parseName(plant, io::parsePlant, io::plantNames(), where + "plant");
      k.name = several ? name + "-" + plant : name;  // one case per plant
      if (!seen.insert(k.name).second) throw SuiteError(where + "a second case named '" + k.name + "'");
      s.cases.push_back(std::move(k));
    }
  }
  return s;
}

// ---- suite.json --------------------------------------------------------------------------------

namespace {

/// A metric in suite.json: a number, "inf" / "-inf", or null for NaN (JSON has neither).
json metric(double v) { return std::isfinite(v) ? json(v) : std::isnan(v) ? json() : json(v > 0 ? "inf" : "-inf"); }

double metricOf(const json& j) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    throw SuiteError("'" + s + "' is not a metric (a number, \"inf\", \"-inf\" or null)");
  }
  return j.get<double>();
}

json tolerancesJson(const Tolerances& t) {
  return {{"time_to_goal_s", t.time_to_goal_s},
          {"closest_approach_m", t.closest_approach_m},
          {"final_goal_distance_m", t.final_goal_distance_m},
          {"max_force", t.max_force},
          {"plan_failures", t.plan_failures}};
}

std::string num(double v) { return core::formatNumber(v, core::NumberFormat::General9Words); }

}  // namespace

std::string suiteJson(const SuiteResult& r) {
  json j;
  j["format_version"] = kSuiteFormatVersion;
  j["suite"] = r.suite;
  j["complete"] = r.complete;
  j["video"] = toString(r.video);
  j["tolerances"] = tolerancesJson(r.tolerances);
  j["cases"] = json::array();
  for (const CaseMetrics& c : r.cases)
    j["cases"].push_back({{"name", c.name},
                          {"scene", c.scene},
                          {"plant", c.plant},
                          {"operator", c.op},
                          {"planner", c.planner},
                          {"condition", c.condition},
                          {"seed", c.seed},
                          {"set", c.sets},
                          {"outcome", c.outcome},
                          {"error", c.error},
                          {"reached_goal", c.reached_goal},
                          {"collided", c.collided},
                          {"duration_s", metric(c.duration_s)},
                          {"time_to_goal_s", c.time_to_goal_s >= 0 ? metric(c.time_to_goal_s) : json()},
                          {"closest_approach_m", metric(c.closest_approach_m)},
                          {"final_goal_distance_m", metric(c.final_goal_distance_m)},
                          {"max_force", metric(c.max_force)},
                          {"plans", c.plans},
                          {"plan_failures", c.plan_failures},
                          {"dir", c.dir}});
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string suiteCsv(const SuiteResult& r) {
  std::string s =
      "case,scene,plant,operator,planner,condition,seed,outcome,duration_s,time_to_goal_s,closest_approach_m,"
      "final_goal_distance_m,max_force,plans,plan_failures,error,dir\n";
  for (const CaseMetrics& c : r.cases)
    s += io::csvField(c.name) + "," + io::csvField(c.scene) + "," + c.plant + "," + c.op + "," + c.planner + "," +
         c.condition + "," + std::to_string(c.seed) + "," + c.outcome + "," + num(c.duration_s) + "," +
         (c.time_to_goal_s >= 0 ? num(c.time_to_goal_s) : "") + "," + num(c.closest_approach_m) + "," +
         num(c.final_goal_distance_m) + "," + num(c.max_force) + "," + std::to_string(c.plans) + "," +
         std::to_string(c.plan_failures) + "," + io::csvField(c.error) + "," + io::csvField(c.dir) + "\n";
  return s;
}

SuiteResult readSuiteResult(const fs::path& path) {
  std::error_code ec;
  const bool is_dir = fs::is_directory(path, ec);
  const fs::path file = is_dir ? path / "suite.json" : path;
  std::ifstream in(file);
  if (!in)
    throw SuiteError(file.string() + ": cannot read (give a `conav suite run --out` folder or a suite.json, e.g. "
                                     "one that `conav suite accept` wrote)");
  SuiteResult r;
  try {
    const json j = json::parse(in);
    if (!j.is_object() || j.value("format_version", -1) != kSuiteFormatVersion)
      throw SuiteError(file.string() + ": format_version " +
                       (j.is_object() && j.contains("format_version") ? j["format_version"].dump() : "missing") +
                       "; this conav reads suite results of format " + std::to_string(kSuiteFormatVersion) +
                       " (docs/suites.md)");
    r.suite = j.at("suite").get<std::string>();
    r.complete = j.at("complete").get<bool>();
    r.video = parseVideo(j.value("video", std::string("changed")), file.string() + ": ");
    const json& t = j.at("tolerances");
    r.tolerances.time_to_goal_s = t.at("time_to_goal_s").get<double>();
    r.tolerances.closest_approach_m = t.at("closest_approach_m").get<double>();
    r.tolerances.final_goal_distance_m = t.at("final_goal_distance_m").get<double>();
    r.tolerances.max_force = t.at("max_force").get<double>();
    r.tolerances.plan_failures = t.at("plan_failures").get<int>();
    const Tolerances& tl = r.tolerances;
    if (!(tl.time_to_goal_s >= 0 && tl.closest_approach_m >= 0 && tl.final_goal_distance_m >= 0 && tl.max_force >= 0 &&
          tl.plan_failures >= 0))
      throw SuiteError(file.string() + ": tolerances must be >= 0");
    std::set<std::string> seen;
    for (const json& c : j.at("cases")) {
      CaseMetrics m;
      m.name = c.at("name").get<std::string>();
      if (!goodCaseName(m.name))
        throw SuiteError(file.string() + ": case name '" + m.name + "' (letters, digits, '-', '_' and '.')");
      if (!seen.insert(m.name).second) throw SuiteError(file.string() + ": case '" + m.name + "' twice");
      m.scene = c.at("scene").get<std::string>();
      m.plant = c.at("plant").get<std::string>();
      m.op = c.at("operator").get<std::string>();
      m.planner = c.at("planner").get<std::string>();
      m.condition = c.at("condition").get<std::string>();
      m.seed = c.at("seed").get<std::uint64_t>();
      m.sets = c.at("set").get<std::vector<std::string>>();
      m.outcome = c.at("outcome").get<std::string>();
      m.error = c.value("error", std::string());
      m.reached_goal = c.at("reached_goal").get<bool>();
      m.collided = c.at("collided").get<bool>();
      m.duration_s = metricOf(c.at("duration_s"));
      m.time_to_goal_s = c.at("time_to_goal_s").is_null() ? -1.0 : metricOf(c.at("time_to_goal_s"));
      m.closest_approach_m = metricOf(c.at("closest_approach_m"));
      m.final_goal_distance_m = metricOf(c.at("final_goal_distance_m"));
      m.max_force = metricOf(c.at("max_force"));
      m.plans = c.at("plans").get<int>();
      m.plan_failures = c.at("plan_failures").get<int>();
      m.dir = c.value("dir", std::string());
      if (!m.dir.empty() && m.dir != (fs::path("cases") / m.name).string())
        throw SuiteError(file.string() + ": case " + m.name + ": dir '" + m.dir + "' (expected cases/" + m.name + ")");
      r.cases.push_back(std::move(m));
    }
  } catch (const json::exception& e) {
    throw SuiteError(file.string() + ": " + e.what());
  } catch (const SuiteError& e) {
    throw SuiteError(file.string() + ": " + e.what());
  }
  // The run folders are there only in a suite folder; a baseline of metrics alone has none.
  const fs::path folder = fs::absolute(file, ec).parent_path();
  if (fs::exists(folder / "cases", ec)) r.root = is_dir ? path : folder;
  return r;
}

// ---- comparison --------------------------------------------------------------------------------

const char* toString(Change change) {
  switch (change) {
    case Change::Unchanged: return "unchanged";
    case Change::Regression: return "regression";
    case Change::Improvement: return "improvement";
    case Change::Added: return "added";
    case Change::Missing: return "missing";
  }
  return "unchanged";
}

namespace {

int outcomeRank(const std::string& o) {
  if (o == "reached_goal") return 4;
  if (o == "operator_stopped") return 3;
  if (o == "timeout") return 2;
  if (o == "collided") return 1;
  return 0;  // error
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// `higher_is_better`: the metric's good direction; `tol`: the change that counts.
MetricChange numeric(const char* metric, double base, double now, double tol, bool higher_is_better, int digits) {
  MetricChange m{metric, fixed(base, digits), fixed(now, digits)};
  if (std::isnan(base) || std::isnan(now)) {  // a diverged run: NaN is worse than any number
    m.worse = std::isnan(now) && !std::isnan(base);
    m.better = std::isnan(base) && !std::isnan(now);
    return m;
  }
  double d = now - base;
  if (std::isinf(base) && std::isinf(now) && (base > 0) == (now > 0)) d = 0.0;  // no obstacle either time
  if (std::isnan(d)) d = std::isinf(base) ? -1e300 : 1e300;
  if (std::abs(d) > tol + 1e-12) {
    const bool up = d > 0;
    m.worse = up != higher_is_better;
    m.better = !m.worse;
  }
  return m;
}

}  // namespace

Comparison compare(const SuiteResult& baseline, const SuiteResult& now, const Tolerances& tol) {
  Comparison out;
  std::map<std::string, const CaseMetrics*> base;
  for (const CaseMetrics& c : baseline.cases) base[c.name] = &c;
  std::set<std::string> present;
  std::vector<CaseComparison> all;
  for (const CaseMetrics& n : now.cases) {
    present.insert(n.name);
    CaseComparison cc;
    cc.name = n.name;
    cc.now = &n;
    const auto it = base.find(n.name);
    if (it == base.end()) {
      cc.change = Change::Added;
      all.push_back(std::move(cc));
      continue;
    }
    const CaseMetrics& b = *it->second;
    cc.baseline = &b;
    MetricChange o{"outcome", b.outcome, n.outcome};
    if (b.outcome != n.outcome) {
      o.worse = outcomeRank(n.outcome) < outcomeRank(b.outcome);
      o.better = !o.worse;
    }
    cc.metrics.push_back(o);
    if (b.reached_goal && n.reached_goal)
      cc.metrics.push_back(numeric("time_to_goal_s", b.time_to_goal_s, n.time_to_goal_s, tol.time_to_goal_s, false, 3));
    else
      cc.metrics.push_back({"time_to_goal_s", b.reached_goal ? fixed(b.time_to_goal_s, 3) : "–",
                            n.reached_goal ? fixed(n.time_to_goal_s, 3) : "–"});
    cc.metrics.push_back(
        numeric("closest_approach_m", b.closest_approach_m, n.closest_approach_m, tol.closest_approach_m, true, 4));
    cc.metrics.push_back(numeric("final_goal_distance_m", b.final_goal_distance_m, n.final_goal_distance_m,
                                 tol.final_goal_distance_m, false, 4));
    cc.metrics.push_back(numeric("max_force", b.max_force, n.max_force, tol.max_force, false, 3));
    cc.metrics.push_back(numeric("plan_failures", b.plan_failures, n.plan_failures, tol.plan_failures, false, 0));
    // A new outcome decides alone (the other metrics of a timeout and of an arrival do not compare);
    // otherwise any metric worse beyond its tolerance makes a regression.
    const bool worse = o.worse || (!o.better && std::any_of(cc.metrics.begin(), cc.metrics.end(),
                                                            [](const MetricChange& m) { return m.worse; }));
    const bool better = !worse && std::any_of(cc.metrics.begin(), cc.metrics.end(),
                                              [](const MetricChange& m) { return m.better; });
    cc.change = worse ? Change::Regression : better ? Change::Improvement : Change::Unchanged;
    all.push_back(std::move(cc));
  }
  for (const CaseMetrics& b : baseline.cases)
    if (!present.count(b.name)) {
      CaseComparison cc;
      cc.name = b.name;
      cc.baseline = &b;
      cc.change = Change::Missing;
      all.push_back(std::move(cc));
    }
  // Regressions and missing cases first, then improvements, added, unchanged; suite order within each.
  auto rank = [](Change c) {
    switch (c) {
      case Change::Regression: return 0;
      case Change::Missing: return 1;
      case Change::Improvement: return 2;
      case Change::Added: return 3;
      case Change::Unchanged: return 4;
    }
    return 4;
  };
  std::stable_sort(all.begin(), all.end(),
                   [&](const CaseComparison& a, const CaseComparison& b) { return rank(a.change) < rank(b.change); });
  for (const CaseComparison& c : all) {
    out.regressions += c.change == Change::Regression;
    out.improvements += c.change == Change::Improvement;
    out.unchanged += c.change == Change::Unchanged;
    out.added += c.change == Change::Added;
    out.missing += c.change == Change::Missing;
  }
  out.cases = std::move(all);
  return out;
}

}  // namespace conav::suite
