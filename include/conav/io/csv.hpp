#pragma once
// The CSV conav writes and reads (trials.csv, histograms.csv, trajectories.csv, suite.csv, log.csv):
// RFC 4180 quoting of a field, splitting a line back into fields, and a file read by column name whose
// every error names the file and the line.

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace conav::io {

/// `s` as one CSV field: unchanged unless it holds a comma, a quote or a newline, then quoted with "" for ".
std::string csvField(const std::string& s);

/// The fields of one line: "..." quoting with "" for a quote inside; a carriage return outside quotes is dropped.
std::vector<std::string> splitCsv(const std::string& line);

/// The fields of `s` between each `sep`, as they are (no quoting): log.csv's numbers, a --grid's values.
std::vector<std::string> splitFields(const std::string& s, char sep = ',');

/// The whole file into `text`; false when it cannot be read.
bool readTextFile(const std::filesystem::path& path, std::string& text);

/// A CSV file read by column name, with file:line in every error. The caller's `Fail` throws its own error
/// type with the message it is given (a batch's BatchError, for one).
class CsvTable {
 public:
  using Fail = void (*)(const std::string& message);
  /// Reads `path` and finds the columns of `expected_header` (plus `optional_column` when present) in its
  /// header. `drop_partial_tail`: a last line without its newline (a write cut short) is not a row.
  CsvTable(const std::filesystem::path& path, const std::string& expected_header, Fail on_error,
           bool drop_partial_tail = false, const std::string& optional_column = "");
  std::size_t rows() const { return rows_.size(); }
  bool has(const std::string& col) const { return index_.count(col) > 0; }
  /// Throws through `Fail` with "'PATH' line N: what" (N counts the header as line 1).
  [[noreturn]] void fail(std::size_t row, const std::string& what) const;
  const std::string& str(std::size_t row, const std::string& col) const;
  double real(std::size_t row, const std::string& col) const;
  long long integer(std::size_t row, const std::string& col) const;
  bool flag(std::size_t row, const std::string& col) const;  ///< "0" or "1"

 private:
  [[noreturn]] void raise(const std::string& message) const;

  std::filesystem::path path_;
  Fail fail_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<std::string>> rows_;
};

/// A whole decimal integer (std::from_chars): false for an empty text, trailing characters or overflow.
bool parseInteger(const std::string& s, long long& out);

/// A whole real number (std::strtod: decimal or scientific, inf, nan): false for an empty text or trailing
/// characters.
bool parseReal(const std::string& s, double& out);

}  // namespace conav::io
