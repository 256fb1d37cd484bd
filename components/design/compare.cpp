// aftc-design --compare: passive, the paper's Controller I and the ISO comfort designs side by side.
#include "compare.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aftc/study/comfort_compare.hpp"
#include "aftc/sim/run_report.hpp"

namespace {

using nlohmann::ordered_json;

ordered_json pair_json(const double v[2]) { return ordered_json::array({v[0], v[1]}); }

ordered_json row_json(const aftc::CompareRow& r) {
  ordered_json j = {{"design", r.design},
                    {"case", r.road_case},
                    {"wk_rms", r.wk_rms},
                    {"vdv", r.vdv},
                    {"zs_ddot_rms", r.zs_ddot_rms},
                    {"phi_ddot_rms", r.phi_ddot_rms},
                    {"defl_rms", pair_json(r.defl_rms)},
                    {"defl_peak", pair_json(r.defl_peak)},
                    {"defl_peak_vs_rattle", r.defl_peak_vs_rattle},
                    {"tyre_load_rel_rms", pair_json(r.tyre_load_rel_rms)},
                    {"force_rms", pair_json(r.force_rms)}};
  if (r.exact_wk_rms >= 0) {
    j["exact"] = {{"wk_rms", r.exact_wk_rms},
                  {"zs_ddot_rms", r.exact_zs_ddot_rms},
                  {"defl_rms", pair_json(r.exact_defl_rms)},
                  {"tyre_load_rel_rms", pair_json(r.exact_tyre_load_rel_rms)}};
  }
  return j;
}

double worst_ratio(const double a[2], const double b[2]) { return std::max(a[0] / b[0], a[1] / b[1]); }

void print_table(const std::vector<aftc::CompareRow>& rows, double rattle_space_m) {
  std::printf("%-16s %-10s %7s %7s %7s %7s %15s %15s %6s %13s %11s\n", "case", "design", "Wk rms", "VDV", "zs''",
              "phi''", "defl rms f/r mm", "defl pk f/r mm", "pk/rs", "tyre/static", "force N");
  std::string last;
  for (const auto& r : rows) {
    if (r.road_case != last && !last.empty()) std::printf("\n");
    last = r.road_case;
    std::printf("%-16s %-10s %7.4f %7.3f %7.4f %7.4f %7.2f/%-7.2f %7.1f/%-7.1f %6.2f %6.4f/%-6.4f %5.0f/%-5.0f\n",
                r.road_case.c_str(), r.design.c_str(), r.wk_rms, r.vdv, r.zs_ddot_rms, r.phi_ddot_rms,
                1e3 * r.defl_rms[0], 1e3 * r.defl_rms[1], 1e3 * r.defl_peak[0], 1e3 * r.defl_peak[1],
                r.defl_peak_vs_rattle, r.tyre_load_rel_rms[0], r.tyre_load_rel_rms[1], r.force_rms[0],
                r.force_rms[1]);
  }
  std::printf("(pk/rs: largest deflection peak / rattle space %.0f mm; tyre: dynamic load RMS / static load)\n",
              1e3 * rattle_space_m);
}

/// The designs compared: name, method and figures (passive has none).
ordered_json designs_json(const std::vector<aftc::CompareDesign>& designs) {
  ordered_json dj = ordered_json::array();
  for (const aftc::CompareDesign& d : designs) {
    ordered_json e = {{"name", d.name}};
    if (d.design) {
      const aftc::SampledFigures sf = aftc::sampled_figures(*d.design, 1000.0);
      e["method"] = aftc::to_string(d.design->config.design.controller.method);
      e["controller_order"] = d.design->K.Ac.rows();
      e["gamma"] = d.design->gamma;
      e["hinf_norm_verified"] = d.design->hinf_norm_verified;
      e["h2_cost"] = d.design->h2_cost;
      e["passive_h2_cost"] = d.design->passive_h2_cost;
      e["sampled_1khz_spectral_radius"] = sf.controller_loop_spectral_radius;
    }
    dj.push_back(e);
  }
  return dj;
}

/// Covariance against simulation (every random case has both); `worst`: the largest relative
/// difference of the Wk and zs'' RMS.
ordered_json agreement_json(const std::vector<aftc::CompareRow>& rows, double& worst) {
  ordered_json agree = ordered_json::array();
  worst = 0;
  for (const auto& r : rows) {
    if (r.exact_wk_rms < 0) continue;
    const double dw = r.wk_rms / r.exact_wk_rms - 1, dz = r.zs_ddot_rms / r.exact_zs_ddot_rms - 1;
    const double dd = worst_ratio(r.defl_rms, r.exact_defl_rms) - 1;
    const double dt = worst_ratio(r.tyre_load_rel_rms, r.exact_tyre_load_rel_rms) - 1;
    worst = std::max({worst, std::abs(dw), std::abs(dz)});
    agree.push_back({{"design", r.design}, {"case", r.road_case}, {"wk_rms_rel_diff", dw},
                     {"zs_ddot_rms_rel_diff", dz}, {"defl_rms_worst_ratio_minus_1", dd},
                     {"tyre_load_rms_worst_ratio_minus_1", dt}});
  }
  return agree;
}

/// The default comfort design (iso_h2, the third of each case's rows) against passive, per
/// case, with its criterion; `all_met`: every criterion met.
ordered_json criteria_json(const std::vector<aftc::CompareRow>& rows, std::size_t designs, bool& all_met) {
  ordered_json acc = ordered_json::array();
  all_met = true;
  for (std::size_t i = 0; i < rows.size(); i += designs) {
    const aftc::CompareRow& pas = rows[i];
    const aftc::CompareRow& new_design = rows[i + 2];
    const bool bump = pas.road_case == "paper_bump";
    const double wk = new_design.wk_rms / pas.wk_rms - 1;
    const double defl = worst_ratio(new_design.defl_rms, pas.defl_rms) - 1;
    const double tyre = worst_ratio(new_design.tyre_load_rel_rms, pas.tyre_load_rel_rms) - 1;
    const bool met = bump ? wk <= -0.20 : (wk <= -0.10 && defl <= 0.0 && tyre <= 0.10);
    all_met = all_met && met;
    acc.push_back({{"case", pas.road_case}, {"wk_change", wk}, {"defl_change_worst", defl},
                   {"tyre_load_change_worst", tyre}, {"criterion", bump ? "Wk -20%" : "Wk -10%, defl <= 0, tyre <= +10%"},
                   {"met", met}});
  }
  return acc;
}

ordered_json robustness_json(const std::vector<aftc::CompareDesign>& designs, const aftc::VehicleParams& vehicle) {
  ordered_json rob = ordered_json::array();
  for (double kmh : {20.0, 72.0}) {
    for (const aftc::CompareDesign& d : designs) {
      for (const aftc::RobustnessRow& r : aftc::robustness(d, vehicle, kmh / 3.6)) {
        rob.push_back({{"design", r.design}, {"speed_kmh", kmh}, {"condition", r.condition}, {"stable", r.stable},
                       {"spectral_abscissa", r.spectral_abscissa},
                       {"sampled_1khz_spectral_radius", r.sampled_spectral_radius}, {"wk_rms", r.wk_rms},
                       {"passive_wk_rms", r.passive_wk_rms}, {"wk_change", r.wk_change},
                       {"tyre_load_change_worst", r.tyre_change}, {"defl_change_worst", r.defl_change}});
      }
    }
  }
  return rob;
}

/// |zs''/zr| of every design from 0.1 to 50 Hz, as CSV.
std::string frequency_response_csv(const std::vector<aftc::CompareDesign>& designs, const aftc::VehicleParams& vehicle) {
  std::vector<double> freq;
  for (int i = 0; i <= 300; ++i) freq.push_back(0.1 * std::pow(10.0, 2.7 * i / 300.0));  // 0.1 .. 50 Hz
  const auto gains = aftc::body_acceleration_response(designs, vehicle, freq);
  std::ostringstream csv;
  csv << "frequency_hz";
  for (const auto& d : designs) csv << "," << d.name;
  csv << "\n";
  csv.precision(10);
  for (std::size_t i = 0; i < freq.size(); ++i) {
    csv << freq[i];
    for (const auto& g : gains) csv << "," << g[i];
    csv << "\n";
  }
  return csv.str();
}

/// The readable summary on stdout (the table, agreement, criteria, robustness, files).
void print_summary(const CompareOptions& opt, const std::vector<aftc::CompareRow>& rows, double rattle,
                   const ordered_json& j) {
  std::printf("aftc-design --compare: class C random roads (%.0f s, seed %llu) and the paper's bump\n\n",
              opt.duration_s, static_cast<unsigned long long>(opt.seed));
  print_table(rows, rattle);
  std::printf("\nsimulation vs exact covariance (random roads): worst |difference| of Wk/zs'' RMS %.2f%%\n",
              100 * j["simulation_vs_covariance_worst_acceleration_rel_diff"].get<double>());
  std::printf("\niso_h2 (default comfort design) against passive, simulated:\n");
  for (const auto& a : j["iso_h2_vs_passive"]) {
    std::printf("  %-16s Wk %+6.1f%%  defl %+6.1f%%  tyre %+6.1f%%  [%s: %s]\n", a["case"].get<std::string>().c_str(),
                100 * a["wk_change"].get<double>(), 100 * a["defl_change_worst"].get<double>(),
                100 * a["tyre_load_change_worst"].get<double>(), a["criterion"].get<std::string>().c_str(),
                a["met"].get<bool>() ? "met" : "NOT met");
  }
  std::printf("\nrobustness (exact covariance, class C, no delay): Wk change against passive under the same condition\n");
  for (const auto& r : j["robustness"]) {
    if (r["design"] == "passive") continue;
    std::printf("  %-10s %3.0f km/h %-22s stable %-3s rho(1 kHz) %.6f  Wk %+6.1f%%  tyre %+6.1f%%  defl %+6.1f%%\n",
                r["design"].get<std::string>().c_str(), r["speed_kmh"].get<double>(),
                r["condition"].get<std::string>().c_str(), r["stable"].get<bool>() ? "yes" : "NO",
                r["sampled_1khz_spectral_radius"].get<double>(), 100 * r["wk_change"].get<double>(),
                100 * r["tyre_load_change_worst"].get<double>(), 100 * r["defl_change_worst"].get<double>());
  }
  std::printf("\nWritten: %s/compare.json, %s/frequency_response.csv (plot: docs/plot_compare.py %s)\n",
              opt.out_dir.c_str(), opt.out_dir.c_str(), opt.out_dir.c_str());
}

/// Every design on every road case; false if interrupted (opt.stop), which is said on stderr.
bool simulate_all(const std::vector<aftc::CompareDesign>& designs, const aftc::DesignResult& paper, double rattle,
                  const CompareOptions& opt, std::vector<aftc::CompareRow>& rows) {
  const std::vector<aftc::CompareCase> cases = aftc::standard_compare_cases(opt.duration_s, opt.seed);
  std::fprintf(stderr, "aftc-design: simulating %zu designs on %zu road cases\n", designs.size(), cases.size());
  for (const aftc::CompareCase& c : cases) {
    for (const aftc::CompareDesign& d : designs) {
      rows.push_back(aftc::evaluate_design(d, c, paper, rattle, opt.stop));
      if (rows.back().interrupted || (opt.stop && opt.stop->load())) {
        std::fprintf(stderr, "aftc-design: interrupted during %s on %s; nothing written\n", d.name.c_str(),
                     c.name.c_str());
        return false;
      }
    }
  }
  return true;
}

}  // namespace

int run_compare(const aftc::VehicleConfig& base, const CompareOptions& opt) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec || !fs::is_directory(opt.out_dir)) {
    std::fprintf(stderr, "aftc-design: error: cannot create the --out directory '%s'\n", opt.out_dir.c_str());
    return 2;
  }
  auto with_method = [&](aftc::ControllerMethod m) {
    aftc::VehicleConfig c = base;
    c.design.controller.method = m;
    return aftc::design(c);
  };
  const aftc::DesignResult paper = with_method(aftc::ControllerMethod::PaperHinf);
  const aftc::DesignResult h2 = with_method(aftc::ControllerMethod::IsoH2);
  const aftc::DesignResult hinf = with_method(aftc::ControllerMethod::IsoHinf);
  const std::vector<aftc::CompareDesign> designs = {
      {"passive", nullptr}, {"paper_hinf", &paper}, {"iso_h2", &h2}, {"iso_hinf", &hinf}};
  const double rattle = base.design.controller.iso.rattle_space_m;
  std::vector<aftc::CompareRow> rows;
  if (!simulate_all(designs, paper, rattle, opt, rows)) return 130;

  ordered_json j;
  j["random_duration_s"] = opt.duration_s;
  j["seed"] = opt.seed;
  j["rattle_space_m"] = rattle;
  j["default_comfort_design"] = "iso_h2";
  j["designs"] = designs_json(designs);
  ordered_json rj = ordered_json::array();
  for (const auto& r : rows) rj.push_back(row_json(r));
  j["rows"] = rj;
  double worst = 0;
  j["simulation_vs_covariance"] = agreement_json(rows, worst);
  j["simulation_vs_covariance_worst_acceleration_rel_diff"] = worst;
  bool all_met = true;
  j["iso_h2_vs_passive"] = criteria_json(rows, designs.size(), all_met);
  j["iso_h2_vs_passive_all_met"] = all_met;
  j["robustness"] = robustness_json(designs, base.vehicle);

  aftc::write_file_atomically(opt.out_dir + "/frequency_response.csv", frequency_response_csv(designs, base.vehicle));
  aftc::write_file_atomically(opt.out_dir + "/compare.json", j.dump(2) + "\n");
  if (opt.json) {
    std::cout << j.dump(2) << std::endl;
    return 0;
  }
  print_summary(opt, rows, rattle, j);
  return 0;
}
