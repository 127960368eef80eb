#include "conav/sim/log_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "conav/config/params_yaml.hpp"

namespace conav::sim {

namespace fs = std::filesystem;

namespace {

// The formats CsvLogWriter uses (logs.cpp): time %.6f, everything else %.9g.
double q9(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return std::strtod(buf, nullptr);
}
double q6f(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return std::strtod(buf, nullptr);
}

void append9(std::string& s, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, ",%.9g", v);
  s += buf;
}

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    out.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

std::string where(const std::string& source, std::int64_t line_no) {
  return source + (line_no > 0 ? ":" + std::to_string(line_no) : std::string());
}

double number(const std::string& field, const char* name, const std::string& source, std::int64_t line_no) {
  const char* begin = field.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (field.empty() || end != begin + field.size())
    throw LogError(where(source, line_no) + ": column '" + name + "' is '" + field +
                   "', not a number (is this file a conav log? re-run `conav run` to regenerate it)");
  return v;
}

std::int64_t integer(const std::string& field, const char* name, const std::string& source, std::int64_t line_no) {
  const char* begin = field.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (field.empty() || end != begin + field.size() || errno == ERANGE)
    throw LogError(where(source, line_no) + ": column '" + name + "' is '" + field + "', not an integer");
  return static_cast<std::int64_t>(v);
}

core::PlanStatus parseStatus(const std::string& name, const std::string& source, std::int64_t line_no) {
  std::string known;
  for (int i = 0; i < 32; ++i) {
    const auto s = static_cast<core::PlanStatus>(i);
    const std::string n = core::toString(s);
    if (n == "unknown") break;
    if (n == name) return s;
    known += (known.empty() ? "" : ", ") + n;
  }
  throw LogError(where(source, line_no) + ": plan status '" + name + "' is not one of: " + known);
}

std::string readLine(std::FILE* f, std::string& line) {
  line.clear();
  char buf[4096];
  while (std::fgets(buf, sizeof buf, f) != nullptr) {
    line += buf;
    if (!line.empty() && line.back() == '\n') break;
  }
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

}  // namespace

LogRow quantizeRecord(const StepRecord& r) {
  LogRow o;
  o.step = r.step;
  o.t = q6f(r.t);
  o.pose = {q9(r.pose.x), q9(r.pose.y), q9(r.pose.theta)};
  o.user = {q9(r.user.v), q9(r.user.w)};
  o.command = {q9(r.command.v), q9(r.command.w)};
  o.fc = {q9(r.fc.v), q9(r.fc.w)};
  o.fo = {q9(r.fo.v), q9(r.fo.w)};
  o.f = {q9(r.f.v), q9(r.f.w)};
  o.lambda_o = q9(r.lambda_o);
  o.lambda_p = q9(r.lambda_p);
  o.goal = {q9(r.goal.x), q9(r.goal.y), q9(r.goal.theta)};
  o.path_length = q9(r.path_length);
  o.clearance = q9(r.clearance);
  o.lambda_c = q9(r.lambda_c);
  o.has_path = r.has_path;
  o.supervised = r.supervised;
  return o;
}

LogRow parseLogLine(const std::string& line, std::int64_t step, const std::string& source, std::int64_t line_no,
                    std::size_t extra) {
  static const char* const kNames[] = {"t",        "x",        "y",      "theta",  "v_user", "w_user",
                                       "v_cmd",    "w_cmd",    "fc_v",   "fc_w",   "fo_v",   "fo_w",
                                       "f_v",      "f_w",      "lambda_o", "lambda_p", "goal_x", "goal_y",
                                       "goal_theta", "path_len", "clearance", "lambda_c", "has_path",
                                       "supervised"};
  constexpr std::size_t kColumns = sizeof kNames / sizeof kNames[0];
  const std::vector<std::string> f = splitCommas(line);
  if (f.size() != kColumns + extra)
    throw LogError(where(source, line_no) + ": " + std::to_string(f.size()) + " columns, expected " +
                   std::to_string(kColumns + extra) + " (" + logCsvHeader() + (extra > 0 ? ", and the lab models'" : "") +
                   ")");
  double v[kColumns];
  for (std::size_t i = 0; i + 2 < kColumns; ++i) v[i] = number(f[i], kNames[i], source, line_no);
  const std::int64_t has = integer(f[kColumns - 2], "has_path", source, line_no);
  const std::int64_t supervised = integer(f[kColumns - 1], "supervised", source, line_no);
  LogRow r;
  r.step = step;
  r.t = v[0];
  r.pose = {v[1], v[2], v[3]};
  r.user = {v[4], v[5]};
  r.command = {v[6], v[7]};
  r.fc = {v[8], v[9]};
  r.fo = {v[10], v[11]};
  r.f = {v[12], v[13]};
  r.lambda_o = v[14];
  r.lambda_p = v[15];
  r.goal = {v[16], v[17], v[18]};
  r.path_length = v[19];
  r.clearance = v[20];
  r.lambda_c = v[21];
  r.has_path = has != 0;
  r.supervised = supervised != 0;
  return r;
}

LogReader::LogReader(const fs::path& path) : path_(path) {
  if (!fs::exists(path))
    throw LogError(path.string() + ": no such log (run `conav run ... --out DIR` first; it writes DIR/log.csv)");
  file_ = std::fopen(path.c_str(), "r");
  if (file_ == nullptr) throw LogError(path.string() + ": cannot read: " + std::strerror(errno));
  readLine(file_, line_);
  const std::string base = logCsvHeader();
  bool ok = line_ == base;
  if (!ok && line_.rfind(base + ",", 0) == 0) {  // the lab models' columns (latency.*), in logExtraColumns' order
    for (const LogExtras e : {LogExtras{true, false}, LogExtras{false, true}, LogExtras{true, true}})
      if (line_ == base + logExtraColumns(e)) {
        ok = true;
        extra_ = (e.force_updated ? 1 : 0) + (e.sensed ? 3 : 0);
      }
  }
  if (!ok)
    throw LogError(path.string() + ":1: not a conav log.csv (header is '" + line_.substr(0, 80) + "', expected '" +
                   logCsvHeader() + "')");
}

LogReader::~LogReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool LogReader::next(LogRow& row) {
  for (;;) {
    if (std::feof(file_)) return false;
    readLine(file_, line_);
    ++line_no_;
    if (line_.empty()) {
      if (std::feof(file_)) return false;
      continue;
    }
    row = parseLogLine(line_, step_++, path_.string(), line_no_, extra_);
    return true;
  }
}

std::vector<LogRow> readLog(const fs::path& path) {
  LogReader reader(path);
  std::vector<LogRow> rows;
  LogRow r;
  while (reader.next(r)) rows.push_back(r);
  return rows;
}

std::string formatPlanLine(std::int64_t step, double t, const core::PlanResult& plan) {
  char head[96];
  std::snprintf(head, sizeof head, "plan,%lld,%.6f,%s", static_cast<long long>(step), t, core::toString(plan.status));
  std::string s = head;
  const core::GoalPrediction& g = plan.goal;
  for (double v : {g.predicted.x, g.predicted.y, g.predicted.theta, g.goal.x, g.goal.y, g.goal.theta, g.t_ahead})
    append9(s, v);
  s += "," + std::to_string(g.extensions) + "," + std::to_string(plan.found() ? plan.path.size() : 0);
  return s;
}

std::string formatPathLine(std::int64_t step, double t, const core::Path& path) {
  char head[96];
  std::snprintf(head, sizeof head, "path,%lld,%.6f,%zu", static_cast<long long>(step), t, path.size());
  std::string s = head;
  s.reserve(s.size() + path.size() * 48);
  for (const core::Pose2& p : path.poses()) {
    append9(s, p.x);
    append9(s, p.y);
    append9(s, p.theta);
  }
  return s;
}

PlanEvent parsePlanLine(const std::string& line, const std::string& source, std::int64_t line_no) {
  const std::vector<std::string> f = splitCommas(line);
  if (f.size() != 13 || f[0] != "plan")
    throw LogError(where(source, line_no) + ": a plan line has 13 fields (plan,STEP,T,STATUS,PX,PY,PTH,GX,GY,GTH,"
                                            "T_AHEAD,EXTENSIONS,POINTS), this one " +
                   std::to_string(f.size()));
  PlanEvent e;
  e.step = integer(f[1], "step", source, line_no);
  e.t = number(f[2], "t", source, line_no);
  e.status = parseStatus(f[3], source, line_no);
  e.predicted = {number(f[4], "px", source, line_no), number(f[5], "py", source, line_no),
                 number(f[6], "ptheta", source, line_no)};
  e.goal = {number(f[7], "gx", source, line_no), number(f[8], "gy", source, line_no),
            number(f[9], "gtheta", source, line_no)};
  e.t_ahead = number(f[10], "t_ahead", source, line_no);
  e.extensions = static_cast<int>(integer(f[11], "extensions", source, line_no));
  e.points = integer(f[12], "points", source, line_no);
  return e;
}

PathEvent parsePathLine(const std::string& line, const std::string& source, std::int64_t line_no) {
  const std::vector<std::string> f = splitCommas(line);
  if (f.size() < 4 || f[0] != "path")
    throw LogError(where(source, line_no) + ": a path line is path,STEP,T,N,X0,Y0,TH0,...");
  PathEvent e;
  e.step = integer(f[1], "step", source, line_no);
  e.t = number(f[2], "t", source, line_no);
  const std::int64_t n = integer(f[3], "n", source, line_no);
  if (n < 0 || f.size() != 4 + 3 * static_cast<std::size_t>(n))
    throw LogError(where(source, line_no) + ": path line says " + f[3] + " poses but has " +
                   std::to_string(f.size() - 4) + " numbers after N (expected 3 per pose)");
  e.poses.resize(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < e.poses.size(); ++i)
    e.poses[i] = {number(f[4 + 3 * i], "x", source, line_no), number(f[5 + 3 * i], "y", source, line_no),
                  number(f[6 + 3 * i], "theta", source, line_no)};
  return e;
}

PathLog readPathLog(const fs::path& path) {
  if (!fs::exists(path))
    throw LogError(path.string() + ": no such path log (episodes run by `conav run` write DIR/paths.csv; re-run "
                                   "the episode to get one)");
  std::FILE* file = std::fopen(path.c_str(), "r");
  if (file == nullptr) throw LogError(path.string() + ": cannot read: " + std::strerror(errno));
  PathLog log;
  std::string line, params_yaml;
  std::int64_t line_no = 0;
  try {
    while (!std::feof(file)) {
      readLine(file, line);
      ++line_no;
      if (line.empty()) continue;
      if (line_no == 1) {
        if (line != "# conav paths v1")
          throw LogError(path.string() + ":1: not a conav paths.csv (expected '# conav paths v1', got '" +
                         line.substr(0, 80) + "')");
        continue;
      }
      if (line.rfind("# params ", 0) == 0) {
        params_yaml += line.substr(9) + "\n";
        continue;
      }
      if (line[0] == '#') continue;
      if (line.rfind("plan,", 0) == 0) log.plans.push_back(parsePlanLine(line, path.string(), line_no));
      else if (line.rfind("path,", 0) == 0) log.paths.push_back(parsePathLine(line, path.string(), line_no));
      else
        throw LogError(path.string() + ":" + std::to_string(line_no) + ": a line starts with '" +
                       line.substr(0, 20) + "', expected 'plan,' or 'path,'");
    }
  } catch (...) {
    std::fclose(file);
    throw;
  }
  std::fclose(file);
  if (!params_yaml.empty()) {
    try {
      log.params = config::parseParams(params_yaml, path.string() + " (# params lines)");
      log.has_params = true;
    } catch (const config::ConfigError& e) {
      throw LogError(e.what());
    }
  }
  return log;
}

bool PathChangeTracker::changed(const core::Path& path, bool planned) {
  const std::vector<core::Pose2>& p = path.poses();
  bool same = p.size() == last_.size();
  if (same && planned) {
    for (std::size_t i = 0; i < p.size() && same; ++i)
      same = p[i].x == last_[i].x && p[i].y == last_[i].y && p[i].theta == last_[i].theta;
  } else if (same && !p.empty()) {
    // Without a new plan P can only be cleared; a cheap check suffices.
    same = p.front().x == last_.front().x && p.back().x == last_.back().x && p.back().y == last_.back().y;
  }
  if (same) return false;
  last_.assign(p.begin(), p.end());
  return true;
}

PathLogWriter::PathLogWriter(fs::path path) : out_(std::move(path)) {
  std::fprintf(out_.get(), "# conav paths v1\n");
}

PathLogWriter::~PathLogWriter() = default;  // unfinished: only the .partial file remains

void PathLogWriter::onStart(const Scenario& /*scenario*/, const core::Params& params) {
  std::istringstream yaml(config::dumpParams(params));
  std::string l;
  while (std::getline(yaml, l)) std::fprintf(out_.get(), "# params %s\n", l.c_str());
  next_step_ = 0;
  planned_ = false;
}

void PathLogWriter::onPlan(const core::PlanResult& result, double t) {
  line_ = formatPlanLine(next_step_, t, result);
  std::fprintf(out_.get(), "%s\n", line_.c_str());
  planned_ = true;
}

void PathLogWriter::onStep(const StepRecord& record, const core::GuidanceController& guidance) {
  if (tracker_.changed(guidance.path(), planned_)) {
    line_ = formatPathLine(record.step, record.t, guidance.path());
    std::fprintf(out_.get(), "%s\n", line_.c_str());
  }
  planned_ = false;
  next_step_ = record.step + 1;
}

void PathLogWriter::onEnd(const EpisodeSummary& /*summary*/) { out_.commit(); }

}  // namespace conav::sim
