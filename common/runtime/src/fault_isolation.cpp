#include "aftc/runtime/fault_isolation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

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
  if (!(c.recover_confirm_s >= 0) || c.recover_confirm_s > 10) {
    throw InvalidSetting("recover_confirm_s", "must be in [0, 10] s");
  }
  if (!(c.release_s >= 0) || c.release_s > 10) throw InvalidSetting("release_s", "must be in [0, 10] s");
  if (!positive(c.active_threshold_n)) throw InvalidSetting("active_threshold_n", "must be > 0");
  if (!positive(c.min_excitation_n)) throw InvalidSetting("min_excitation_n", "must be > 0");
  if (!fraction(c.min_instrument_correlation)) throw InvalidSetting("min_instrument_correlation", "must be in (0, 1)");
  if (!fraction(c.stuck_ratio)) throw InvalidSetting("stuck_ratio", "must be in (0, 1)");
  if (!(c.stuck_flat_ratio >= 0 && c.stuck_flat_ratio <= c.stuck_ratio)) {
    throw InvalidSetting("stuck_flat_ratio", "must be in [0, stuck_ratio]");
  }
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
  recover_confirm_ = std::max(1, static_cast<int>(std::lround(config.recover_confirm_s * rate_hz)));
  release_ = std::max(1, static_cast<int>(std::lround(config.release_s * rate_hz)));
  for (auto& rings : ring_) {
    for (auto& ring : rings) ring.assign(n_, 0.0);
  }
}

void FaultIsolator::reset() noexcept {
  count_ = 0;
  head_ = 0;
  for (int i = 0; i < 2; ++i) {
    for (auto& ring : ring_[i]) std::fill(ring.begin(), ring.end(), 0.0);
    state_[i] = IsolationState{};
    sums_[i] = Sums{};
    pending_[i] = IsolatedKind::None;
    pending_count_[i] = 0;
    pending_value_[i] = 0;
  }
}

namespace {

/// The detrended second moments of a window of n samples: <p~, q~> = sum p q - sum p sum q / n -
/// b_p b_q stt, with b_v = sum tau v / stt the slope, tau = j - (n - 1) / 2, stt = sum tau^2.
struct Detrended {
  double n, stt;
  std::array<double, 8> slope{};  // per signal (at most 8)
  template <class S>
  Detrended(const S& sums, double n_samples) : n(n_samples), stt(n_samples * (n_samples * n_samples - 1) / 12.0) {
    static_assert(std::tuple_size<decltype(sums.sum)>::value <= 8, "Detrended: too many signals");
    for (std::size_t v = 0; v < sums.sum.size(); ++v) slope[v] = (sums.sum_j[v] - 0.5 * (n - 1) * sums.sum[v]) / stt;
  }
  template <class S>
  double operator()(const S& sums, int product, int p, int q) const noexcept {
    return sums.product[product] - sums.sum[p] * sums.sum[q] / n - slope[p] * slope[q] * stt;
  }
};

}  // namespace

FaultIsolator::Window FaultIsolator::window(int i) const noexcept {
  const double n = n_;
  const Sums& S = sums_[i];
  Window w;
  w.mean_g = S.sum[kG] / n;
  w.rms_g = std::sqrt(S.product[kGG] / n);
  w.quiet = std::abs(w.mean_g) < config_.active_threshold_n && w.rms_g < config_.active_threshold_n;
  const Detrended C(S, n);
  auto moment = [&](int product) { return C(S, product, kProductOf[product][0], kProductOf[product][1]); };
  w.cxx = std::max(0.0, moment(kXX));
  w.caa = std::max(0.0, moment(kAA));
  w.cgg = std::max(0.0, moment(kGG));
  w.cxa = moment(kXA);
  w.cxc = moment(kXC);
  w.cxco = moment(kXCo);
  w.cxg = moment(kXG);
  w.caco = moment(kACo);
  w.ccoco = std::max(0.0, moment(kCoCo));
  w.ccc = std::max(0.0, moment(kCC));
  w.judged = std::sqrt(w.cxx / n) >= config_.min_excitation_n;
  w.instrument_r = w.cxx > 0 && w.ccc > 0 ? w.cxc / std::sqrt(w.cxx * w.ccc) : 0.0;
  return w;
}

double FaultIsolator::own_factor(const Window& w, double other) const noexcept {
  return std::abs(w.cxc) > 1e-12 * w.cxx ? (w.cxa - other * w.cxco) / w.cxc : 0.0;
}

double FaultIsolator::isolated_factor(int i) const noexcept {
  const IsolationState& s = state_[i];
  return s.kind == IsolatedKind::Stuck ? 0.0 : s.kind == IsolatedKind::Loss ? s.effectiveness : 1.0;
}

IsolatedKind FaultIsolator::candidate(int i, const Window& w, double other, double& value) const noexcept {
  const IsolatedKind current = state_[i].kind;
  const double n = n_;
  const Sums& S = sums_[i];
  value = 0;
  // A stuck actuator whose command follows its stuck force shows no fault: it stays stuck until
  // it follows the command again (e_a below).
  const bool quiet = w.quiet;
  if (quiet && current != IsolatedKind::Stuck) return IsolatedKind::None;
  const bool holds_value = current == IsolatedKind::Stuck || current == IsolatedKind::Loss;
  if (!w.judged) {
    value = current == IsolatedKind::Stuck ? state_[i].stuck_force_n : state_[i].effectiveness;
    return holds_value || current == IsolatedKind::Additive ? current : IsolatedKind::Additive;
  }
  // A factor needs an instrument that follows the command: Controller II's compensation can
  // drown Controller I's part (corr(x~, c~) near 0 or below, e_a meaningless). An isolated loss
  // is then held; otherwise the stuck hypothesis (e_a = 0) is judged on the applied force alone.
  const bool weak = w.instrument_r < config_.min_instrument_correlation;
  const double mean_own = (S.sum[kA] - other * S.sum[kCo]) / n;  // actuator i's own applied force
  // A loss applies a fraction of the command and adds nothing the command does not explain: an
  // offset that steps within the window correlates with x by chance, but its intercept carries
  // the offset, most of the fault's rms.
  auto intercept = [&](double factor) { return mean_own - factor * S.sum[kC] / n; };
  auto explained = [&](double factor) {
    return std::abs(intercept(factor)) < std::max(config_.active_threshold_n, 0.5 * w.rms_g);
  };
  if (weak && current == IsolatedKind::Loss) {
    value = state_[i].effectiveness;
    return explained(value) ? current : IsolatedKind::Additive;
  }
  const double e_window = own_factor(w, other);
  const double e_a = weak ? 0.0 : e_window;
  const double sigma_x = std::sqrt(w.cxx / n);
  const double sigma_a = std::sqrt(std::max(0.0, w.caa - 2 * other * w.caco + other * other * w.ccoco) / n);
  // Stuck: the force does not follow the command and is not what it commands; or it does not
  // move at all, whatever its level (a total loss is stuck at 0 N: compensating it would only
  // wind the command up).
  const bool flat = sigma_a < config_.stuck_flat_ratio * sigma_x;
  if (!quiet && std::abs(e_a) < config_.stuck_max_eff && sigma_a < config_.stuck_ratio * sigma_x &&
      (flat || std::abs(intercept(e_a)) > config_.active_threshold_n)) {
    value = mean_own;
    return IsolatedKind::Stuck;
  }
  if (current == IsolatedKind::Stuck && !(e_window > config_.recover_min_eff)) {
    value = quiet ? mean_own : state_[i].stuck_force_n;
    return current;
  }
  if (quiet) return IsolatedKind::None;
  if (weak) return IsolatedKind::Additive;
  const double r2 = w.cgg > 0 ? w.cxg * w.cxg / (w.cxx * w.cgg) : 0.0;
  const double eff = std::clamp(e_a, 0.0, 1.0);
  if (eff < config_.loss_max_eff && r2 > config_.loss_min_r2 && explained(e_a)) {
    value = eff;
    return IsolatedKind::Loss;
  }
  return IsolatedKind::Additive;
}

void FaultIsolator::resum(int i) noexcept {
  Sums S;
  std::array<double, kSignals> v{};
  for (int j = 0; j < n_; ++j) {  // j: chronological index in the window
    const int p = head_ + j < n_ ? head_ + j : head_ + j - n_;
    for (int s = 0; s < kSignals; ++s) {
      v[s] = ring_[i][s][p];
      S.sum[s] += v[s];
      S.sum_j[s] += j * v[s];
    }
    for (int q = 0; q < kProducts; ++q) S.product[q] += v[kProductOf[q][0]] * v[kProductOf[q][1]];
  }
  sums_[i] = S;
}

void FaultIsolator::step(const Sample& in, double t_s) noexcept {
  auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
  const double last = n_ - 1;
  for (int i = 0; i < 2; ++i) {
    // The oldest sample (chronological index 0, at head_) leaves, the new one enters at n - 1;
    // every other index drops by one.
    std::array<double, kSignals> v{};
    v[kX] = finite(in.x[i]);
    v[kC] = finite(in.c[i]);
    v[kCo] = finite(in.c_cross[i]);
    v[kG] = finite(in.g[i]);
    v[kA] = v[kC] + v[kCo] + v[kG];
    std::array<double, kSignals> old{};
    Sums& S = sums_[i];
    for (int s = 0; s < kSignals; ++s) {
      double& slot = ring_[i][s][head_];
      old[s] = slot;
      S.sum_j[s] += last * v[s] - (S.sum[s] - old[s]);
      S.sum[s] += v[s] - old[s];
      slot = v[s];
    }
    for (int q = 0; q < kProducts; ++q) {
      const int p0 = kProductOf[q][0], p1 = kProductOf[q][1];
      S.product[q] += v[p0] * v[p1] - old[p0] * old[p1];
    }
  }
  head_ = (head_ + 1) % n_;
  ++count_;
  if (head_ == 0) {
    for (int i = 0; i < 2; ++i) resum(i);
  }
  if (count_ < n_) return;  // judge full windows only
  // The other actuator's factor in each one's window: first as isolated, then as its own window
  // shows it with that (a fault on both at once is not isolated on either yet).
  const std::array<Window, 2> w{window(0), window(1)};
  std::array<double, 2> other{};
  for (int i = 0; i < 2; ++i) {
    const int j = 1 - i;
    const bool stuck = state_[j].kind == IsolatedKind::Stuck;
    const bool seen = stuck || (!w[j].quiet && w[j].instrument_r >= config_.min_instrument_correlation);
    other[i] = seen ? std::clamp(own_factor(w[j], isolated_factor(i)), 0.0, 1.0) : isolated_factor(j);
  }
  for (int i = 0; i < 2; ++i) {
    double value = 0;
    const IsolatedKind cand = candidate(i, w[i], other[i], value);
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
    const int needed = to_none ? release_ : s.kind == IsolatedKind::Stuck ? recover_confirm_ : confirm_;
    if (pending_count_[i] < needed) continue;
    s.kind = cand;
    s.since_s = t_s;
    s.effectiveness = cand == IsolatedKind::Loss ? value : 1.0;
    s.stuck_force_n = cand == IsolatedKind::Stuck ? value : 0.0;
    pending_count_[i] = 0;
  }
}

}  // namespace aftc
