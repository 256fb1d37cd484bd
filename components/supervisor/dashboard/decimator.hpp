// The dashboard's decimation of the 1 kHz loop into plot buckets: per bucket of `width_s`
// simulated seconds the minimum, mean and maximum of every channel, so that a spike of one
// sample still shows in a plot of a few hundred points. Pure (no DDS, no clock): fed samples,
// asked for the buckets completed since a given one. Used live (fed from the truth topic) and
// for replay (fed from a recorded CSV).
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace aftc::supervisor::dashboard {

/// The plotted channels, in this order in every row the dashboard sends.
enum Channel : std::size_t {
  kFaultF, kFhatF, kFaultR, kFhatR,  // true fault and its estimate, front and rear [N]
  kDeflF, kDeflR,                    // suspension deflections [m]
  kZsDdot, kPhiDdot,                 // body accelerations [m/s^2], [rad/s^2]
  kUF, kUR, kUNF, kUNR, kUCF, kUCR,  // command u, its Controller I part uN, its compensation uC [N]
  kRoundTripUs,                      // loop round trip, sample published -> command at the plant [us] (NaN: none)
  kChannelCount
};

/// The channel names as the page knows them (same order as Channel).
const std::array<const char*, kChannelCount>& channel_names();

using Sample = std::array<double, kChannelCount>;

struct Bucket {
  long long index = 0;  ///< floor(t / width): buckets are numbered from t = 0
  double t_s = 0;       ///< start of the bucket [s]
  std::size_t count = 0;
  std::size_t late = 0;  ///< samples whose command was late or missing
  std::array<double, kChannelCount> min{}, max{}, sum{};
  std::array<std::size_t, kChannelCount> finite{};  ///< finite samples per channel
};

/// Buckets of one run in time order. A sample of an earlier bucket than the open one (a new
/// run, or time going back) starts over.
class Decimator {
 public:
  /// width_s > 0; keep: how many completed buckets to keep (the longest window / width).
  Decimator(double width_s, std::size_t keep);

  void add(double t_s, const Sample& s, bool late);
  /// Forgets everything (a new run); the next bucket numbers continue to rise (generation).
  void reset();

  double width_s() const { return width_s_; }
  /// Bumped by reset(): a client that saw another generation starts over.
  unsigned generation() const { return generation_; }
  /// Completed buckets with index > `after`, at most `max_count` of the newest.
  std::vector<Bucket> since(long long after, std::size_t max_count) const;
  /// Index of the newest completed bucket (or min() when none).
  long long last_index() const { return done_.empty() ? std::numeric_limits<long long>::min() : done_.back().index; }
  /// Completes the open bucket (end of a recording).
  void flush();

 private:
  void open(long long index);
  double width_s_;
  std::size_t keep_;
  unsigned generation_ = 0;
  bool has_open_ = false;
  Bucket open_;
  std::deque<Bucket> done_;
};

/// One bucket as the page's row: [t, count, late, min0, mean0, max0, min1, ...]; a channel
/// without finite samples gives nulls.
nlohmann::json to_row(const Bucket& b);
nlohmann::json to_rows(const std::vector<Bucket>& buckets);

}  // namespace aftc::supervisor::dashboard
