#include "aftc/sim/run_report.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "aftc/sim/record_columns.hpp"

namespace aftc {

std::string csv_header() {
  std::string header;
  for (const RecordColumn& c : kRecordColumns) {
    if (!header.empty()) header += ',';
    header += c.name;
  }
  return header;
}

namespace {

/// Appends comma-separated fields to a fixed buffer: doubles in the shortest form that reads back
/// to the same value (std::to_chars), integers as they are.
class CsvFields {
 public:
  void add(double v) {
    sep();
    // Whole numbers below 1e5 (zeros, flags held as doubles, round forces) print as std::to_chars
    // prints them, without its general path (fixed wins over exponent form there).
    if (v == 0 && !std::signbit(v)) {
      *at_++ = '0';
    } else if (std::abs(v) < 1e5 && v == static_cast<double>(static_cast<long>(v)) && v != 0) {
      at_ = std::to_chars(at_, end_, static_cast<long>(v)).ptr;
    } else {
      at_ = std::to_chars(at_, end_, v).ptr;
    }
  }
  void add(long long v) {
    sep();
    const auto r = std::to_chars(at_, end_, v);
    at_ = r.ptr;
  }
  void add(bool v) { add(static_cast<long long>(v ? 1 : 0)); }
  template <std::size_t N>
  void add(const std::array<double, N>& v) {
    for (double x : v) add(x);
  }
  std::string text() const { return std::string(buf_, static_cast<std::size_t>(at_ - buf_)); }
  /// The fields and a newline; false on a write error.
  bool write_line(std::FILE* out) {
    *at_++ = '\n';
    const auto n = static_cast<std::size_t>(at_ - buf_);
    return std::fwrite(buf_, 1, n, out) == n;
  }

 private:
  void sep() {
    if (at_ != buf_) *at_++ = ',';
  }
  // 48 fields of at most 24 characters each (shortest double form) plus separators.
  char buf_[2048];
  char* at_ = buf_;
  char* const end_ = buf_ + sizeof buf_;
};

void fill_csv_fields(CsvFields& f, const SimRecord& r) {
  const PlantTruth& s = r.truth;
  f.add(r.t);
  f.add(r.road_f);
  f.add(r.road_r);
  f.add(r.y);
  f.add(s.x);
  for (double v : {s.zs_ddot, s.phi_ddot, s.defl_f, s.defl_r, s.tire_load_f, s.tire_load_r}) f.add(v);
  for (const std::array<double, 2>* pair : {&s.force, &r.u, &r.uN, &r.uC, &r.f_true, &r.f_hat}) f.add(*pair);
  for (bool flag : {r.detected, r.compensation_on, r.estimate_valid}) f.add(flag);
  f.add(r.estimate_age);
  for (bool flag : {r.command_late, r.command_missing}) f.add(flag);
  const auto& iso = r.isolation;
  f.add(static_cast<long long>(iso[0].kind));
  f.add(static_cast<long long>(iso[1].kind));
  for (double v : {iso[0].effectiveness, iso[1].effectiveness, iso[0].stuck_force_n, iso[1].stuck_force_n}) f.add(v);
  f.add(r.reconfigured);
  for (bool flag : r.limited) f.add(flag);
  f.add(r.preview);
  for (double v : {r.preview_weight, r.preview_confidence}) f.add(v);
  f.add(static_cast<long long>(r.preview_state));
  for (double v : {r.road_height_front, r.speed_measured}) f.add(v);
  f.add(r.stamp_ns);  // the last column (a DDS run's wall stamps)
}

}  // namespace

std::string csv_line(const SimRecord& r) {
  CsvFields f;
  fill_csv_fields(f, r);
  return f.text();
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

void write_case_csv(const std::string& path, const std::vector<SimRecord>& records) {
  // Streamed through a 1 MiB stdio buffer into the temporary file, then renamed.
  const std::string tmp = path + ".tmp";
  std::FILE* out = std::fopen(tmp.c_str(), "w");
  if (!out) throw std::runtime_error("cannot write " + tmp);
  std::vector<char> buffer(1 << 20);
  std::setvbuf(out, buffer.data(), _IOFBF, buffer.size());
  const std::string header = csv_header() + "\n";
  bool ok = std::fwrite(header.data(), 1, header.size(), out) == header.size();
  for (std::size_t i = 0; ok && i < records.size(); ++i) {
    CsvFields f;
    fill_csv_fields(f, records[i]);
    ok = f.write_line(out);
  }
  ok = std::fflush(out) == 0 && ok;
  ok = std::fclose(out) == 0 && ok;
  if (!ok) throw std::runtime_error("write failed: " + tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

namespace {
nlohmann::ordered_json fault_json(const FaultEstimationMetrics& m) {
  return {{"rms_true", m.rms_true},
          {"rms_estimate", m.rms_estimate},
          {"rms_error", m.rms_error},
          {"error_percent_of_rms", m.error_percent_of_rms},
          {"max_abs_error", m.max_abs_error}};
}
nlohmann::ordered_json isolation_json(const IsolationSummary& m) {
  nlohmann::ordered_json j = {{"kind", to_string(m.kind)}, {"isolated_at_s", m.isolated_at_s},
                              {"delay_s", m.delay_s}};
  if (m.kind == IsolatedKind::Loss) j["effectiveness"] = m.effectiveness;
  if (m.kind == IsolatedKind::Stuck) j["stuck_force_n"] = m.stuck_force_n;
  j["changes"] = m.changes;
  return j;
}
}  // namespace

nlohmann::ordered_json make_report(const Scenario& s, const DesignResult& d, const std::vector<CaseResult>& cases,
                                   double elapsed_s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  j["description"] = s.description;
  j["time_mode"] = to_string(s.time_mode);
  j["rate_hz"] = s.rate_hz;
  j["record_rate_hz"] = s.record_rate_hz;
  j["duration_s"] = s.duration_s;
  j["seed"] = s.seed;
  j["road"] = {{"type", s.road.type}, {"speed_m_s", s.road.speed_m_s}, {"rear", s.road.rear_delayed ? "delayed" : "identical"}};
  j["plant_integrator"] = to_string(s.plant.integrator);
  j["fault_unit_n"] = d.config.design.fault_gain_n;
  j["design"] = {{"gamma_opt", d.gamma_opt}, {"gamma", d.gamma}, {"hinf_norm_verified", d.hinf_norm_verified},
                 {"passive_norm", d.passive_norm}, {"beta", d.beta},
                 {"observer_norm_verified", d.observer_norm_verified},
                 {"observer_method", to_string(d.observer_method)}};
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const CaseResult& c : cases) {
    nlohmann::ordered_json e;
    e["name"] = c.sim_case.name;
    e["controller"] = to_string(c.sim_case.controller);
    e["fault"] = c.sim_case.fault;
    e["compensation"] = to_string(c.sim_case.compensation);
    e["status"] = c.status != 0 ? "failed (" + std::to_string(c.status) + ")" : c.interrupted ? "interrupted" : "ok";
    e["samples"] = c.samples();
    nlohmann::ordered_json rms, peak;
    for (const auto& name : kIndicatorNames) {
      rms[name] = c.metrics.rms.at(name);
      peak[name] = c.metrics.peak.at(name);
    }
    e["rms"] = rms;
    e["peak"] = peak;
    e["comfort"] = {{"zs_ddot_wk_rms", c.metrics.comfort.wk_rms}, {"zs_ddot_vdv", c.metrics.comfort.vdv}};
    e["fault_estimation"] = {{"front", fault_json(c.metrics.fault_front)}, {"rear", fault_json(c.metrics.fault_rear)}};
    e["detection_delay_s"] = c.metrics.detection_delay_s;
    e["compensation_on_fraction"] = c.metrics.compensation_on_fraction;
    e["reconfigure"] = c.sim_case.reconfigure && s.isolation.enabled;
    e["isolation"] = {{"front", isolation_json(c.metrics.isolation[0])}, {"rear", isolation_json(c.metrics.isolation[1])}};
    e["limited_samples"] = {{"front", c.metrics.limited_samples[0]}, {"rear", c.metrics.limited_samples[1]}};
    e["integrator_steps"] = c.integrator_steps;
    e["csv"] = c.sim_case.name + ".csv";
    arr.push_back(e);
  }
  j["cases"] = arr;
  if (!s.paper_reference.empty()) {
    nlohmann::ordered_json ref;
    for (const auto& [k, v] : s.paper_reference) ref[k] = v;
    j["paper_reference"] = ref;
  }
  j["elapsed_s"] = elapsed_s;
  return j;
}

void print_tables(std::ostream& out, const Scenario& s, const std::vector<CaseResult>& cases) {
  out << "Scenario " << s.name << " (" << to_string(s.time_mode) << ", " << s.rate_hz << " Hz, " << s.duration_s
      << " s, road " << s.road.type << ")\n\nRMS values\n";
  out << std::left << std::setw(14) << "case";
  for (const auto& n : kIndicatorNames) out << std::right << std::setw(12) << n;
  out << std::setw(11) << "Wk zs''" << std::setw(10) << "VDV" << "\n";
  for (const CaseResult& c : cases) {
    out << std::left << std::setw(14) << c.sim_case.name << std::right;
    for (const auto& n : kIndicatorNames) out << std::setw(12) << std::setprecision(5) << c.metrics.rms.at(n);
    out << std::setw(11) << std::setprecision(4) << c.metrics.comfort.wk_rms << std::setw(10) << c.metrics.comfort.vdv;
    if (c.status != 0) out << "  (FAILED " << c.status << ")";
    if (c.interrupted) out << "  (INTERRUPTED after " << c.samples() << " samples)";
    out << "\n";
  }
  out << "\nFault estimation [fault units of " << "M]  rms true / rms estimate / error % / max |error| / detection delay\n";
  for (const CaseResult& c : cases) {
    if (!c.sim_case.fault) continue;
    const auto& f = c.metrics.fault_front;
    const auto& r = c.metrics.fault_rear;
    out << std::left << std::setw(14) << c.sim_case.name << std::right << std::setprecision(5) << " front "
        << f.rms_true << " / " << f.rms_estimate << " / " << std::setprecision(3) << f.error_percent_of_rms
        << "% / " << f.max_abs_error << "   rear " << std::setprecision(5) << r.rms_true << " / " << r.rms_estimate
        << " / " << std::setprecision(3) << r.error_percent_of_rms << "% / " << r.max_abs_error << "   delay "
        << c.metrics.detection_delay_s << " s\n";
  }
  if (s.paper_reference.empty()) return;
  // Paper Table 2 layout: indicators as rows, cases as columns, ours | paper | difference.
  static const std::vector<std::pair<std::string, std::string>> rows = {
      {"zs_ddot", "zs'' [m/s2]"}, {"phi_ddot", "phi'' [rad/s2]"}, {"defl_f", "defl_f [m]"},
      {"defl_r", "defl_r [m]"},   {"tire_load_f", "Ftf [N]"},     {"tire_load_r", "Ftr [N]"}};
  static const std::vector<std::pair<std::string, std::string>> columns = {
      {"I_nofault", "I/II without fault"}, {"I_fault", "I with fault"}, {"II_fault", "II with fault"}};
  out << "\nComparison with the paper (Table 2 layout): ours | paper | relative difference\n";
  out << std::left << std::setw(16) << "index";
  for (const auto& [key, title] : columns) out << std::setw(36) << title;
  out << "\n";
  for (const auto& [ind, label] : rows) {
    out << std::left << std::setw(16) << label;
    for (const auto& [key, title] : columns) {
      const CaseResult* found = nullptr;
      for (const auto& c : cases) if (c.sim_case.name == key) found = &c;
      const auto ref = s.paper_reference.find(key + "." + ind);
      std::ostringstream cell;
      cell << std::setprecision(4);
      if (found) cell << found->metrics.rms.at(ind); else cell << "-";
      if (ref != s.paper_reference.end()) {
        cell << " | " << ref->second;
        if (found) cell << " | " << std::showpos << std::setprecision(3)
                        << 100.0 * (found->metrics.rms.at(ind) - ref->second) / ref->second << "%" << std::noshowpos;
      }
      out << std::setw(36) << cell.str();
    }
    out << "\n";
  }
  const auto t = s.paper_reference.find("fault_rms_true");
  const auto e = s.paper_reference.find("fault_rms_estimate");
  for (const auto& c : cases) {
    if (c.sim_case.name != "II_fault" || t == s.paper_reference.end()) continue;
    out << "fault RMS true / estimate: ours " << c.metrics.fault_front.rms_true << " / "
        << c.metrics.fault_front.rms_estimate << "   paper " << t->second << " / "
        << (e != s.paper_reference.end() ? e->second : 0.0) << "\n";
  }
}

}  // namespace aftc
