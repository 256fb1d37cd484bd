#include "aftc/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aftc/runtime/observer_core.hpp"
#include "aftc/design/observer_synthesis.hpp"

namespace aftc {

const std::vector<std::string> kIndicatorNames = {"zs_ddot", "phi_ddot", "defl_f", "defl_r",
                                                  "tire_load_f", "tire_load_r", "u_f", "u_r"};

void check_rates(double rate_hz, double record_rate_hz) {
  const double ratio = rate_hz >= record_rate_hz ? rate_hz / record_rate_hz : record_rate_hz / rate_hz;
  if (!(std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio)) {
    throw InvalidSetting("record_rate_hz", "rate_hz and record_rate_hz must be integer multiples of one another");
  }
}

ContinuousLoop::ContinuousLoop(const DesignResult& d, ControllerType type, bool with_takeover)
    : type_(type), takeover_(with_takeover) {
  if (takeover_ && !(d.has_single_actuator(0) && d.has_single_actuator(1))) {
    throw std::invalid_argument("continuous loop: the takeover needs both single-actuator controllers in the gains");
  }
  if (takeover_) {
    single_ = d.single_actuator;
    single_order_ = static_cast<int>(single_[0].Ac.rows());
    if (single_[1].Ac.rows() != single_order_) {
      throw std::invalid_argument("continuous loop: the two single-actuator controllers must have the same order");
    }
  }
  const Controller& K = d.K;
  const Eigen::Index n = K.Ac.rows();
  if (K.Ac.cols() != n || K.Bc.rows() != n || K.Bc.cols() != kMeasurements || K.Cc.rows() != kInputs ||
      K.Cc.cols() != n || K.Dc.rows() != kInputs || K.Dc.cols() != kMeasurements || d.M.rows() != kInputs ||
      d.M.cols() != kFaults || d.L.rows() != kAugmentedStates || d.L.cols() != kMeasurements) {
    throw std::invalid_argument(
        "continuous loop: Controller I must be n x n, n x 4, 2 x n and 2 x 4, M 2 x 2 and L 10 x 4");
  }
  if (d.K_discrete.given()) {
    throw std::invalid_argument("continuous loop: Controller I is given in discrete time (" +
                                std::to_string(d.K_discrete.rate_hz) + " Hz); time mode continuous needs a continuous one");
  }
  order_ = static_cast<int>(n);
  Ac_ = K.Ac;
  Bc_ = K.Bc;
  Cc_ = K.Cc;
  Dc_ = K.Dc;
  M_ = d.M;
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  const StateSpace obs = observer_state_space_with_actuator(aug, d.L, d.config.actuator.time_constant_s);
  obs_n_ = static_cast<int>(obs.A.rows());
  obs_A_ = obs.A;
  obs_B_ = obs.B;
  force_limit_n_ = d.config.actuator.force_limit_n;
  if (d.K_conditioning.rows() == n && d.K_conditioning.cols() == kInputs) Lc_ = d.K_conditioning;
}

void ContinuousLoop::parts(const double* xf, const double* y, Eigen::Vector2d& uN,
                           Eigen::Vector2d& uC) const noexcept {
  const Eigen::Map<const Eigen::VectorXd> xc(xf, order_);
  const Eigen::Map<const Eigen::Matrix<double, kMeasurements, 1>> yv(y);
  if (type_ == ControllerType::Passive) {
    uN.setZero();
  } else {
    uN.noalias() = Cc_ * xc;
    uN.noalias() += Dc_ * yv;
  }
  const Eigen::Vector2d f_hat(xf[order_ + kStates], xf[order_ + kStates + 1]);
  if (weight_ > 0) {
    uC.noalias() = -weight_ * (M_ * f_hat);
  } else {
    uC.setZero();
  }
  if (reconfiguration_ && type_ == ControllerType::II && takeover_) {
    for (int i = 0; i < kInputs; ++i) {
      const double s = reconfiguration_->takeover(i);
      if (s <= 0) continue;
      const Eigen::Map<const Eigen::VectorXd> xs(xf + order_ + obs_n_ + i * single_order_, single_order_);
      const double u_single = single_[i].Cc.row(0).dot(xs) + single_[i].Dc.row(0).dot(single_input(i, y));
      uN(i) = (1 - s) * uN(i) + s * u_single;
    }
  }
  if (reconfiguration_ && type_ == ControllerType::II) {
    const double n[2] = {uN(0), uN(1)}, c[2] = {uC(0), uC(1)};
    double u[2], used[2];
    reconfiguration_->apply(n, c, u, used);
    uC << used[0], used[1];
  }
}

bool ContinuousLoop::settings_changed() noexcept {
  Settings now{weight_, stuck_force_n_, reconfiguration_ ? reconfiguration_->law() : Reconfiguration::Law::unchanged()};
  const bool changed = !last_settings_ || !(*last_settings_ == now);
  last_settings_ = now;
  return changed;
}

void ContinuousLoop::output(const double* xf, const double* y, double* u) const noexcept {
  Eigen::Vector2d uN, uC;
  parts(xf, y, uN, uC);
  u[0] = within_limit(uN(0) + uC(0));
  u[1] = within_limit(uN(1) + uC(1));
}

void ContinuousLoop::derivative(const double* xf, const double* y, const double* u, double* dxf) const noexcept {
  const Eigen::Map<const Eigen::VectorXd> xc(xf, order_);
  const Eigen::Map<const Eigen::VectorXd> s_hat(xf + order_, obs_n_);
  const Eigen::Map<const Eigen::Matrix<double, kMeasurements, 1>> yv(y);
  Eigen::Map<Eigen::VectorXd> dxc(dxf, order_);
  Eigen::Map<Eigen::VectorXd> ds(dxf + order_, obs_n_);
  dxc.noalias() = Ac_ * xc;
  dxc.noalias() += Bc_ * yv;
  if (Lc_.size() > 0 && type_ != ControllerType::Passive) {
    // Anti-windup conditioning (anti_windup.hpp): Controller I's state follows the limited
    // command, as far as its own part was cut (controller_i_deficit).
    Eigen::Vector2d uN, uC;
    parts(xf, y, uN, uC);
    Eigen::Vector2d d;
    for (int i = 0; i < kInputs; ++i) {
      const double unlimited = uN(i) + uC(i);
      d(i) = controller_i_deficit(within_limit(unlimited) - unlimited, within_limit(uN(i)) - uN(i));
    }
    if (d(0) != 0.0 || d(1) != 0.0) dxc.noalias() += Lc_ * d;
  }
  Eigen::Matrix<double, kInputs + kMeasurements, 1> in;
  in << u[0], u[1], yv;
  ds.noalias() = obs_A_ * s_hat;
  ds.noalias() += obs_B_ * in;
  if (!takeover_) return;
  for (int i = 0; i < kInputs; ++i) {
    const int at = order_ + obs_n_ + i * single_order_;
    const Eigen::Map<const Eigen::VectorXd> xs(xf + at, single_order_);
    Eigen::Map<Eigen::VectorXd> dxs(dxf + at, single_order_);
    dxs.noalias() = single_[i].Ac * xs;
    dxs.noalias() += single_[i].Bc * single_input(i, y);
  }
}

Eigen::Matrix<double, kMeasurements + 1, 1> ContinuousLoop::single_input(int i, const double* y) const noexcept {
  const int j = 1 - i;
  Eigen::Matrix<double, kMeasurements + 1, 1> in;
  in << y[0], y[1], y[2], y[3], stuck_force_n_[j] / M_(j, j);
  return in;
}

namespace {

/// What both time modes of one case share.
struct CaseSetup {
  const Scenario& scenario;
  const DesignResult& design;
  const SimCase& sim_case;
  HalfCarModel model;
  RoadProfile road;
  std::vector<FaultEvent> faults;
  double fault_unit_n;
  const std::atomic<bool>* stop;

  /// Reads the stop flag (relaxed); once set, marks the result interrupted.
  bool stop_requested(CaseResult& result) const {
    if (stop && stop->load(std::memory_order_relaxed)) result.interrupted = true;
    return result.interrupted;
  }
};

/// The plant, Controller I and the observer integrated together by CVODE, recorded every
/// record period; the diagnosis is updated at the record rate.
void run_continuous(const CaseSetup& c, CaseResult& result) {
  const Scenario& s = c.scenario;
  const double Tr = 1.0 / s.record_rate_hz;
  const long n_records = std::lround(s.duration_s * s.record_rate_hz);
  const bool takeover = c.sim_case.reconfigure && takes_over(s.isolation, c.design);
  ContinuousLoop loop(c.design, c.sim_case.controller, takeover);
  PlantCore plant(c.model, s.plant, c.road, c.faults, &loop);
  CompensationSwitch compensation(s.diagnosis, s.record_rate_hz, c.sim_case.controller, c.sim_case.compensation);
  // Isolation and reconfiguration at the record rate, on the command of the last record: the
  // pipeline of ControllerCore.
  IsolationPipeline isolation(c.design, s.isolation, s.record_rate_hz);
  for (int i = 0; i < 2; ++i) isolation.enable_takeover(i, takeover);
  if (s.isolation.enabled && c.sim_case.reconfigure) loop.set_reconfiguration(&isolation.reconfiguration());
  const bool reconfigures =
      s.isolation.enabled && c.sim_case.reconfigure && c.sim_case.controller == ControllerType::II;
  for (long k = 0; k < n_records && !c.stop_requested(result); ++k) {
    const double t = k * Tr;
    const double* xf = plant.feedback_state();
    const std::array<double, kFaults> f_hat{xf[loop.f_hat_index(0)], xf[loop.f_hat_index(1)]};
    // Continuous mode has no residual signal: the diagnosis always watches |f_hat|.
    const double weight = compensation.update(std::max(std::abs(f_hat[0]), std::abs(f_hat[1])), true);
    loop.set_compensation_weight(weight);
    const Eigen::Vector2d uC_now = -weight * (c.design.M * Eigen::Vector2d(f_hat[0], f_hat[1]));
    isolation.isolate(f_hat, true, t, reconfigures, {uC_now(0), uC_now(1)});  // the continuous estimate is always valid
    loop.set_stuck_force(isolation.stuck_forces());
    SimRecord rec;
    rec.y = plant.measurement();
    Eigen::Vector2d uN, uC;
    loop.parts(xf, rec.y.data(), uN, uC);
    double u_cmd[2];
    loop.output(xf, rec.y.data(), u_cmd);  // limited to the actuator's force
    isolation.advance({u_cmd[0], u_cmd[1]}, {uN(0), uN(1)});
    // The integration goes on across the record where nothing the right-hand side reads jumped.
    const Status stepped = plant.step_continuous(t, t + Tr, loop.settings_changed());
    if (!stepped) {
      result.status = report_code(stepped);
      break;
    }
    rec.t = t;
    rec.truth = plant.truth();
    rec.road_f = rec.truth.road_f;
    rec.road_r = rec.truth.road_r;
    rec.uN = {uN(0), uN(1)};
    rec.uC = {uC(0), uC(1)};
    rec.u = rec.truth.u_cmd;
    rec.f_true = {rec.truth.fault_n[0] / c.fault_unit_n, rec.truth.fault_n[1] / c.fault_unit_n};
    rec.f_hat = {f_hat[0], f_hat[1]};
    rec.detected = compensation.detected();
    rec.compensation_on = compensation.requested();
    rec.isolation = {isolation.state(0), isolation.state(1)};
    rec.reconfigured = {isolation.reconfiguration().weight(0), isolation.reconfiguration().weight(1)};
    rec.command_seen = isolation.command_seen();
    rec.limited = {u_cmd[0] != uN(0) + uC(0), u_cmd[1] != uN(1) + uC(1)};
    result.records.push_back(rec);
  }
  result.integrator_steps = plant.integrator_steps();
}

/// The record of one plant sub-step of the sampled loop.
SimRecord sampled_record(double t0, const PlantTruth& truth, const std::array<double, kMeasurements>& y,
                         const ControllerInput& in, const ControllerOutput& out, double fault_unit_n) {
  SimRecord rec;
  rec.t = t0;
  rec.truth = truth;
  rec.road_f = truth.road_f;
  rec.road_r = truth.road_r;
  rec.y = y;
  rec.u = out.u;
  rec.uN = out.uN;
  rec.uC = out.uC;
  rec.f_true = {truth.fault_n[0] / fault_unit_n, truth.fault_n[1] / fault_unit_n};
  rec.f_hat = in.f_hat;
  rec.detected = out.fault_detected;
  rec.compensation_on = out.compensation_on;
  rec.isolation = out.isolation;
  rec.reconfigured = out.reconfigured;
  rec.limited = out.limited;
  rec.command_seen = out.command_seen;
  rec.preview = out.preview;
  rec.preview_weight = out.preview_weight;
  rec.preview_confidence = out.preview_confidence;
  rec.preview_state = out.preview_state;
  rec.road_height_front = out.road_height_front;
  rec.speed_measured = out.preview_speed_measured;
  return rec;
}

/// The cores stepped exactly as the distributed components step them: controller on y_k and
/// f_hat_k, the plant over [kT, (k+1)T] (in sub-steps when recording faster than the loop),
/// then the observer on y_k and u_k.
void run_sampled(const CaseSetup& c, CaseResult& result) {
  const Scenario& s = c.scenario;
  PlantCore plant(c.model, s.plant, c.road, c.faults);
  ObserverCore observer(c.design, s.rate_hz);
  IsolationConfig isolation = s.isolation;
  isolation.enabled = s.isolation.enabled && c.sim_case.reconfigure;
  PreviewConfig preview = preview_for_run(s);
  preview.enabled = preview.enabled && c.sim_case.preview;
  ControllerCore controller(c.design, s.rate_hz, s.diagnosis, c.sim_case.controller, c.sim_case.compensation,
                            isolation, preview);
  const double T = 1.0 / s.rate_hz;
  // Loop steps per record, or plant sub-steps per loop step when recording faster.
  const long loop_per_record = std::max(1L, std::lround(s.record_rate_hz >= s.rate_hz ? 1.0 : s.rate_hz / s.record_rate_hz));
  const long records_per_loop = std::max(1L, std::lround(s.record_rate_hz > s.rate_hz ? s.record_rate_hz / s.rate_hz : 1.0));
  const long n_steps = std::lround(s.duration_s * s.rate_hz);
  std::array<double, kMeasurements> y = plant.measurement();
  ObserverOutput obs_out;
  double residual_norm = 0;
  for (long k = 0; k < n_steps && result.status == 0 && !c.stop_requested(result); ++k) {
    const double t = k * T;
    ControllerInput in;
    in.y = y;
    in.f_hat = observer.f_hat();
    in.residual_norm = residual_norm;
    ControllerOutput out;
    const Status controlled = controller.step(in, t, out);
    if (!controlled) {
      result.status = report_code(controlled);  // non-finite measurement: stop, keep the valid prefix
      break;
    }
    for (long sub = 0; sub < records_per_loop; ++sub) {
      const double t0 = t + sub * T / records_per_loop;
      // Step boundaries are k T exactly (the distributed plant computes them the same way).
      const double t1 = sub + 1 == records_per_loop ? (k + 1) * T : t + (sub + 1) * T / records_per_loop;
      const std::array<double, kMeasurements> y_now = sub == 0 ? y : plant.measurement();
      const Status stepped = plant.step(out.u, t0, t1);
      if (!stepped) {
        result.status = report_code(stepped);
        break;
      }
      if ((k % loop_per_record) == 0) result.records.push_back(sampled_record(t0, plant.truth(), y_now, in, out, c.fault_unit_n));
    }
    if (result.status != 0) break;
    const Status observed = observer.step(y, out.u, obs_out);
    if (!observed) {
      result.status = report_code(observed);
      break;
    }
    residual_norm = obs_out.residual_norm;
    y = plant.measurement();
  }
  result.integrator_steps = plant.integrator_steps();
}

}  // namespace

CaseResult run_case(const Scenario& s, const DesignResult& design, const SimCase& sim_case,
                    const std::atomic<bool>* stop) {
  check_rates(s.rate_hz, s.record_rate_hz);
  CaseResult result;
  result.sim_case = sim_case;
  const CaseSetup setup{s,
                        design,
                        sim_case,
                        build_halfcar_model(design.config.vehicle),
                        RoadProfile(s.road, s.duration_s),
                        sim_case.fault ? s.faults : std::vector<FaultEvent>{},
                        design.config.design.fault_gain_n,
                        stop};
  result.records.reserve(std::lround(s.duration_s * s.record_rate_hz));
  if (s.time_mode == TimeMode::Continuous) {
    if (design.preview.given() && s.preview.enabled && sim_case.preview && sim_case.controller != ControllerType::Passive) {
      throw InvalidSetting("time_mode", "continuous does not run the wheelbase preview (sampled loop only)");
    }
    run_continuous(setup, result);
  } else {
    run_sampled(setup, result);
  }
  result.metrics = compute_case_metrics(result.records, s, sim_case);
  return result;
}

}  // namespace aftc
