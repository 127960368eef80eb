#pragma once
// Numbers as text: the one helper behind every file and message that prints a double. Each format keeps
// the bytes its readers (and the references checked against them) expect, so a caller names the format
// of its file rather than writing its own printf.

#include <string>

namespace conav::core {

enum class NumberFormat {
  Shortest,       ///< the shortest text that reads back to the same double (std::to_chars): batch files, so
                  ///< that a merge recomputes exactly the figures of a single run
  General4,       ///< printf %.4g: the batch acceptance checks' messages
  General6,       ///< printf %.6g (what a default ostream writes): scenario YAML, parameter messages
  General9Words,  ///< printf %.9g, with inf, -inf and nan for the non-finite values: suite.csv
  General10,      ///< printf %.10g: the numbers of a generated MuJoCo model
};

std::string formatNumber(double value, NumberFormat format);

}  // namespace conav::core
