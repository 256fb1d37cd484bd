#include "stages.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>

namespace aftc::supervisor {

namespace {
constexpr unsigned kSubBuckets = 128;                          ///< buckets per octave above the exact range
constexpr unsigned long long kExactBelowNs = 2 * kSubBuckets;  ///< 1 ns buckets below: 256 ns
constexpr std::size_t kBuckets = kExactBelowNs + 56 * kSubBuckets;  ///< up to 2^63 ns
}  // namespace

DurationHistogram::DurationHistogram() : positive_(kBuckets, 0) {}

std::size_t DurationHistogram::index_of(unsigned long long m) {
  if (m < kExactBelowNs) return static_cast<std::size_t>(m);
  const int e = 63 - __builtin_clzll(m) - 7;  // m >> e in [128, 255]
  return static_cast<std::size_t>(kExactBelowNs + (e - 1) * kSubBuckets + ((m >> e) - kSubBuckets));
}

double DurationHistogram::middle_ns(std::size_t index) {
  if (index < kExactBelowNs) return static_cast<double>(index);
  const std::size_t e = (index - kExactBelowNs) / kSubBuckets + 1;
  const unsigned long long lower = static_cast<unsigned long long>((index - kExactBelowNs) % kSubBuckets + kSubBuckets) << e;
  return static_cast<double>(lower) + 0.5 * static_cast<double>((1ULL << e) - 1);
}

void DurationHistogram::add(long long ns) {
  if (ns >= 0) {
    ++positive_[index_of(static_cast<unsigned long long>(ns))];
  } else {
    ++negative_[index_of(0ULL - static_cast<unsigned long long>(ns))];
  }
  max_ns_ = count_ == 0 ? ns : std::max(max_ns_, ns);
  ++count_;
  sum_ns_ += static_cast<double>(ns);
}

StageSummary DurationHistogram::summary() const {
  StageSummary s;
  s.count = count_;
  if (count_ == 0) return s;
  s.mean = sum_ns_ / static_cast<double>(count_) * 1e-3;
  s.max = static_cast<double>(max_ns_) * 1e-3;
  // Ascending: the negative durations from the largest magnitude down, then the others up.
  auto at = [&](double q) {
    const std::size_t rank = std::min(count_ - 1, static_cast<std::size_t>(q * static_cast<double>(count_ - 1) + 0.5));
    std::size_t below = 0;
    for (auto it = negative_.rbegin(); it != negative_.rend(); ++it) {
      below += it->second;
      if (below > rank) return -middle_ns(it->first) * 1e-3;
    }
    for (std::size_t i = 0; i < positive_.size(); ++i) {
      below += positive_[i];
      if (below > rank) return std::min(middle_ns(i), static_cast<double>(max_ns_)) * 1e-3;
    }
    return s.max;
  };
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  return s;
}

namespace {

/// When command k reached the plant: in its budget (truth k), after it (truth k+1), or never (0).
long long command_arrival(const aftc_msgs::PlantTruth& m, const aftc_msgs::PlantTruth* next) {
  if (m.command_received_ns() > 0) return m.command_received_ns();
  return next ? next->late_command_received_ns() : 0;
}

}  // namespace

namespace {
/// The names of StageAccumulator's stages, in the order of its Stage (stages.hpp's list).
constexpr const char* kStageNames[] = {"sample_to_controller", "estimate_wait", "controller_compute",
                                       "command_to_plant", "plant_wakeup", "plant_integrate", "plant_publish",
                                       "step", "observer_compute", "estimate_to_controller", "round_trip",
                                       "round_trip_applied"};
}  // namespace

void StageAccumulator::add_stage(Stage stage, long long a, long long b) {
  if (a > 0 && b > 0) stages_[stage].add(b - a);
}

void StageAccumulator::add(const aftc_msgs::PlantTruth& m, const aftc_msgs::PlantTruth* next) {
  StageReport& r = counts_;
  const bool lockstep = m.command_deadline_ns() == 0;
  const long long ctrl_start = std::max(m.ctrl_sample_received_ns(), m.ctrl_estimate_received_ns());
  add_stage(kSampleToController, m.sample_stamp_ns(), m.ctrl_sample_received_ns());
  if (m.ctrl_estimate_received_ns() > 0) {
    stages_[kEstimateWait].add(std::max<std::int64_t>(0, m.ctrl_estimate_received_ns() - m.ctrl_sample_received_ns()));
  }
  if (m.ctrl_sample_received_ns() > 0) add_stage(kControllerCompute, ctrl_start, m.command_stamp_ns());
  add_stage(kCommandToPlant, m.command_stamp_ns(), m.command_received_ns());
  add_stage(kPlantWakeup, m.command_received_ns(), m.step_start_ns());
  add_stage(kPlantIntegrate, m.step_start_ns(), m.step_end_ns());
  if (lockstep && next) {
    add_stage(kPlantPublish, m.step_end_ns(), next->sample_stamp_ns());
    add_stage(kStep, m.sample_stamp_ns(), next->sample_stamp_ns());
  }
  add_stage(kObserverCompute, m.estimate_inputs_ns(), m.estimate_stamp_ns());
  add_stage(kEstimateToController, m.estimate_stamp_ns(), m.ctrl_estimate_received_ns());
  const long long arrival = command_arrival(m, next);
  add_stage(kRoundTrip, m.sample_stamp_ns(), arrival);
  if (m.command_received_ns() > 0) add_stage(kRoundTripApplied, m.sample_stamp_ns(), m.step_start_ns());
  if (m.command_late()) ++r.commands_late;
  if (!lockstep && (arrival == 0 || arrival > m.command_deadline_ns())) ++r.round_trips_over_budget;
  if (!lockstep && arrival == 0) ++r.commands_never_arrived;
  if (!lockstep && m.command_received_ns() > m.command_deadline_ns()) ++r.applied_after_budget;
}

StageReport StageAccumulator::report() const {
  StageReport r = counts_;
  static_assert(sizeof kStageNames / sizeof kStageNames[0] == kStageCount, "a name for every stage");
  for (std::size_t i = 0; i < kStageCount; ++i) {
    if (const StageSummary summary = stages_[i].summary(); summary.count > 0) r.stages[kStageNames[i]] = summary;
  }
  return r;
}

std::string stamps_header() {
  return "seq,command_late,sample_stamp_ns,ctrl_sample_received_ns,ctrl_estimate_received_ns,estimate_inputs_ns,"
         "estimate_stamp_ns,command_stamp_ns,command_received_ns,command_deadline_ns,late_command_received_ns,"
         "step_start_ns,step_end_ns,command_arrivals,first_arrival_ns,last_arrival_ns";
}

std::string stamps_line(const aftc_msgs::PlantTruth& m) {
  using I = std::int64_t;
  std::string out;
  for (I v : std::initializer_list<I>{static_cast<I>(m.seq()), static_cast<I>(m.command_late()), m.sample_stamp_ns(),
                      m.ctrl_sample_received_ns(), m.ctrl_estimate_received_ns(), m.estimate_inputs_ns(),
                      m.estimate_stamp_ns(), m.command_stamp_ns(), m.command_received_ns(), m.command_deadline_ns(),
                      m.late_command_received_ns(), m.step_start_ns(), m.step_end_ns(),
                      static_cast<I>(m.command_arrivals()), m.first_arrival_ns(), m.last_arrival_ns()}) {
    out += std::to_string(v);
    out += ',';
  }
  out.pop_back();
  return out;
}

nlohmann::ordered_json to_json(const StageReport& r) {
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [name, s] : r.stages) {
    stages[name] = {{"count", s.count}, {"mean", s.mean}, {"p50", s.p50}, {"p99", s.p99}, {"p999", s.p999}, {"max", s.max}};
  }
  return {{"stages_us", stages},
          {"commands_late", r.commands_late},
          {"round_trips_over_budget", r.round_trips_over_budget},
          {"commands_never_arrived", r.commands_never_arrived},
          {"applied_after_budget", r.applied_after_budget}};
}

}  // namespace aftc::supervisor
