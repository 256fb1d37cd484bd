// The plant's rule for a silent controller (pure, no DDS, no clock): each loop period either
// brings command k (valid), a command that was rejected (not finite: it neither counts as
// missing nor ends a silence), or nothing. After `periods` periods in a row without a command
// the actuators go to the safe state (zero force, the passive suspension) until a valid command
// arrives again.
#pragma once

namespace aftc::plant {

class SafeStateRule {
 public:
  enum class Command { Valid, Rejected, Missing };
  enum class Change { None, Entered, Left };
  struct Verdict {
    bool safe_state = false;  ///< apply zero force this period
    Change change = Change::None;
  };

  explicit SafeStateRule(int periods) noexcept : periods_(static_cast<unsigned long long>(periods)) {}

  void reset() noexcept {
    missing_streak_ = 0;
    safe_state_ = false;
  }

  Verdict update(Command c) noexcept {
    if (c == Command::Valid) missing_streak_ = 0;
    if (c == Command::Missing) ++missing_streak_;
    Verdict v;
    v.safe_state = missing_streak_ >= periods_;
    if (v.safe_state && missing_streak_ == periods_) v.change = Change::Entered;
    if (!v.safe_state && safe_state_) v.change = Change::Left;
    safe_state_ = v.safe_state;
    return v;
  }

  bool safe_state() const noexcept { return safe_state_; }
  unsigned long long missing_streak() const noexcept { return missing_streak_; }

 private:
  unsigned long long periods_;
  unsigned long long missing_streak_ = 0;
  bool safe_state_ = false;
};

}  // namespace aftc::plant
