#include "conav/io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace conav::io {

namespace fs = std::filesystem;

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::string> splitFields(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = s.find(sep, start);
    out.push_back(s.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) return out;
    start = c + 1;
  }
}

bool readTextFile(const fs::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

bool parseInteger(const std::string& s, long long& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

bool parseReal(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

CsvTable::CsvTable(const fs::path& path, const std::string& expected_header, Fail on_error, bool drop_partial_tail,
                   const std::string& optional_column)
    : path_(path), fail_(on_error) {
  std::string text;
  if (!readTextFile(path, text)) raise("cannot read '" + path.string() + "' (not a batch output directory?)");
  std::size_t at = 0;
  auto next = [&](std::string& line) {
    if (at >= text.size()) return false;
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos && drop_partial_tail) return false;
    line = text.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    at = nl == std::string::npos ? text.size() : nl + 1;
    return true;
  };
  std::string line;
  if (!next(line)) raise("'" + path.string() + "' is empty");
  header_ = splitCsv(line);
  for (const auto& col : splitCsv(expected_header)) {
    const auto it = std::find(header_.begin(), header_.end(), col);
    if (it == header_.end()) raise("'" + path.string() + "': no column '" + col + "' in the header");
    index_[col] = static_cast<std::size_t>(it - header_.begin());
  }
  if (!optional_column.empty()) {
    const auto it = std::find(header_.begin(), header_.end(), optional_column);
    if (it != header_.end()) index_[optional_column] = static_cast<std::size_t>(it - header_.begin());
  }
  while (next(line))
    if (!line.empty() && line != "\r") rows_.push_back(splitCsv(line));
}

void CsvTable::raise(const std::string& message) const {
  fail_(message);
  std::abort();  // a Fail that returns breaks its contract
}

void CsvTable::fail(std::size_t row, const std::string& what) const {
  raise("'" + path_.string() + "' line " + std::to_string(row + 2) + ": " + what);
}

const std::string& CsvTable::str(std::size_t row, const std::string& col) const {
  const auto& r = rows_[row];
  const std::size_t i = index_.at(col);
  if (i >= r.size() || r.size() != header_.size())
    fail(row, std::to_string(r.size()) + " fields, the header has " + std::to_string(header_.size()));
  return r[i];
}

double CsvTable::real(std::size_t row, const std::string& col) const {
  const std::string& s = str(row, col);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) fail(row, col + " = '" + s + "' is not a number");
  return v;
}

long long CsvTable::integer(std::size_t row, const std::string& col) const {
  long long v = 0;
  if (!parseInteger(str(row, col), v)) fail(row, col + " = '" + str(row, col) + "' is not an integer");
  return v;
}

bool CsvTable::flag(std::size_t row, const std::string& col) const {
  const std::string& s = str(row, col);
  if (s != "0" && s != "1") fail(row, col + " = '" + s + "' is not 0 or 1");
  return s == "1";
}

}  // namespace conav::io
