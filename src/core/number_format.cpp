#include "conav/core/number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace conav::core {

std::string formatNumber(double v, NumberFormat format) {
  char buf[64];
  switch (format) {
    case NumberFormat::Shortest: {
      const auto r = std::to_chars(buf, buf + sizeof buf, v);
      return std::string(buf, r.ptr);
    }
    case NumberFormat::General4: std::snprintf(buf, sizeof buf, "%.4g", v); break;
    case NumberFormat::General6: std::snprintf(buf, sizeof buf, "%.6g", v); break;
    case NumberFormat::General9Words:
      if (!std::isfinite(v)) return v > 0 ? "inf" : v < 0 ? "-inf" : "nan";
      std::snprintf(buf, sizeof buf, "%.9g", v);
      break;
    case NumberFormat::General10: std::snprintf(buf, sizeof buf, "%.10g", v); break;
  }
  return buf;
}

}  // namespace conav::core
