#pragma once
// The histograms a batch keeps of every trial (|f| of each force-loop step, the wall time of each plan):
// fixed log-spaced bins, so the histograms of two trials, two shards or two machines add up exactly.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace conav::experiment {

/// Unusable batch input: an option, a shard, an output directory, or batch
/// outputs that cannot be read or merged. The CLI exits 2 on it.
class BatchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A mergeable histogram with log-spaced bins: bin 0 holds values below `lo`
/// (reported as 0), bin b in 1..n holds [lo·10^{(b−1)/m}, lo·10^{b/m}) with m
/// bins per decade, bin n+1 holds values ≥ lo·10^{decades}. Percentiles are
/// nearest-rank over the bins and return the bin's geometric centre, within
/// ±(10^{1/(2m)} − 1) of the value (±2.9 % for m = 40).
class LogHistogram {
 public:
  LogHistogram(double lo, int decades, int per_decade);
  static LogHistogram forces();     ///< |f| (command-space units): 1e-4 … 1e2, 40 bins per decade
  static LogHistogram planTimes();  ///< seconds: 1e-6 … 1e1, 40 bins per decade

  void add(double x);
  /// Adds another histogram's counts; throws BatchError if the layouts differ.
  void merge(const LogHistogram& other);
  std::int64_t count() const;
  std::int64_t countBelowLo() const { return bins_.front(); }
  double percentile(double p) const;  ///< p in [0, 100]; 0 when empty

  /// The counts, bin 0 (below lo) to n+1 (overflow).
  const std::vector<std::int64_t>& bins() const { return bins_; }
  /// Bin b's range [binLo(b), binHi(b)): 0 for bin 0's lower edge, +inf for the overflow bin's upper one.
  double binLo(std::size_t b) const;
  double binHi(std::size_t b) const;
  /// Adds `count` values to bin `b`; BatchError unless 0 <= b < bins().size() and count >= 0.
  void addToBin(long long b, long long count);

  double lo() const { return lo_; }
  int decades() const { return decades_; }
  int perDecade() const { return per_decade_; }

 private:
  double lo_;
  int decades_, per_decade_;
  std::vector<std::int64_t> bins_;
};

}  // namespace conav::experiment
