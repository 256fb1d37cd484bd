#include "stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numeric>

namespace aftc::supervisor {

StageSummary summarize(std::vector<double> v) {
  StageSummary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))]; };
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  s.max = v.back();
  return s;
}

namespace {

/// Stamps b - a [us] of one stage, when both were taken.
void add(std::map<std::string, std::vector<double>>& out, const char* stage, long long a, long long b) {
  if (a > 0 && b > 0) out[stage].push_back((b - a) * 1e-3);
}

/// When command k reached the plant: in its budget (truth k), after it (truth k+1), or never (0).
long long command_arrival(const aftc_msgs::PlantTruth& m, const aftc_msgs::PlantTruth* next) {
  if (m.command_received_ns() > 0) return m.command_received_ns();
  return next ? next->late_command_received_ns() : 0;
}

}  // namespace

StageReport stage_report(const std::map<unsigned long long, aftc_msgs::PlantTruth>& truth, std::size_t expected) {
  std::map<std::string, std::vector<double>> v;
  StageReport r;
  for (std::size_t k = 0; k < expected; ++k) {
    const auto it = truth.find(k);
    if (it == truth.end()) continue;
    const aftc_msgs::PlantTruth& m = it->second;
    const auto nx = truth.find(k + 1);
    const aftc_msgs::PlantTruth* next = nx == truth.end() ? nullptr : &nx->second;
    const bool lockstep = m.command_deadline_ns() == 0;
    const long long ctrl_start = std::max(m.ctrl_sample_received_ns(), m.ctrl_estimate_received_ns());
    add(v, "sample_to_controller", m.sample_stamp_ns(), m.ctrl_sample_received_ns());
    if (m.ctrl_estimate_received_ns() > 0) {
      v["estimate_wait"].push_back(std::max<std::int64_t>(0, m.ctrl_estimate_received_ns() - m.ctrl_sample_received_ns()) * 1e-3);
    }
    if (m.ctrl_sample_received_ns() > 0) add(v, "controller_compute", ctrl_start, m.command_stamp_ns());
    add(v, "command_to_plant", m.command_stamp_ns(), m.command_received_ns());
    add(v, "plant_wakeup", m.command_received_ns(), m.step_start_ns());
    add(v, "plant_integrate", m.step_start_ns(), m.step_end_ns());
    if (lockstep && next) {
      add(v, "plant_publish", m.step_end_ns(), next->sample_stamp_ns());
      add(v, "step", m.sample_stamp_ns(), next->sample_stamp_ns());
    }
    add(v, "observer_compute", m.estimate_inputs_ns(), m.estimate_stamp_ns());
    add(v, "estimate_to_controller", m.estimate_stamp_ns(), m.ctrl_estimate_received_ns());
    const long long arrival = command_arrival(m, next);
    add(v, "round_trip", m.sample_stamp_ns(), arrival);
    if (m.command_received_ns() > 0) add(v, "round_trip_applied", m.sample_stamp_ns(), m.step_start_ns());
    if (m.command_late()) ++r.commands_late;
    if (!lockstep && (arrival == 0 || arrival > m.command_deadline_ns())) ++r.round_trips_over_budget;
    if (!lockstep && arrival == 0) ++r.commands_never_arrived;
    if (!lockstep && m.command_received_ns() > m.command_deadline_ns()) ++r.applied_after_budget;
  }
  for (auto& [name, values] : v) r.stages[name] = summarize(std::move(values));
  return r;
}

std::string stamps_csv(const std::map<unsigned long long, aftc_msgs::PlantTruth>& truth) {
  std::string out =
      "seq,command_late,sample_stamp_ns,ctrl_sample_received_ns,ctrl_estimate_received_ns,estimate_inputs_ns,"
      "estimate_stamp_ns,command_stamp_ns,command_received_ns,command_deadline_ns,late_command_received_ns,"
      "step_start_ns,step_end_ns,command_arrivals,first_arrival_ns,last_arrival_ns\n";
  for (const auto& [k, m] : truth) {
    using I = std::int64_t;
    for (I v : std::initializer_list<I>{static_cast<I>(k), static_cast<I>(m.command_late()), m.sample_stamp_ns(),
                        m.ctrl_sample_received_ns(), m.ctrl_estimate_received_ns(), m.estimate_inputs_ns(),
                        m.estimate_stamp_ns(), m.command_stamp_ns(), m.command_received_ns(), m.command_deadline_ns(),
                        m.late_command_received_ns(), m.step_start_ns(), m.step_end_ns(),
                        static_cast<I>(m.command_arrivals()), m.first_arrival_ns(), m.last_arrival_ns()}) {
      out += std::to_string(v);
      out += ',';
    }
    out.back() = '\n';
  }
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
