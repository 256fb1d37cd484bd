#include "decimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aftc::supervisor::dashboard {

const std::array<const char*, kChannelCount>& channel_names() {
  static const std::array<const char*, kChannelCount> names = {
      "f_f", "fhat_f", "f_r", "fhat_r", "defl_f", "defl_r", "zs_ddot", "phi_ddot",
      "u_f", "u_r", "uN_f", "uN_r", "uC_f", "uC_r", "round_trip_us"};
  return names;
}

Decimator::Decimator(double width_s, std::size_t keep) : width_s_(width_s), keep_(keep) {
  if (!(width_s > 0) || keep == 0) throw std::invalid_argument("Decimator: width and keep must be positive");
}

void Decimator::open(long long index) {
  open_ = Bucket{};
  open_.index = index;
  open_.t_s = index * width_s_;
  open_.min.fill(std::numeric_limits<double>::infinity());
  open_.max.fill(-std::numeric_limits<double>::infinity());
  has_open_ = true;
}

void Decimator::add(double t_s, const Sample& s, bool late) {
  if (!std::isfinite(t_s)) return;
  // A small epsilon keeps t = k * width in bucket k despite rounding (1 kHz, 10 ms buckets).
  const auto index = static_cast<long long>(std::floor(t_s / width_s_ + 1e-9));
  if (has_open_ && index < open_.index) reset();
  if (!has_open_) {
    open(index);
  } else if (index > open_.index) {
    flush();
    open(index);
  }
  ++open_.count;
  if (late) ++open_.late;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const double v = s[c];
    if (!std::isfinite(v)) continue;
    open_.min[c] = std::min(open_.min[c], v);
    open_.max[c] = std::max(open_.max[c], v);
    open_.sum[c] += v;
    ++open_.finite[c];
  }
}

void Decimator::flush() {
  if (!has_open_ || open_.count == 0) return;
  done_.push_back(open_);
  while (done_.size() > keep_) done_.pop_front();
  has_open_ = false;
}

void Decimator::reset() {
  done_.clear();
  has_open_ = false;
  ++generation_;
}

std::vector<Bucket> Decimator::since(long long after, std::size_t max_count) const {
  auto first = std::upper_bound(done_.begin(), done_.end(), after,
                                [](long long a, const Bucket& b) { return a < b.index; });
  const auto available = static_cast<std::size_t>(std::distance(first, done_.end()));
  if (available > max_count) first += static_cast<std::ptrdiff_t>(available - max_count);
  return std::vector<Bucket>(first, done_.end());
}

nlohmann::json to_row(const Bucket& b) {
  nlohmann::json row = nlohmann::json::array({b.t_s, b.count, b.late});
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (b.finite[c] == 0) {
      row.push_back(nullptr);
      row.push_back(nullptr);
      row.push_back(nullptr);
      continue;
    }
    row.push_back(b.min[c]);
    row.push_back(b.sum[c] / static_cast<double>(b.finite[c]));
    row.push_back(b.max[c]);
  }
  return row;
}

nlohmann::json to_rows(const std::vector<Bucket>& buckets) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& b : buckets) rows.push_back(to_row(b));
  return rows;
}

}  // namespace aftc::supervisor::dashboard
