// aftc-design: synthesizes Controller I (the paper's weighted H-infinity problem by SLICOT SB10FD
// + verified gamma bisection, or the ISO comfort design by H2/SB10HD or H-infinity, chosen by
// design.controller.method) and the fault observer (Theorem 1: Riccati H-infinity filter or DSDP
// LMI) for a vehicle, verifies both, prints a design report and writes a gains file.
//
//   aftc-design [--config vehicle.yaml] [--rate HZ] [--out gains.yaml|gains.json] [--json]
//   aftc-design --compare --out DIR [--config vehicle.yaml] [--duration S] [--seed N] [--json]
//
// --compare designs passive, the paper's Controller I and the ISO designs (iso_h2, iso_hinf) for
// the vehicle of --config, and writes DIR/compare.json (table, exact covariance figures,
// robustness) and DIR/frequency_response.csv (|zs''/zr|); docs/plot_compare.py plots it.
//
// Exit codes: 0 design verified, 2 bad usage or input file, 1 design failed verification,
// 130 --compare interrupted by SIGINT/SIGTERM (the running simulation stops at its next step;
// nothing is written).
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "aftc/config/config_error.hpp"
#include "aftc/design/design.hpp"
#include "aftc/design/gains_file.hpp"
#include "compare.hpp"

namespace {

std::atomic<bool> g_stop{false};  // lock-free: safe to set from the handler
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

nlohmann::ordered_json report_json(const aftc::DesignResult& d, const aftc::SampledFigures& s, double elapsed_s) {
  auto poles = [](const aftc::PoleSummary& p) {
    return nlohmann::ordered_json{{"max_real", p.max_real}, {"min_real", p.min_real},
                          {"max_modulus", p.max_modulus}, {"min_modulus", p.min_modulus}};
  };
  return {{"method", aftc::to_string(d.config.design.controller.method)},
          {"h2_cost", d.h2_cost},
          {"h2_cost_optimal", d.h2_cost_optimal},
          {"h2_cost_road", d.h2_cost_road},
          {"passive_h2_cost", d.passive_h2_cost},
          {"gamma_opt", d.gamma_opt},
          {"gamma", d.gamma},
          {"gamma_backoff", d.config.design.controller.gamma_backoff},
          {"hinf_norm_verified", d.hinf_norm_verified},
          {"hinf_norm_sweep", d.hinf_norm_sweep},
          {"hinf_peak_frequency_rad_s", d.hinf_peak_frequency_rad_s},
          {"passive_norm", d.passive_norm},
          {"beta", d.beta},
          {"observer_method", aftc::to_string(d.observer_method)},
          {"observer_norm_verified", d.observer_norm_verified},
          {"observer_norm_sweep", d.observer_norm_sweep},
          {"observer_gain_max_abs", d.L.cwiseAbs().maxCoeff()},
          {"controller_order", d.K.Ac.rows()},
          {"controller_dc_max_abs", d.K.Dc.cwiseAbs().maxCoeff()},
          {"closed_loop_stable", d.closed_loop_stable},
          {"controller_loop_poles", poles(d.controller_loop_poles)},
          {"observer_poles", poles(d.observer_poles)},
          {"sample_rate_hz", s.rate_hz},
          {"sampled_controller_loop_spectral_radius", s.controller_loop_spectral_radius},
          {"sampled_observer_spectral_radius", s.observer_spectral_radius},
          {"sb10fd_calls", d.sb10fd_calls},
          {"elapsed_s", elapsed_s}};
}

void print_hinf_report(const aftc::DesignResult& d) {
  const aftc::ControllerDesignConfig& kc = d.config.design.controller;
  if (kc.method == aftc::ControllerMethod::PaperHinf) {
    std::printf("Controller I (weighted H-infinity, SB10FD + verified bisection, eps_reg = %g)\n", kc.eps_reg);
  } else {
    std::printf("Controller I (ISO-weighted H-infinity, SB10FD + verified bisection)\n");
  }
  std::printf("  gamma_opt                 %.6f   (%d SB10FD calls)\n", d.gamma_opt, d.sb10fd_calls);
  std::printf("  gamma used                %.6f   (%.3f x gamma_opt)\n", d.gamma, kc.gamma_backoff);
  std::printf("  verified ||Tzw||  AB13DD  %.6f   at %.3f rad/s\n", d.hinf_norm_verified,
              d.hinf_peak_frequency_rad_s);
  std::printf("                    sweep   %.6f\n", d.hinf_norm_sweep);
  std::printf("  passive (K = 0) norm      %.6f   (gamma_opt / passive = %.5f)\n", d.passive_norm,
              d.gamma_opt / d.passive_norm);
}

void print_h2_report(const aftc::DesignResult& d) {
  const aftc::IsoDesignConfig& iso = d.config.design.controller.iso;
  std::printf("Controller I (ISO-weighted H2 / LQG, SLICOT SB10HD, variance bounds %s)\n",
              iso.variance_constraints ? "on" : "off");
  std::printf("  H2 cost (Lyapunov)        %.6f   (optimum recomputed %.6f)\n", d.h2_cost, d.h2_cost_optimal);
  std::printf("  road+load part / passive  %.6f / %.6f\n", d.h2_cost_road, d.passive_h2_cost);
  std::printf("  references: deflection %.4g %.4g m, tyre load %.4g %.4g N\n", iso.deflection_ref_m[0],
              iso.deflection_ref_m[1], iso.tyre_load_ref_n[0], iso.tyre_load_ref_n[1]);
}

void print_report(const aftc::DesignResult& d, const aftc::SampledFigures& s, const std::string& source,
                  double elapsed_s) {
  std::printf("aftc-design: %s\n\n", source.c_str());
  const aftc::ControllerDesignConfig& kc = d.config.design.controller;
  if (kc.method == aftc::ControllerMethod::IsoH2) {
    print_h2_report(d);
  } else {
    print_hinf_report(d);
  }
  std::printf("  order %ld, max|Dc| = %.3g\n", static_cast<long>(d.K.Ac.rows()), d.K.Dc.cwiseAbs().maxCoeff());
  std::printf("  loop poles: Re in [%.4g, %.4g], |p| in [%.4g, %.4g] rad/s\n",
              d.controller_loop_poles.min_real, d.controller_loop_poles.max_real,
              d.controller_loop_poles.min_modulus, d.controller_loop_poles.max_modulus);
  std::printf("\nObserver (Theorem 1, method %s, eps_obs = %g)\n", aftc::to_string(d.observer_method),
              d.config.design.observer.eps_obs);
  std::printf("  beta                      %.4f\n", d.beta);
  std::printf("  verified ||Tf~w|| AB13DD  %.6f\n", d.observer_norm_verified);
  std::printf("                    sweep   %.6f\n", d.observer_norm_sweep);
  std::printf("  max|L| = %.4g; poles: Re in [%.4g, %.4g], |p| in [%.4g, %.4g] rad/s\n",
              d.L.cwiseAbs().maxCoeff(), d.observer_poles.min_real, d.observer_poles.max_real,
              d.observer_poles.min_modulus, d.observer_poles.max_modulus);
  for (int i = 0; i < 2; ++i) {
    if (!d.has_single_actuator(i)) continue;
    std::printf("%s  %s actuator alone (the other stuck, its force a known input): gamma %.4f, verified %.6f\n",
                i == 0 ? "\nSingle-actuator controllers (weighted H-inf, SB10FD, AB13DD)\n" : "",
                i == 0 ? "front" : "rear ", d.single_actuator_gamma[i], d.single_actuator_norm[i]);
  }
  std::printf("\nSampled at %.1f Hz (exact ZOH): controller loop spectral radius %.9f, observer %.9f\n",
              s.rate_hz, s.controller_loop_spectral_radius, s.observer_spectral_radius);
  std::printf("Closed loop stable: %s\n", d.closed_loop_stable ? "yes" : "NO");
  std::printf("Design time: %.3f s\n", elapsed_s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aftc-design: H-infinity Controller I and fault-observer synthesis for the half-car"};
  std::string config_path;
  std::string out_path;
  double rate_hz = 1000.0;
  bool json = false;
  app.add_option("--config", config_path, "vehicle/design YAML (default: built-in paper Table 1)")
      ->check(CLI::ExistingFile);
  app.add_option("--rate", rate_hz, "sample rate for the digital implementation [Hz]")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_path, "write the gains file (YAML, or JSON if it ends in .json)");
  app.add_flag("--json", json, "print the report as JSON");
  bool compare = false;
  CompareOptions compare_options;
  app.add_flag("--compare", compare,
               "compare passive, the paper's Controller I and the ISO designs; --out is then a directory");
  app.add_option("--duration", compare_options.duration_s, "--compare: random-road simulation length [s] (>= 10)")
      ->check(CLI::Range(10.0, 3600.0));
  app.add_option("--seed", compare_options.seed, "--compare: random-road seed");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    aftc::VehicleConfig config;
    std::string source = "built-in defaults (paper Table 1)";
    if (!config_path.empty()) {
      config = aftc::load_vehicle_config(config_path);
      source = config_path;
    }
    if (compare) {
      if (out_path.empty()) {
        std::fprintf(stderr, "aftc-design: error: --compare needs --out DIR\n");
        return 2;
      }
      compare_options.out_dir = out_path;
      compare_options.json = json;
      // A minute of simulations: SIGINT/SIGTERM stop them cleanly (exit 130).
      struct sigaction sa {};
      sa.sa_handler = on_signal;
      sigemptyset(&sa.sa_mask);
      sigaction(SIGINT, &sa, nullptr);
      sigaction(SIGTERM, &sa, nullptr);
      compare_options.stop = &g_stop;
      return run_compare(config, compare_options);
    }
    const auto t0 = std::chrono::steady_clock::now();  // design() is pure: timed here
    const aftc::DesignResult d = aftc::design(config);
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const aftc::SampledFigures s = aftc::sampled_figures(d, rate_hz);
    if (!out_path.empty()) aftc::write_gains_file(d, out_path, rate_hz);
    if (json) {
      std::cout << report_json(d, s, elapsed_s).dump(2) << std::endl;
    } else {
      print_report(d, s, source, elapsed_s);
      if (!out_path.empty()) std::printf("Gains written to %s\n", out_path.c_str());
    }
    return 0;
  } catch (const aftc::ConfigError& e) {
    std::fprintf(stderr, "aftc-design: error: %s\n", e.what());
    return 2;
  } catch (const aftc::DesignError& e) {
    std::fprintf(stderr, "aftc-design: design failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aftc-design: error: %s\n", e.what());
    return 1;
  }
}
