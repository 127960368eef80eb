#include "conav/io/command_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "conav/core/number_format.hpp"
#include "conav/io/csv.hpp"

namespace conav::io {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line, const std::string& what) {
  throw CommandTableError("'" + path.string() + "'" + (line > 0 ? " line " + std::to_string(line) : "") + ": " +
                          what);
}

}  // namespace

int TimedTable::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

TimedTable readTimedTable(const std::filesystem::path& path, const std::vector<std::string>& required,
                          const std::vector<std::string>& allow_nan) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot be read");
  std::string line;
  if (!std::getline(in, line)) fail(path, 1, "empty file (expected a header with t," + [&] {
    std::string s;
    for (const auto& r : required) s += (s.empty() ? "" : ",") + r;
    return s;
  }() + ")");
  const std::vector<std::string> header = splitCsv(line);
  TimedTable table;
  int t_col = -1;
  std::vector<bool> nan_ok;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "t") {
      t_col = static_cast<int>(i);
      continue;
    }
    table.names.push_back(header[i]);
    nan_ok.push_back(std::find(allow_nan.begin(), allow_nan.end(), header[i]) != allow_nan.end() ||
                     std::find(allow_nan.begin(), allow_nan.end(), "*") != allow_nan.end());
  }
  if (t_col < 0) fail(path, 1, "no column 't' in the header '" + line + "'");
  for (const auto& r : required)
    if (table.column(r) < 0) fail(path, 1, "no column '" + r + "' in the header '" + line + "'");
  table.cols.resize(table.names.size());
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() != header.size())
      fail(path, line_no, std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()));
    std::size_t c = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      double v = 0.0;
      if (!parseReal(f[i], v)) fail(path, line_no, header[i] + " = '" + f[i] + "' is not a number");
      const bool is_t = static_cast<int>(i) == t_col;
      if (!std::isfinite(v) && (is_t || !nan_ok[c]))
        fail(path, line_no, header[i] + " = " + f[i] + " must be finite");
      if (is_t) {
        if (!table.t.empty() && !(v > table.t.back()))
          fail(path, line_no, "t = " + f[i] + " is not after the previous row's " + std::to_string(table.t.back()) +
                                  " (times must increase strictly)");
        table.t.push_back(v);
      } else {
        table.cols[c++].push_back(v);
      }
    }
  }
  if (table.t.empty()) fail(path, 0, "no rows (expected at least one after the header)");
  return table;
}

double holdAt(const TimedTable& table, int c, double t) {
  const auto it = std::upper_bound(table.t.begin(), table.t.end(), t);
  const std::size_t i = it == table.t.begin() ? 0 : static_cast<std::size_t>(it - table.t.begin()) - 1;
  return table.cols[static_cast<std::size_t>(c)][i];
}

std::string formatTimedTable(const TimedTable& table) {
  std::string s = "t";
  for (const auto& n : table.names) s += "," + n;
  s += "\n";
  for (std::size_t i = 0; i < table.rows(); ++i) {
    s += core::formatNumber(table.t[i], core::NumberFormat::Shortest);
    for (const auto& col : table.cols) s += "," + core::formatNumber(col[i], core::NumberFormat::Shortest);
    s += "\n";
  }
  return s;
}

CommandLogWriter::CommandLogWriter(const std::filesystem::path& path) : out_(path) {
  std::fputs("t,v,w\n", out_.get());
}

void CommandLogWriter::onStep(const StepRecord& r, const core::GuidanceController&) {
  using core::formatNumber;
  const auto shortest = core::NumberFormat::Shortest;
  const std::string row = formatNumber(r.t, shortest) + "," + formatNumber(r.exec.v, shortest) + "," +
                          formatNumber(r.exec.w, shortest) + "\n";
  std::fputs(row.c_str(), out_.get());
}

void CommandLogWriter::onEnd(const EpisodeSummary&) { out_.commit(); }

}  // namespace conav::io
