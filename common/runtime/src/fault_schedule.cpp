// Actuator fault schedule and state machine (see fault_schedule.hpp for the semantics).
#include "aftc/runtime/fault_schedule.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace aftc {

namespace {

/// Offsets below this magnitude [N] count as zero in any_active() (rounding left by ramps
/// that return to zero, e.g. 675 N - 250 N/s * 2.7 s).
constexpr double kNegligibleOffsetN = 1e-9;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

bool valid_actuator(Actuator a) noexcept {
  return a == Actuator::Front || a == Actuator::Rear || a == Actuator::Both;
}

bool valid_kind(FaultKind k) noexcept {
  return k == FaultKind::Ramp || k == FaultKind::Offset || k == FaultKind::Loss || k == FaultKind::Stuck ||
         k == FaultKind::Clear;
}

/// Allocation-free validity check: nullptr if valid, else a static description of the problem.
const char* invalid_reason(const FaultEvent& e) noexcept {
  if (!std::isfinite(e.time_s)) return "time_s: must be finite";
  if (e.time_s < 0) return "time_s: must be >= 0";
  if (!valid_actuator(e.actuator)) return "actuator: unknown (front, rear or both)";
  if (!valid_kind(e.kind)) return "kind: unknown (ramp, offset, loss, stuck or clear)";
  if (!std::isfinite(e.value)) return "value: must be finite";
  if (e.kind == FaultKind::Loss && !(e.value >= 0.0 && e.value <= 1.0)) {
    return "value: loss effectiveness must be in [0, 1]";
  }
  return nullptr;
}

bool earlier(const FaultEvent& a, const FaultEvent& b) noexcept { return a.time_s < b.time_s; }

}  // namespace

const char* to_string(Actuator a) {
  switch (a) {
    case Actuator::Front: return "front";
    case Actuator::Rear: return "rear";
    case Actuator::Both: return "both";
  }
  return "unknown";
}

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::Ramp: return "ramp";
    case FaultKind::Offset: return "offset";
    case FaultKind::Loss: return "loss";
    case FaultKind::Stuck: return "stuck";
    case FaultKind::Clear: return "clear";
  }
  return "unknown";
}

std::optional<Actuator> parse_actuator(const std::string& s) {
  const std::string n = lower(s);
  for (Actuator a : {Actuator::Front, Actuator::Rear, Actuator::Both}) {
    if (n == to_string(a)) return a;
  }
  return std::nullopt;
}

std::optional<FaultKind> parse_fault_kind(const std::string& s) {
  const std::string n = lower(s);
  for (FaultKind k : {FaultKind::Ramp, FaultKind::Offset, FaultKind::Loss, FaultKind::Stuck, FaultKind::Clear}) {
    if (n == to_string(k)) return k;
  }
  return std::nullopt;
}

Status check_fault_event(const FaultEvent& e) noexcept {
  const char* reason = invalid_reason(e);
  return reason ? Status::InvalidInput(reason) : Status::Ok();
}

ActuatorFaults::ActuatorFaults(std::vector<FaultEvent> schedule) : schedule_(std::move(schedule)) {
  for (std::size_t i = 0; i < schedule_.size(); ++i) {
    const Status checked = check_fault_event(schedule_[i]);
    if (!checked) {
      const FaultEvent& e = schedule_[i];
      throw std::invalid_argument("fault event #" + std::to_string(i) + " (" + to_string(e.kind) + " on " +
                                  to_string(e.actuator) + " at t = " + num(e.time_s) + " s" +
                                  (e.id.empty() ? "" : ", id '" + e.id + "'") + ", value " + num(e.value) + "): " + checked.reason);
    }
  }
  std::stable_sort(schedule_.begin(), schedule_.end(), earlier);
}

bool ActuatorFaults::add(const FaultEvent& e) noexcept {
  if (invalid_reason(e) != nullptr || e.time_s < last_time_) return false;
  // After the already processed events and after pending events at the same time (FIFO).
  const auto pos = std::upper_bound(schedule_.begin() + static_cast<std::ptrdiff_t>(next_), schedule_.end(), e,
                                    earlier);
  try {
    schedule_.insert(pos, e);  // no allocation while size < capacity (and the id fits the SSO buffer)
  } catch (...) {
    return false;  // out of memory: nothing changed (strong guarantee of insert for a single element)
  }
  return true;
}

void ActuatorFaults::advance_to(double t, const std::array<double, 2>& u_cmd) noexcept {
  while (next_ < schedule_.size() && schedule_[next_].time_s <= t) {
    const FaultEvent& e = schedule_[next_];
    const double te = e.time_s;
    const int first = e.actuator == Actuator::Rear ? 1 : 0;
    const int last = e.actuator == Actuator::Front ? 0 : 1;
    for (int i = first; i <= last; ++i) {
      const double offset_now = offset0_[i] + slope_[i] * (te - t_ref_[i]);
      switch (e.kind) {
        case FaultKind::Ramp:  // slope change, offset continuous
          if (stuck_[i]) break;
          offset0_[i] = offset_now;
          slope_[i] = e.value;
          t_ref_[i] = te;
          break;
        case FaultKind::Offset:  // step to a constant offset
          if (stuck_[i]) break;
          offset0_[i] = e.value;
          slope_[i] = 0.0;
          t_ref_[i] = te;
          break;
        case FaultKind::Loss:
          if (stuck_[i]) break;
          eff_[i] = e.value;
          break;
        case FaultKind::Stuck:  // freeze the force applied at te (offset and effectiveness included)
          if (stuck_[i]) break;
          stuck_force_[i] = eff_[i] * u_cmd[i] + offset_now;
          stuck_[i] = true;
          offset0_[i] = offset_now;
          slope_[i] = 0.0;
          t_ref_[i] = te;
          break;
        case FaultKind::Clear:
          offset0_[i] = 0.0;
          slope_[i] = 0.0;
          t_ref_[i] = te;
          eff_[i] = 1.0;
          stuck_[i] = false;
          stuck_force_[i] = 0.0;
          break;
      }
    }
    ++next_;
  }
  if (t > last_time_) last_time_ = t;
}

std::array<double, 2> ActuatorFaults::offset(double t) const noexcept {
  return {offset0_[0] + slope_[0] * (t - t_ref_[0]), offset0_[1] + slope_[1] * (t - t_ref_[1])};
}

std::array<double, 2> ActuatorFaults::applied(const std::array<double, 2>& u_cmd, double t) const noexcept {
  const std::array<double, 2> off = offset(t);
  std::array<double, 2> f{};
  for (int i = 0; i < 2; ++i) f[i] = stuck_[i] ? stuck_force_[i] : eff_[i] * u_cmd[i] + off[i];
  return f;
}

double ActuatorFaults::next_event_time() const noexcept {
  return next_ < schedule_.size() ? schedule_[next_].time_s : std::numeric_limits<double>::infinity();
}

bool ActuatorFaults::any_active() const noexcept {
  for (int i = 0; i < 2; ++i) {
    if (stuck_[i] || eff_[i] < 1.0 || slope_[i] != 0.0 || std::abs(offset0_[i]) > kNegligibleOffsetN) return true;
  }
  return false;
}

}  // namespace aftc
