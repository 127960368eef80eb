#include "conav/experiment/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::experiment {

LogHistogram::LogHistogram(double lo, int decades, int per_decade)
    : lo_(lo), decades_(decades), per_decade_(per_decade),
      bins_(static_cast<std::size_t>(decades * per_decade + 2), 0) {}

LogHistogram LogHistogram::forces() { return {1e-4, 6, 40}; }
LogHistogram LogHistogram::planTimes() { return {1e-6, 7, 40}; }

void LogHistogram::add(double x) {
  std::size_t b = 0;
  if (x >= lo_) {  // NaN and values below lo land in bin 0
    const double pos = std::floor(std::log10(x / lo_) * per_decade_);
    const auto last = bins_.size() - 1;
    b = pos >= static_cast<double>(last - 1) ? last : 1 + static_cast<std::size_t>(pos);
  }
  ++bins_[b];
}

void LogHistogram::merge(const LogHistogram& o) {
  if (o.lo_ != lo_ || o.decades_ != decades_ || o.per_decade_ != per_decade_)
    throw BatchError("cannot merge histograms with different bins");
  for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += o.bins_[i];
}

std::int64_t LogHistogram::count() const {
  std::int64_t n = 0;
  for (const auto c : bins_) n += c;
  return n;
}

double LogHistogram::percentile(double p) const {
  const std::int64_t n = count();
  if (n == 0) return 0.0;
  const auto rank = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(p / 100.0 * static_cast<double>(n))));
  std::int64_t cum = 0;
  std::size_t b = 0;
  for (; b < bins_.size(); ++b) {
    cum += bins_[b];
    if (cum >= rank) break;
  }
  if (b == 0) return 0.0;
  if (b >= bins_.size() - 1) return lo_ * std::pow(10.0, decades_);
  return lo_ * std::pow(10.0, (static_cast<double>(b) - 0.5) / per_decade_);
}

double LogHistogram::binLo(std::size_t b) const {
  return b == 0 ? 0.0 : lo_ * std::pow(10.0, static_cast<double>(b - 1) / per_decade_);
}

double LogHistogram::binHi(std::size_t b) const {
  return b + 1 >= bins_.size() ? std::numeric_limits<double>::infinity()
                               : lo_ * std::pow(10.0, static_cast<double>(b) / per_decade_);
}

void LogHistogram::addToBin(long long b, long long count) {
  if (b < 0 || static_cast<std::size_t>(b) >= bins_.size() || count < 0 ||
      count > std::numeric_limits<std::int64_t>::max() / 2048 - bins_[static_cast<std::size_t>(b)])
    throw BatchError("histogram bin " + std::to_string(b) + " with count " + std::to_string(count) +
                     " (bins are 0.." + std::to_string(bins_.size() - 1) + ", counts 0 or more, at most 2^52 in a bin)");
  bins_[static_cast<std::size_t>(b)] += count;
}

}  // namespace conav::experiment
