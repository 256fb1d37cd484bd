#include "aftc/sim/batch_summary.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace aftc {

double student_t_975(std::size_t dof) {
  static const double table[] = {12.7062, 4.30265, 3.18245, 2.77645, 2.57058, 2.44691, 2.36462, 2.30600,
                                 2.26216, 2.22814, 2.20099, 2.17881, 2.16037, 2.14479, 2.13145, 2.11991,
                                 2.10982, 2.10092, 2.09302, 2.08596, 2.07961, 2.07387, 2.06866, 2.06390,
                                 2.05954, 2.05553, 2.05183, 2.04841, 2.04523, 2.04227};
  if (dof == 0) return std::nan("");
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959963984540054, v = static_cast<double>(dof);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v);
}

Accumulator Accumulator::of(double x) {
  Accumulator a;
  a.n = 1;
  a.sum = a.min = a.max = x;
  return a;
}

void Accumulator::combine(const Accumulator& b) {
  if (b.n == 0) return;
  if (n == 0) {
    *this = b;
    return;
  }
  const double na = static_cast<double>(n), nb = static_cast<double>(b.n);
  const double d = b.sum / nb - sum / na;
  m2 += b.m2 + d * d * (na * nb / (na + nb));
  sum += b.sum;
  n += b.n;
  min = std::min(min, b.min);
  max = std::max(max, b.max);
}

Statistics Accumulator::statistics() const {
  Statistics s;
  s.n = n;
  if (n == 0) return s;
  s.mean = sum / static_cast<double>(n);
  s.sd = n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0;
  s.min = min;
  s.max = max;
  const double half = n > 1 ? student_t_975(n - 1) * s.sd / std::sqrt(static_cast<double>(n)) : 0.0;
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  return s;
}

Statistics statistics(const std::vector<double>& v) {
  Accumulator a;
  for (double x : v) a.combine(Accumulator::of(x));
  return a.statistics();
}

std::map<std::string, double> case_metrics(const nlohmann::ordered_json& c) {
  std::map<std::string, double> m;
  if (c.value("status", "") != "ok") return m;
  for (const char* section : {"rms", "peak", "comfort"}) {
    for (const auto& [k, v] : c.at(section).items()) m[std::string(section) + "." + k] = v.get<double>();
  }
  for (const char* side : {"front", "rear"}) {
    for (const auto& [k, v] : c.at("fault_estimation").at(side).items()) {
      m["fault_estimation." + std::string(side) + "." + k] = v.get<double>();
    }
  }
  m["compensation_on_fraction"] = c.at("compensation_on_fraction").get<double>();
  const double delay = c.at("detection_delay_s").get<double>();
  if (delay >= 0) m["detection_delay_s"] = delay;
  return m;
}

RunMetrics run_metrics(const nlohmann::ordered_json& report) {
  RunMetrics run;
  for (const auto& c : report.at("cases")) run.emplace_back(c.at("name").get<std::string>(), case_metrics(c));
  return run;
}

void BatchSummary::add_run(const std::string& group, const nlohmann::ordered_json& report) {
  add(group, run_metrics(report));
}

void BatchSummary::add(const std::string& group, const RunMetrics& run) {
  if (!groups_.count(group)) order_.push_back(group);
  Group& g = groups_[group];
  ++g.runs;
  for (const auto& [name, metrics] : run) {
    if (std::find(g.case_order.begin(), g.case_order.end(), name) == g.case_order.end()) g.case_order.push_back(name);
    if (metrics.empty()) ++g.failed_cases;
    for (const auto& [k, v] : metrics) g.values[name][k].combine(Accumulator::of(v));
  }
}

nlohmann::ordered_json BatchSummary::to_json() const {
  nlohmann::ordered_json groups = nlohmann::ordered_json::array();
  for (const std::string& name : order_) {
    const Group& g = groups_.at(name);
    nlohmann::ordered_json cases;
    for (const std::string& c : g.case_order) {
      nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
      if (g.values.count(c)) {
        for (const auto& [k, v] : g.values.at(c)) {
          const Statistics s = v.statistics();
          metrics[k] = {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max},
                        {"ci95", {s.ci_low, s.ci_high}}};
        }
      }
      cases[c] = metrics;
    }
    groups.push_back({{"name", name}, {"runs", g.runs}, {"failed_cases", g.failed_cases}, {"cases", cases}});
  }
  return {{"groups", groups}};
}

void BatchSummary::print_table(std::ostream& out) const {
  static const char* shown[] = {"rms.zs_ddot", "rms.phi_ddot", "rms.defl_f", "rms.defl_r", "rms.tire_load_f",
                                "rms.tire_load_r", "rms.u_f", "rms.u_r", "comfort.zs_ddot_wk_rms"};
  for (const std::string& name : order_) {
    const Group& g = groups_.at(name);
    int width = 6;  // the case column: the longest case name and two spaces
    for (const std::string& c : g.case_order) width = std::max(width, static_cast<int>(c.size()) + 2);
    out << "Group " << name << ": " << g.runs << " run(s)";
    if (g.failed_cases > 0) out << ", " << g.failed_cases << " case(s) failed (left out)";
    out << "\n" << std::left << std::setw(width) << "case" << std::setw(24) << "metric" << std::right << std::setw(6)
        << "n" << std::setw(13) << "mean" << std::setw(12) << "sd" << std::setw(27) << "95 % CI of the mean"
        << std::setw(13) << "min" << std::setw(13) << "max" << "\n";
    for (const std::string& c : g.case_order) {
      if (!g.values.count(c)) continue;
      for (const char* k : shown) {
        const auto it = g.values.at(c).find(k);
        if (it == g.values.at(c).end()) continue;
        const Statistics s = it->second.statistics();
        std::ostringstream ci;
        ci << std::setprecision(5) << "[" << s.ci_low << ", " << s.ci_high << "]";
        out << std::left << std::setw(width) << c << std::setw(24) << k << std::right << std::setw(6) << s.n
            << std::setprecision(5) << std::setw(13) << s.mean << std::setw(12) << s.sd << std::setw(27) << ci.str()
            << std::setw(13) << s.min << std::setw(13) << s.max << "\n";
      }
    }
    out << "\n";
  }
}

}  // namespace aftc
