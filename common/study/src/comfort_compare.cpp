#include "aftc/study/comfort_compare.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aftc/model/sampled_gains.hpp"
#include "aftc/sim/simulation.hpp"

namespace aftc {

std::vector<CompareCase> standard_compare_cases(double random_duration_s, std::uint64_t seed) {
  if (!(random_duration_s >= 10.0) || !std::isfinite(random_duration_s)) {
    throw std::invalid_argument("standard_compare_cases: random-road duration must be >= 10 s");
  }
  std::vector<CompareCase> cases;
  for (double kmh : {20.0, 72.0}) {
    for (bool delayed : {false, true}) {
      CompareCase c;
      c.name = "C_" + std::to_string(static_cast<int>(kmh)) + "kmh" + (delayed ? "_delayed" : "");
      c.road.type = "random";
      c.road.iso_class = "C";
      c.road.speed_m_s = kmh / 3.6;
      c.road.seed = seed;
      c.road.rear_delayed = delayed;
      c.duration_s = random_duration_s;
      cases.push_back(c);
    }
  }
  CompareCase bump;
  bump.name = "paper_bump";
  bump.road.type = "bump";
  bump.road.speed_m_s = 45.0 / 3.6;
  bump.duration_s = 10.0;
  cases.push_back(bump);
  return cases;
}

CompareRow evaluate_design(const CompareDesign& d, const CompareCase& c, const DesignResult& carrier,
                           double rattle_space_m, const std::atomic<bool>* stop) {
  const DesignResult& design = d.design ? *d.design : carrier;
  Scenario s;
  s.name = "compare";
  s.vehicle = design.config;
  s.duration_s = c.duration_s;
  s.road = c.road;
  s.road.wheelbase_m = design.config.vehicle.a + design.config.vehicle.b;
  take_vehicle_actuator(design.config.actuator, s.plant);
  SimCase sc;
  sc.name = d.name;
  sc.controller = d.design ? ControllerType::I : ControllerType::Passive;
  sc.compensation = CompensationMode::Off;
  s.cases = {sc};
  const CaseResult r = run_case(s, design, sc, stop);
  CompareRow row;
  row.design = d.name;
  row.road_case = c.name;
  if (r.interrupted) {
    row.interrupted = true;
    return row;
  }
  if (r.status != 0) {
    throw std::runtime_error("compare: simulation of " + d.name + " on " + c.name + " failed (status " +
                             std::to_string(r.status) + ")");
  }
  const auto loads = static_wheel_loads(design.config.vehicle);
  const CaseMetrics& m = r.metrics;
  row.wk_rms = m.comfort.wk_rms;
  row.vdv = m.comfort.vdv;
  row.zs_ddot_rms = m.rms.at("zs_ddot");
  row.phi_ddot_rms = m.rms.at("phi_ddot");
  const char* defl[2] = {"defl_f", "defl_r"};
  const char* tyre[2] = {"tire_load_f", "tire_load_r"};
  const char* force[2] = {"u_f", "u_r"};
  for (int k = 0; k < 2; ++k) {
    row.defl_rms[k] = m.rms.at(defl[k]);
    row.defl_peak[k] = m.peak.at(defl[k]);
    row.tyre_load_rel_rms[k] = m.rms.at(tyre[k]) / loads[k];
    row.force_rms[k] = m.rms.at(force[k]);
  }
  row.defl_peak_vs_rattle = std::max(row.defl_peak[0], row.defl_peak[1]) / rattle_space_m;
  if (c.road.type == "random") {
    const StationaryFigures f =
        stationary_figures(build_halfcar_model(design.config.vehicle), d.design ? &d.design->K : nullptr,
                           random_road_spectrum(s.road), s.plant.actuator_lag ? s.plant.actuator_time_constant_s : 0.0);
    row.exact_wk_rms = f.wk_rms;
    row.exact_zs_ddot_rms = f.zs_ddot_rms;
    for (int k = 0; k < 2; ++k) {
      row.exact_defl_rms[k] = f.defl_rms[k];
      row.exact_tyre_load_rel_rms[k] = f.tyre_load_rms[k] / loads[k];
    }
  }
  return row;
}

namespace {

/// Spectral radius of the plant (ZOH at 1 kHz, optional first-order actuator lag) with the
/// discretized controller; 0 for the passive car's plant alone.
double sampled_radius(const HalfCarModel& m, const Controller* K, double tau) {
  const double rate_hz = 1000.0, T = 1.0 / rate_hz;
  HalfCarModel behind_lag = m;
  behind_lag.actuator_time_constant_s = tau;
  const StateSpace plant = vehicle_with_actuator(behind_lag);  // states [x, F], input u_cmd, output y
  const DiscreteStateSpace p = discretize_zoh(plant, T);
  if (!K) return eigenvalues(p.Ad).cwiseAbs().maxCoeff();
  const DiscreteStateSpace k = sampled_controller(*K, rate_hz);
  const Eigen::Index n = p.Ad.rows(), nk = k.Ad.rows();
  Matrix loop(n + nk, n + nk);
  loop << p.Ad + p.Bd * k.D * plant.C, p.Bd * k.C, k.Bd * plant.C, k.Ad;
  return eigenvalues(loop).cwiseAbs().maxCoeff();
}

}  // namespace

std::vector<RobustnessRow> robustness(const CompareDesign& d, const VehicleParams& vehicle, double speed_m_s) {
  RoadConfig road;
  road.type = "random";
  road.iso_class = "C";
  road.speed_m_s = speed_m_s;
  struct Condition {
    const char* name;
    double ms_factor, tau;
  };
  std::vector<RobustnessRow> rows;
  const double tau = d.design ? d.design->config.actuator.time_constant_s : 0.0;  // the design's actuator
  for (const Condition& cond : {Condition{"nominal", 1.0, tau}, Condition{"actuator_lag_10ms", 1.0, tau + 0.01},
                                Condition{"body_mass_plus_20pct", 1.2, tau}}) {
    VehicleParams p = vehicle;
    p.ms *= cond.ms_factor;
    const HalfCarModel m = build_halfcar_model(p);
    const Controller* K = d.design ? &d.design->K : nullptr;
    const StationaryFigures passive = stationary_figures(m, nullptr, random_road_spectrum(road));
    const StationaryFigures f = stationary_figures(m, K, random_road_spectrum(road), cond.tau);
    RobustnessRow r;
    r.design = d.name;
    r.condition = cond.name;
    r.stable = f.stable;
    r.spectral_abscissa = f.spectral_abscissa;
    r.sampled_spectral_radius = sampled_radius(m, K, cond.tau);
    r.passive_wk_rms = passive.wk_rms;
    if (f.stable) {
      r.wk_rms = f.wk_rms;
      r.wk_change = f.wk_rms / passive.wk_rms - 1;
      r.tyre_change = std::max(f.tyre_load_rms[0] / passive.tyre_load_rms[0], f.tyre_load_rms[1] / passive.tyre_load_rms[1]) - 1;
      r.defl_change = std::max(f.defl_rms[0] / passive.defl_rms[0], f.defl_rms[1] / passive.defl_rms[1]) - 1;
    }
    rows.push_back(r);
  }
  return rows;
}

std::vector<std::vector<double>> body_acceleration_response(const std::vector<CompareDesign>& designs,
                                                            const VehicleParams& vehicle,
                                                            const std::vector<double>& frequencies_hz) {
  const HalfCarModel m = build_halfcar_model(vehicle);
  std::vector<std::vector<double>> out;
  for (const CompareDesign& d : designs) {
    std::vector<double> g;
    g.reserve(frequencies_hz.size());
    HalfCarModel behind_lag = m;  // the actuator the design assumes
    behind_lag.actuator_time_constant_s = d.design ? d.design->config.actuator.time_constant_s : 0.0;
    for (double f : frequencies_hz) g.push_back(body_acceleration_gain(behind_lag, d.design ? &d.design->K : nullptr, f));
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace aftc
