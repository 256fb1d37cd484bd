#include "aftc/runtime/wheelbase_delay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aftc {

WheelbaseDelayTracker::WheelbaseDelayTracker(int max_lag, double window_s, double rate_hz) {
  if (max_lag < 2) throw std::invalid_argument("wheelbase delay: max_lag must be >= 2 samples");
  if (!(window_s > 0) || !(rate_hz > 0)) throw std::invalid_argument("wheelbase delay: window and rate must be > 0");
  front_.assign(static_cast<std::size_t>(max_lag) + 1, 0.0);
  cross_.assign(static_cast<std::size_t>(max_lag) + 1, 0.0);
  alpha_ = 1.0 - std::exp(-1.0 / (window_s * rate_hz));
}

void WheelbaseDelayTracker::reset() noexcept {
  std::fill(front_.begin(), front_.end(), 0.0);
  std::fill(cross_.begin(), cross_.end(), 0.0);
  head_ = 0;
  samples_ = 0;
  power_front_ = power_rear_ = 0;
}

void WheelbaseDelayTracker::set_window(int lo, int hi) noexcept {
  const int max_lag = static_cast<int>(cross_.size()) - 1;
  lo_ = std::max(1, lo);
  hi_ = std::min(max_lag - 1, hi);
  std::fill(cross_.begin() + 1, cross_.end(), 0.0);
}

void WheelbaseDelayTracker::update(double front, double rear) noexcept {
  const long size = static_cast<long>(front_.size());
  head_ = (head_ + 1) % size;
  front_[head_] = front;
  ++samples_;
  power_front_ += alpha_ * (front * front - power_front_);
  power_rear_ += alpha_ * (rear * rear - power_rear_);
  cross_[0] += alpha_ * (rear * front - cross_[0]);
  for (int l = lo_; l <= hi_; ++l) cross_[l] += alpha_ * (rear * front_[(head_ - l + size) % size] - cross_[l]);
}

DelayEstimate WheelbaseDelayTracker::estimate(double min_correlation) const noexcept {
  DelayEstimate e;
  const double norm = std::sqrt(power_front_ * power_rear_);
  if (!(norm > 0) || samples_ <= hi_) return e;
  e.at_zero = cross_[0] / norm;
  int best = -1;
  for (int l = lo_; l <= hi_; ++l) {
    if (best < 0 || cross_[l] > cross_[best]) best = l;
  }
  if (best < 0) return e;
  e.peak = cross_[best] / norm;
  e.lag = best;
  if (best > lo_ && best < hi_) {  // parabolic interpolation through the peak and its neighbours
    const double a = cross_[best - 1], b = cross_[best], c = cross_[best + 1];
    const double d = a - 2 * b + c;
    if (d < 0) e.lag = best + 0.5 * (a - c) / d;
  }
  e.found = e.peak >= min_correlation && e.peak > e.at_zero && best > lo_ && best < hi_;
  e.same_time = e.at_zero >= min_correlation && e.at_zero > e.peak;
  return e;
}

}  // namespace aftc
