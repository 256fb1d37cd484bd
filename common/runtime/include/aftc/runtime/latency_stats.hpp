// Latency statistics over a sliding window without allocation on the record path: a ring of
// the last N samples and percentiles computed on demand (into preallocated scratch).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace aftc {

struct LatencySummary {
  double p50 = 0, p99 = 0, p999 = 0, max = 0;  ///< same unit as recorded
  std::size_t count = 0;                       ///< samples in the window
};

class LatencyStats {
 public:
  explicit LatencyStats(std::size_t window = 8192) : ring_(window), scratch_(window) {}
  void record(double value) noexcept {
    ring_[next_] = value;
    next_ = (next_ + 1) % ring_.size();
    if (count_ < ring_.size()) ++count_;
    total_max_ = std::max(total_max_, value);
    ++total_;
  }
  /// Percentiles over the window; max is the maximum since construction/reset.
  LatencySummary summary() noexcept {
    LatencySummary s;
    s.count = count_;
    s.max = total_max_;
    if (count_ == 0) return s;
    std::copy(ring_.begin(), ring_.begin() + static_cast<long>(count_), scratch_.begin());
    auto pick = [&](double q) {
      const std::size_t i = std::min(count_ - 1, static_cast<std::size_t>(q * (count_ - 1) + 0.5));
      std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<long>(i), scratch_.begin() + static_cast<long>(count_));
      return scratch_[i];
    };
    s.p50 = pick(0.50);
    s.p99 = pick(0.99);
    s.p999 = pick(0.999);
    return s;
  }
  void reset() noexcept {
    count_ = next_ = 0;
    total_ = 0;
    total_max_ = 0;
  }
  unsigned long long total() const noexcept { return total_; }

 private:
  std::vector<double> ring_, scratch_;
  std::size_t next_ = 0, count_ = 0;
  unsigned long long total_ = 0;
  double total_max_ = 0;
};

}  // namespace aftc
