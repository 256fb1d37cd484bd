#include "aftc/design/design.hpp"

#include "aftc/design/anti_windup.hpp"
#include "aftc/design/single_actuator.hpp"

#include <cmath>
#include <limits>

#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/config/config_error.hpp"
#include "aftc/model/sampled_gains.hpp"

namespace aftc {

PoleSummary summarize_poles(const Matrix& A) {
  const Eigen::VectorXcd p = eigenvalues(A);
  PoleSummary s;
  s.max_real = p.real().maxCoeff();
  s.min_real = p.real().minCoeff();
  s.max_modulus = p.cwiseAbs().maxCoeff();
  s.min_modulus = p.cwiseAbs().minCoeff();
  return s;
}

namespace {
Matrix fault_gain(const DesignConfig& d) {
  return d.fault_gain_n * Matrix::Identity(kInputs, kFaults);
}

/// Closed loop of the physical plant (8 states, and the actuator's 2 with a lag) with
/// Controller I (u = K y, positive feedback).
Matrix plant_controller_loop(const HalfCarModel& m, const Controller& K) {
  const StateSpace p = vehicle_with_actuator(m);
  const Eigen::Index n = p.A.rows(), nk = K.Ac.rows();
  Matrix A(n + nk, n + nk);
  A << p.A + p.B * K.Dc * p.C, p.B * K.Cc, K.Bc * p.C, K.Ac;
  return A;
}
}  // namespace

PoleSummary vehicle_controller_loop_poles(const HalfCarModel& model, const Controller& K) {
  return summarize_poles(plant_controller_loop(model, K));
}

DesignResult design(const VehicleConfig& config) {
  validate(config, "<design config>");
  if (config.design.controller.method == ControllerMethod::User) {
    throw DesignError("design.controller.method user: a user's controller is read from its file (aftc-design --controller-file)");
  }
  DesignResult r;
  r.config = config;
  r.M = fault_gain(config.design);
  const HalfCarModel model = build_halfcar_model(config);
  const AugmentedFaultModel aug = build_augmented_fault_model(model, r.M);

  ControllerDesignConfig& kc = r.config.design.controller;
  if (kc.method != ControllerMethod::PaperHinf && kc.iso.variance_constraints) {
    kc.iso = constrain_iso_references(model, kc.iso);
  }
  double synthesized_norm = 0;
  if (kc.method == ControllerMethod::IsoH2) {
    r.K = synthesize_h2_controller(build_iso_generalized_plant(model, kc.iso)).K;
  } else {
    const HinfResult k = kc.method == ControllerMethod::PaperHinf
                             ? synthesize_hinf_controller(model, r.M, kc)
                             : synthesize_hinf_controller(build_iso_generalized_plant(model, kc.iso), kc);
    r.K = k.K;
    r.gamma_opt = k.gamma_opt;
    r.gamma = k.gamma;
    r.sb10fd_calls = k.sb10fd_calls;
    synthesized_norm = k.closed_loop.norm;
  }
  r.K_conditioning = design_anti_windup(r.K).Lc;
  // The backup controllers for one actuator alone (the other stuck): the comfort objective on
  // the one-actuator ISO plant, the stuck force measured (both designs).
  r.single_actuator_comfort = true;
  for (int i = 0; i < 2; ++i) {
    const H2Result s = synthesize_iso_single_actuator_controller(model, r.M, kc, i);
    r.single_actuator[i] = s.K;
    r.single_actuator_synthesized[i] = s.cost;
  }
  if (config.design.preview.enabled) r.preview = design_wheelbase_preview(model, r.config, r.K);
  const ObserverResult o = synthesize_observer(aug, config.design.observer);
  r.L = o.L;
  r.observer_method = o.method;
  // Independent re-verification of everything stored.
  verify_design(r);
  if (kc.method != ControllerMethod::IsoH2 &&
      std::abs(r.hinf_norm_verified - synthesized_norm) > 1e-6 * synthesized_norm) {
    throw DesignError("Controller I verification inconsistent between synthesis and re-check");
  }
  return r;
}

SampledFigures sampled_figures(const DesignResult& d, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("sampled_figures: rate must be finite and > 0 Hz");
  }
  const double T = 1.0 / rate_hz;
  const DiscreteStateSpace plant = discretize_zoh(vehicle_with_actuator(build_halfcar_model(d.config)), T);
  const DiscreteStateSpace k = sampled_controller(d, rate_hz);
  const Eigen::Index n = plant.Ad.rows(), nk = d.K.Ac.rows();
  // x[k+1] = Ap x + Bp (Cc xc + Dc Cp x),  xc[k+1] = Ak xc + Bk Cp x (x with the actuator's states)
  Matrix loop(n + nk, n + nk);
  loop << plant.Ad + plant.Bd * k.D * plant.C, plant.Bd * k.C, k.Bd * plant.C, k.Ad;
  const DiscreteStateSpace obs = sampled_observer(d, rate_hz);
  SampledFigures f;
  f.rate_hz = rate_hz;
  f.controller_loop_spectral_radius = eigenvalues(loop).cwiseAbs().maxCoeff();
  f.observer_spectral_radius = eigenvalues(obs.Ad).cwiseAbs().maxCoeff();
  return f;
}

namespace {

void verify_hinf_controller(DesignResult& r, const HalfCarModel& model, const GeneralizedPlant& gp);
void verify_observer(DesignResult& r, const AugmentedFaultModel& aug);

bool same_matrix(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a - b).norm() <= 1e-6 * std::max(1e-300, b.norm());
}

/// The stored preview against the one redesigned from the stored configuration and Controller I,
/// and its sampled loops' stability.
void verify_preview(DesignResult& r, const HalfCarModel& model) {
  if (r.config.design.controller.method != ControllerMethod::IsoH2) {
    throw DesignError("verification: a wheelbase preview needs the comfort Controller I (method iso_h2)");
  }
  const PreviewGains p = design_wheelbase_preview(model, r.config, r.K);
  const PreviewGains& s = r.preview;
  if (!same_matrix(s.estimator_A, p.estimator_A) || !same_matrix(s.estimator_B, p.estimator_B) ||
      !same_matrix(s.estimator_C, p.estimator_C) || !same_matrix(s.road_output, p.road_output) ||
      !same_matrix(s.kernel_A, p.kernel_A) || !same_matrix(s.kernel_in, p.kernel_in) ||
      !same_matrix(s.kernel_out, p.kernel_out) || !same_matrix(s.known_input, p.known_input) ||
      s.horizon_s != p.horizon_s || s.wheelbase_m != p.wheelbase_m ||
      std::abs(s.estimator_delay_s - p.estimator_delay_s) > 1e-9 || std::abs(s.estimator_gain - p.estimator_gain) > 1e-9) {
    throw DesignError("verification: the stored wheelbase preview is not the one designed for its configuration");
  }
  r.preview_h2_cost = perfect_preview_h2_cost(build_iso_generalized_plant(model, r.config.design.controller.iso), s, r.h2_cost);
  const auto& v = r.config.design.controller.iso.constraint_speeds_m_s;
  r.preview_loops = verify_preview_loop(r, kPreviewCheckRateHz, {v[0], std::sqrt(v[0] * v[1]), v[1]});
}

/// F_l(gp, K) of the stored gains; sets closed_loop_stable and throws DesignError if unstable.
StateSpace stable_design_loop(DesignResult& r, const GeneralizedPlant& gp) {
  StateSpace cl = close_loop(gp, r.K);
  const double abscissa = spectral_abscissa(cl.A);
  r.closed_loop_stable = abscissa < 0;
  if (!r.closed_loop_stable) {
    throw DesignError("verification: Controller I (" + std::string(to_string(r.config.design.controller.method)) +
                      ") closed loop is unstable (max Re(eig) = " + std::to_string(abscissa) + ")");
  }
  return cl;
}

/// iso_h2: stable loop, H2 cost by Lyapunov, not above the recomputed optimum, variance bounds.
void verify_h2_controller(DesignResult& r, const HalfCarModel& model) {
  const IsoDesignConfig& iso = r.config.design.controller.iso;
  const GeneralizedPlant gp = build_iso_generalized_plant(model, iso);
  const StateSpace cl = stable_design_loop(r, gp);
  r.h2_cost = h2_norm(cl);
  r.h2_cost_road = h2_norm(StateSpace{cl.A, cl.B.leftCols(gp.disturbance_inputs), cl.C,
                                      cl.D.leftCols(gp.disturbance_inputs)});
  r.passive_h2_cost = h2_norm(passive_loop(gp));
  r.h2_cost_optimal = synthesize_h2_controller(gp).cost;
  if (!(r.h2_cost <= r.h2_cost_optimal * (1 + 1e-6))) {
    throw DesignError("verification: Controller I H2 cost " + std::to_string(r.h2_cost) +
                      " exceeds the optimum " + std::to_string(r.h2_cost_optimal) + " for its configuration");
  }
  if (iso.variance_constraints && !iso_variance_bounds_met(model, r.K, iso)) {
    throw DesignError("verification: Controller I (iso_h2) exceeds its deflection/tyre-load bounds against passive");
  }
  r.controller_loop_poles = summarize_poles(plant_controller_loop(model, r.K));
}

/// H2 norm, or infinity for a loop with a direct feedthrough (a controller with Dc != 0 on a plant
/// with sensor noise).
double h2_or_infinity(const StateSpace& sys) {
  try {
    return h2_norm(sys);
  } catch (const DesignError&) {
    if (!sys.D.isZero(0.0)) return std::numeric_limits<double>::infinity();
    throw;
  }
}

/// method user: a user's controller need not be optimal, so no bound applies; its loop with the
/// vehicle must be stable. Figures on the built-in designs' criteria: the paper's weighted
/// H-infinity norm (AB13DD, and the sweep beside it) and the comfort design's H2 costs.
void verify_user_controller(DesignResult& r, const HalfCarModel& model) {
  const ControllerDesignConfig& kc = r.config.design.controller;
  r.controller_loop_poles = summarize_poles(plant_controller_loop(model, r.K));
  r.closed_loop_stable = r.controller_loop_poles.max_real < 0;
  if (!r.closed_loop_stable) {
    throw DesignError("verification: Controller I (user) closed loop with the vehicle is unstable (max Re(eig) = " +
                      std::to_string(r.controller_loop_poles.max_real) + " rad/s)");
  }
  const GeneralizedPlant paper = build_paper_generalized_plant(model, r.M, kc);
  const StateSpace cl = stable_design_loop(r, paper);
  const HinfNorm n = hinf_norm_ab13dd(cl);
  r.gamma_opt = r.gamma = 0;
  r.hinf_norm_verified = n.norm;
  r.hinf_peak_frequency_rad_s = n.peak_frequency_rad_s;
  r.hinf_norm_sweep = hinf_norm_sweep(cl, 1e-3, 1e5).norm;
  r.passive_norm = hinf_norm_ab13dd(passive_loop(paper)).norm;
  const GeneralizedPlant iso = build_iso_generalized_plant(model, kc.iso);
  const StateSpace icl = stable_design_loop(r, iso);
  r.h2_cost = h2_or_infinity(icl);
  r.h2_cost_road = h2_or_infinity(StateSpace{icl.A, icl.B.leftCols(iso.disturbance_inputs), icl.C,
                                             icl.D.leftCols(iso.disturbance_inputs)});
  r.passive_h2_cost = h2_norm(passive_loop(iso));
  r.h2_cost_optimal = 0;
}

}  // namespace

void verify_design(DesignResult& r) {
  const HalfCarModel model = build_halfcar_model(r.config);
  const AugmentedFaultModel aug = build_augmented_fault_model(model, r.M);
  const ControllerDesignConfig& kc = r.config.design.controller;
  if (kc.method == ControllerMethod::User) {
    verify_user_controller(r, model);
  } else if (kc.method == ControllerMethod::IsoH2) {
    verify_h2_controller(r, model);
  } else {
    verify_hinf_controller(r, model, kc.method == ControllerMethod::PaperHinf
                                         ? build_paper_generalized_plant(model, r.M, kc)
                                         : build_iso_generalized_plant(model, kc.iso));
  }
  verify_observer(r, aug);
  if (r.preview.given()) verify_preview(r, model);
  for (int i = 0; i < 2; ++i) {
    if (!r.has_single_actuator(i)) continue;
    r.single_actuator_verified[i] =
        r.single_actuator_comfort
            ? verify_iso_single_actuator_controller(model, r.M, kc, i, r.single_actuator[i], r.single_actuator_synthesized[i])
            : verify_single_actuator_controller(model, r.M, kc, i, r.single_actuator[i], r.single_actuator_synthesized[i]);
  }
}

namespace {
void verify_hinf_controller(DesignResult& r, const HalfCarModel& model, const GeneralizedPlant& gp) {
  const StateSpace cl = stable_design_loop(r, gp);
  const HinfNorm n = hinf_norm_ab13dd(cl);
  r.hinf_norm_verified = n.norm;
  r.hinf_peak_frequency_rad_s = n.peak_frequency_rad_s;
  r.hinf_norm_sweep = hinf_norm_sweep(cl, 1e-3, 1e5).norm;
  r.passive_norm = hinf_norm_ab13dd(passive_loop(gp)).norm;
  if (!(r.hinf_norm_verified <= r.gamma)) {
    throw DesignError("verification: Controller I closed-loop norm " +
                      std::to_string(r.hinf_norm_verified) + " exceeds its bound gamma = " +
                      std::to_string(r.gamma));
  }
  if (std::abs(r.hinf_norm_sweep - r.hinf_norm_verified) > 1e-4 * r.hinf_norm_verified) {
    throw DesignError("verification: AB13DD (" + std::to_string(r.hinf_norm_verified) +
                      ") and frequency sweep (" + std::to_string(r.hinf_norm_sweep) +
                      ") disagree on the Controller I norm");
  }
  r.controller_loop_poles = summarize_poles(plant_controller_loop(model, r.K));
}

void verify_observer(DesignResult& r, const AugmentedFaultModel& aug) {
  r.beta = r.config.design.observer.beta;
  const double eps_obs = r.config.design.observer.eps_obs;
  const StateSpace e = observer_error_system(aug, r.L, eps_obs);
  r.observer_poles = summarize_poles(e.A);
  if (!(r.observer_poles.max_real < 0)) {
    r.closed_loop_stable = false;
    throw DesignError("verification: observer error system is unstable (max Re(eig) = " +
                      std::to_string(r.observer_poles.max_real) + ")");
  }
  r.observer_norm_verified = hinf_norm_ab13dd(e).norm;
  r.observer_norm_sweep =
      hinf_norm_sweep(e, 1e-7, std::max(1e5, 10.0 * r.observer_poles.max_modulus), 60).norm;
  // A user's observer gain need not meet the bound (its norm is reported); only stability.
  if (r.observer_method == ObserverMethod::User) return;
  if (!(r.observer_norm_verified < r.beta)) {
    throw DesignError("verification: observer norm " + std::to_string(r.observer_norm_verified) +
                      " exceeds its bound beta = " + std::to_string(r.beta));
  }
  if (std::abs(r.observer_norm_sweep - r.observer_norm_verified) > 1e-3 * r.observer_norm_verified) {
    throw DesignError("verification: AB13DD and frequency sweep disagree on the observer norm");
  }
  // The complete fault-tolerant loop (plant + K + observer error, eq. 14) is block triangular:
  // its poles are those of the two loops above, both verified stable.
}

}  // namespace

}  // namespace aftc
