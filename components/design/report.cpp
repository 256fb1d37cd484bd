#include "report.hpp"

#include <cstdio>

namespace {
/// The wheelbase preview's figures (null without one).
nlohmann::ordered_json preview_report_json(const aftc::DesignResult& d) {
  if (!d.preview.given()) return nullptr;
  nlohmann::ordered_json loops = nlohmann::ordered_json::array();
  for (const aftc::PreviewLoopCheck& c : d.preview_loops) {
    loops.push_back({{"speed_m_s", c.speed_m_s}, {"delay_samples", c.delay_samples}, {"spectral_radius", c.spectral_radius}});
  }
  return {{"horizon_s", d.preview.horizon_s},
          {"h2_cost_perfect_preview", d.preview_h2_cost},
          {"estimator_delay_s", d.preview.estimator_delay_s},
          {"estimator_gain", d.preview.estimator_gain},
          {"sampled_loops_rate_hz", aftc::kPreviewCheckRateHz},
          {"sampled_loops", loops}};
}
}  // namespace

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
          {"preview", preview_report_json(d)},
          {"elapsed_s", elapsed_s}};
}

namespace {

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

void print_user_report(const aftc::DesignResult& d) {
  std::printf("Controller I (user: not designed by aftc; no bound applies)%s\n",
              d.K_discrete.given() ? " given in discrete time, continuous equivalent by inverse ZOH" : "");
  std::printf("  paper's ||Tzw|| AB13DD    %.6f   at %.3f rad/s (sweep %.6f; passive %.6f)\n", d.hinf_norm_verified,
              d.hinf_peak_frequency_rad_s, d.hinf_norm_sweep, d.passive_norm);
  std::printf("  comfort H2 cost           %.6g   (road and loads %.6g; passive %.6g)\n", d.h2_cost, d.h2_cost_road,
              d.passive_h2_cost);
}

void print_preview_report(const aftc::DesignResult& d) {
  if (!d.preview.given()) return;
  const aftc::PreviewGains& p = d.preview;
  const aftc::PoleSummary poles = aftc::summarize_poles(p.estimator_A);
  std::printf("\nWheelbase preview (LQ preview of the ISO plant; front road by a Kalman filter on y)\n");
  std::printf("  H2 cost with the rear road known %.2f s ahead  %.6f   (without %.6f)\n", p.horizon_s,
              d.preview_h2_cost, d.h2_cost);
  std::printf("  road estimator: delay %.2f ms, gain %.4f (0.5-10 Hz); poles Re in [%.4g, %.4g] rad/s\n",
              1e3 * p.estimator_delay_s, p.estimator_gain, poles.min_real, poles.max_real);
  for (const aftc::PreviewLoopCheck& c : d.preview_loops) {
    std::printf("  sampled loop at %.0f Hz, %.1f km/h (line %d samples): spectral radius %.9f\n", aftc::kPreviewCheckRateHz,
                3.6 * c.speed_m_s, c.delay_samples, c.spectral_radius);
  }
}

}  // namespace

void print_report(const aftc::DesignResult& d, const aftc::SampledFigures& s, const std::string& source,
                  double elapsed_s) {
  std::printf("aftc-design: %s\n\n", source.c_str());
  const aftc::ControllerDesignConfig& kc = d.config.design.controller;
  if (kc.method == aftc::ControllerMethod::User) {
    print_user_report(d);
  } else if (kc.method == aftc::ControllerMethod::IsoH2) {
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
    const char* title = d.single_actuator_comfort
                            ? "\nSingle-actuator controllers (comfort objective: ISO plant, H2, SB10HD)\n"
                            : "\nSingle-actuator controllers (weighted H-inf, SB10FD, AB13DD)\n";
    std::printf("%s  %s actuator alone (the other stuck, its force a known input): %s %.4f, verified %.6f\n",
                i == 0 ? title : "", i == 0 ? "front" : "rear ", d.single_actuator_comfort ? "H2 cost" : "gamma",
                d.single_actuator_synthesized[i], d.single_actuator_verified[i]);
  }
  print_preview_report(d);
  std::printf("\nSampled at %.1f Hz (exact ZOH): controller loop spectral radius %.9f, observer %.9f\n",
              s.rate_hz, s.controller_loop_spectral_radius, s.observer_spectral_radius);
  std::printf("Closed loop stable: %s\n", d.closed_loop_stable ? "yes" : "NO");
  std::printf("Design time: %.3f s\n", elapsed_s);
}

