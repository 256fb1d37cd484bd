#include "aftc/runtime/fault_isolation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aftc {

const char* to_string(IsolatedKind k) {
  switch (k) {
    case IsolatedKind::None: return "none";
    case IsolatedKind::Additive: return "additive";
    case IsolatedKind::Loss: return "loss";
    case IsolatedKind::Stuck: return "stuck";
  }
  return "?";
}

const char* to_string(StuckResponse r) {
  return r == StuckResponse::Takeover ? "takeover" : r == StuckResponse::Auto ? "auto" : "controller_i";
}

const char* to_string(LossResponse r) { return r == LossResponse::Rescale ? "rescale" : "compensate"; }

void validate_isolation_config(const IsolationConfig& c) {
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  auto fraction = [](double v) { return v > 0 && v < 1; };
  if (!positive(c.window_s) || c.window_s > 10) throw InvalidSetting("window_s", "must be in (0, 10] s");
  if (!(c.confirm_s >= 0) || c.confirm_s > 10) throw InvalidSetting("confirm_s", "must be in [0, 10] s");
  if (!(c.release_s >= 0) || c.release_s > 10) throw InvalidSetting("release_s", "must be in [0, 10] s");
  if (!positive(c.active_threshold_n)) throw InvalidSetting("active_threshold_n", "must be > 0");
  if (!positive(c.min_excitation_n)) throw InvalidSetting("min_excitation_n", "must be > 0");
  if (!fraction(c.stuck_ratio)) throw InvalidSetting("stuck_ratio", "must be in (0, 1)");
  if (!fraction(c.stuck_max_eff)) throw InvalidSetting("stuck_max_eff", "must be in (0, 1)");
  if (!fraction(c.loss_max_eff)) throw InvalidSetting("loss_max_eff", "must be in (0, 1)");
  if (!fraction(c.loss_min_r2)) throw InvalidSetting("loss_min_r2", "must be in (0, 1)");
  if (!fraction(c.recover_min_eff)) throw InvalidSetting("recover_min_eff", "must be in (0, 1)");
  if (!(c.min_effectiveness > 0 && c.min_effectiveness <= 1)) {
    throw InvalidSetting("min_effectiveness", "must be in (0, 1]");
  }
  if (!(c.return_fade_s >= 0) || c.return_fade_s > 10) throw InvalidSetting("return_fade_s", "must be in [0, 10] s");
  if (!(c.settle_s >= 0) || c.settle_s > 10) throw InvalidSetting("settle_s", "must be in [0, 10] s");
  if (!(c.stuck_hold_s > 0) || c.stuck_hold_s > 10) throw InvalidSetting("stuck_hold_s", "must be in (0, 10] s");
  if (!(c.stuck_probe_n >= 0) || c.stuck_probe_n > 1000) throw InvalidSetting("stuck_probe_n", "must be in [0, 1000] N");
  if (!(c.stuck_probe_hz > 0) || c.stuck_probe_hz > 100) throw InvalidSetting("stuck_probe_hz", "must be in (0, 100] Hz");
}

FaultIsolator::FaultIsolator(const IsolationConfig& config, double rate_hz) : config_(config) {
  validate_isolation_config(config);
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("isolation: rate must be > 0 Hz");
  n_ = std::max(3, static_cast<int>(std::lround(config.window_s * rate_hz)));
  confirm_ = std::max(1, static_cast<int>(std::lround(config.confirm_s * rate_hz)));
  release_ = std::max(1, static_cast<int>(std::lround(config.release_s * rate_hz)));
  for (int i = 0; i < 2; ++i) {
    x_[i].assign(n_, 0.0);
    a_[i].assign(n_, 0.0);
    g_[i].assign(n_, 0.0);
  }
}

void FaultIsolator::reset() noexcept {
  count_ = 0;
  head_ = 0;
  for (int i = 0; i < 2; ++i) {
    for (auto* v : {&x_[i], &a_[i], &g_[i]}) std::fill(v->begin(), v->end(), 0.0);
    state_[i] = IsolationState{};
    sums_[i] = {};
    pending_[i] = IsolatedKind::None;
    pending_count_[i] = 0;
    pending_value_[i] = 0;
  }
}

IsolatedKind FaultIsolator::candidate(int i, double& value) const noexcept {
  const IsolatedKind current = state_[i].kind;
  const double n = n_;
  const std::array<double, kSums>& S = sums_[i];
  const double sx = S[kX], sa = S[kA], sg = S[kG], sxx = S[kXX], saa = S[kAA], sgg = S[kGG], sxa = S[kXA],
               sxg = S[kXG];
  // sum tau v with tau = j - (n - 1)/2
  const double stx = S[kJX] - 0.5 * (n - 1) * sx, sta = S[kJA] - 0.5 * (n - 1) * sa, stg = S[kJG] - 0.5 * (n - 1) * sg;
  value = 0;
  const double mean_g = sg / n, rms_g = std::sqrt(sgg / n);
  // A stuck actuator whose command follows its stuck force shows no fault: it stays stuck until
  // it follows the command again (e_a below).
  const bool quiet = std::abs(mean_g) < config_.active_threshold_n && rms_g < config_.active_threshold_n;
  if (quiet && current != IsolatedKind::Stuck) return IsolatedKind::None;
  // Centred and detrended second moments: <p~, q~> = sum p q - sum p sum q / n - b_p b_q stt.
  const double stt = n * (n * n - 1) / 12.0;  // sum of tau^2
  const double bx = stx / stt, ba = sta / stt, bg = stg / stt;
  const double cxx = std::max(0.0, sxx - sx * sx / n - bx * bx * stt);
  const double caa = std::max(0.0, saa - sa * sa / n - ba * ba * stt);
  const double cgg = std::max(0.0, sgg - sg * sg / n - bg * bg * stt);
  const double cxa = sxa - sx * sa / n - bx * ba * stt;
  const double cxg = sxg - sx * sg / n - bx * bg * stt;
  const double sigma_x = std::sqrt(cxx / n), sigma_a = std::sqrt(caa / n);
  const bool holds_value = current == IsolatedKind::Stuck || current == IsolatedKind::Loss;
  if (sigma_x < config_.min_excitation_n) {
    value = current == IsolatedKind::Stuck ? state_[i].stuck_force_n : state_[i].effectiveness;
    return holds_value || current == IsolatedKind::Additive ? current : IsolatedKind::Additive;
  }
  // The applied force against the command as seen (c = a - g), with Controller I's part x as the
  // instrument (see the header): e_a = <x~, a~> / <x~, c~>.
  const double cxc = cxa - cxg;
  const double e_a = std::abs(cxc) > 1e-12 * cxx ? cxa / cxc : 0.0;
  const double c0 = (sa - e_a * (sa - sg)) / n;
  if (!quiet && e_a < config_.stuck_max_eff && sigma_a < config_.stuck_ratio * sigma_x &&
      std::abs(c0) > config_.active_threshold_n) {
    value = sa / n;
    return IsolatedKind::Stuck;
  }
  if (current == IsolatedKind::Stuck && !(e_a > config_.recover_min_eff)) {
    value = quiet ? sa / n : state_[i].stuck_force_n;
    return current;
  }
  if (quiet) return IsolatedKind::None;
  const double r2 = cgg > 0 ? cxg * cxg / (cxx * cgg) : 0.0;
  const double eff = std::clamp(e_a, 0.0, 1.0);
  // A loss applies a fraction of the command and adds nothing the command does not explain: an
  // offset that steps within the window correlates with x by chance, but its intercept c0 carries
  // the offset, most of the fault's rms.
  const bool explained = std::abs(c0) < std::max(config_.active_threshold_n, 0.5 * rms_g);
  if (eff < config_.loss_max_eff && r2 > config_.loss_min_r2 && explained) {
    value = eff;
    return IsolatedKind::Loss;
  }
  return IsolatedKind::Additive;
}

void FaultIsolator::resum(int i) noexcept {
  std::array<double, kSums> S{};
  for (int j = 0; j < n_; ++j) {  // j: chronological index in the window
    const int p = head_ + j < n_ ? head_ + j : head_ + j - n_;
    const double x = x_[i][p], a = a_[i][p], g = g_[i][p];
    S[kX] += x; S[kA] += a; S[kG] += g;
    S[kXX] += x * x; S[kAA] += a * a; S[kGG] += g * g; S[kXA] += x * a; S[kXG] += x * g;
    S[kJX] += j * x; S[kJA] += j * a; S[kJG] += j * g;
  }
  sums_[i] = S;
}

void FaultIsolator::step(const Sample& in, double t_s) noexcept {
  auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
  const double last = n_ - 1;
  for (int i = 0; i < 2; ++i) {
    // The oldest sample (chronological index 0, at head_) leaves, the new one enters at n - 1;
    // every other index drops by one.
    const double x = finite(in.x[i]), a = finite(in.a[i]), g = finite(in.g[i]);
    double& ox = x_[i][head_];
    double& oa = a_[i][head_];
    double& og = g_[i][head_];
    std::array<double, kSums>& S = sums_[i];
    S[kJX] += last * x - (S[kX] - ox);
    S[kJA] += last * a - (S[kA] - oa);
    S[kJG] += last * g - (S[kG] - og);
    S[kX] += x - ox; S[kA] += a - oa; S[kG] += g - og;
    S[kXX] += x * x - ox * ox; S[kAA] += a * a - oa * oa; S[kGG] += g * g - og * og;
    S[kXA] += x * a - ox * oa; S[kXG] += x * g - ox * og;
    ox = x;
    oa = a;
    og = g;
  }
  head_ = (head_ + 1) % n_;
  ++count_;
  if (head_ == 0) {
    for (int i = 0; i < 2; ++i) resum(i);
  }
  if (count_ < n_) return;  // judge full windows only
  for (int i = 0; i < 2; ++i) {
    double value = 0;
    const IsolatedKind cand = candidate(i, value);
    IsolationState& s = state_[i];
    if (cand == s.kind) {
      pending_count_[i] = 0;
      if (cand == IsolatedKind::Stuck) s.stuck_force_n = value;
      if (cand == IsolatedKind::Loss) s.effectiveness = value;
      continue;
    }
    pending_count_[i] = cand == pending_[i] ? pending_count_[i] + 1 : 1;
    pending_[i] = cand;
    const bool to_none = cand == IsolatedKind::None && s.kind != IsolatedKind::Stuck;
    if (pending_count_[i] < (to_none ? release_ : confirm_)) continue;
    s.kind = cand;
    s.since_s = t_s;
    s.effectiveness = cand == IsolatedKind::Loss ? value : 1.0;
    s.stuck_force_n = cand == IsolatedKind::Stuck ? value : 0.0;
    pending_count_[i] = 0;
  }
}

}  // namespace aftc
