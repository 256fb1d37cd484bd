// Rejected inputs, as the observer and controller log them: counted per reason, the first ten
// rejections of each reason and then every 1000th of it logged with the sample's sequence number.
// The log never floods, and every kind of bad input is named, by its own rule.
#pragma once

#include <spdlog/spdlog.h>

#include <array>
#include <cstring>

namespace aftc::app {

class RejectLog {
 public:
  /// Sample `seq` was rejected for `reason` (a static string: the rule that rejected it).
  void log(unsigned long long seq, const char* reason) {
    unsigned long long& n = count_for(reason);
    if (n < 10 || n % 1000 == 0) spdlog::warn("sample {} rejected: {} ({} for this reason so far)", seq, reason, n + 1);
    ++n;
  }

 private:
  unsigned long long& count_for(const char* reason) noexcept {
    for (auto& e : entries_) {
      if (e.reason == nullptr) e.reason = reason;
      if (e.reason == reason || std::strcmp(e.reason, reason) == 0) return e.n;
    }
    return other_reasons_;  // more reasons than entries: they share one count
  }

  struct Entry {
    const char* reason = nullptr;
    unsigned long long n = 0;
  };
  std::array<Entry, 8> entries_{};
  unsigned long long other_reasons_ = 0;
};

}  // namespace aftc::app
