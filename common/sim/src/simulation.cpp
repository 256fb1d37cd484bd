#include "aftc/sim/simulation.hpp"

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

ContinuousLoop::ContinuousLoop(const DesignResult& d, ControllerType type) : type_(type) {
  const Controller& K = d.K;
  if (K.Ac.rows() != kOrder || K.Ac.cols() != kOrder || K.Bc.cols() != kMeasurements || K.Cc.rows() != kInputs ||
      K.Dc.rows() != kInputs || K.Dc.cols() != kMeasurements || d.M.rows() != kInputs || d.M.cols() != kFaults || d.L.rows() != kAugmentedStates ||
      d.L.cols() != kMeasurements) {
    throw std::invalid_argument(
        "continuous loop: Controller I must have 12 states, 4 inputs and 2 outputs, M 2 x 2 and L 10 x 4");
  }
  Ac_ = K.Ac;
  Bc_ = K.Bc;
  Cc_ = K.Cc;
  Dc_ = K.Dc;
  M_ = d.M;
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  const StateSpace obs = observer_state_space(aug, d.L);
  obs_A_ = obs.A;
  obs_B_ = obs.B;
}

void ContinuousLoop::parts(const double* xf, const double* y, Eigen::Vector2d& uN,
                           Eigen::Vector2d& uC) const noexcept {
  const Eigen::Map<const Eigen::Matrix<double, kOrder, 1>> xc(xf);
  const Eigen::Map<const Eigen::Matrix<double, kMeasurements, 1>> yv(y);
  if (type_ == ControllerType::Passive) {
    uN.setZero();
  } else {
    uN.noalias() = Cc_ * xc;
    uN.noalias() += Dc_ * yv;
  }
  const Eigen::Vector2d f_hat(xf[kOrder + kStates], xf[kOrder + kStates + 1]);
  if (weight_ > 0) {
    uC.noalias() = -weight_ * (M_ * f_hat);
  } else {
    uC.setZero();
  }
}

void ContinuousLoop::output(const double* xf, const double* y, double* u) const noexcept {
  Eigen::Vector2d uN, uC;
  parts(xf, y, uN, uC);
  u[0] = uN(0) + uC(0);
  u[1] = uN(1) + uC(1);
}

void ContinuousLoop::derivative(const double* xf, const double* y, const double* u, double* dxf) const noexcept {
  const Eigen::Map<const Eigen::Matrix<double, kOrder, 1>> xc(xf);
  const Eigen::Map<const Eigen::Matrix<double, kAugmentedStates, 1>> s_hat(xf + kOrder);
  const Eigen::Map<const Eigen::Matrix<double, kMeasurements, 1>> yv(y);
  Eigen::Map<Eigen::Matrix<double, kOrder, 1>> dxc(dxf);
  Eigen::Map<Eigen::Matrix<double, kAugmentedStates, 1>> ds(dxf + kOrder);
  dxc.noalias() = Ac_ * xc;
  dxc.noalias() += Bc_ * yv;
  Eigen::Matrix<double, kInputs + kMeasurements, 1> in;
  in << u[0], u[1], yv;
  ds.noalias() = obs_A_ * s_hat;
  ds.noalias() += obs_B_ * in;
}

namespace {

std::vector<double> column(const std::vector<SimRecord>& r, double (*get)(const SimRecord&)) {
  std::vector<double> v;
  v.reserve(r.size());
  for (const auto& s : r) v.push_back(get(s));
  return v;
}

}  // namespace

CaseMetrics compute_metrics(const std::vector<SimRecord>& r, double record_rate_hz) {
  CaseMetrics m;
  const std::vector<std::pair<std::string, double (*)(const SimRecord&)>> getters = {
      {"zs_ddot", [](const SimRecord& s) { return s.truth.zs_ddot; }},
      {"phi_ddot", [](const SimRecord& s) { return s.truth.phi_ddot; }},
      {"defl_f", [](const SimRecord& s) { return s.truth.defl_f; }},
      {"defl_r", [](const SimRecord& s) { return s.truth.defl_r; }},
      {"tire_load_f", [](const SimRecord& s) { return s.truth.tire_load_f; }},
      {"tire_load_r", [](const SimRecord& s) { return s.truth.tire_load_r; }},
      {"u_f", [](const SimRecord& s) { return s.u[0]; }},
      {"u_r", [](const SimRecord& s) { return s.u[1]; }}};
  for (const auto& [name, get] : getters) {
    const std::vector<double> v = column(r, get);
    m.rms[name] = rms(v);
    m.peak[name] = peak_abs(v);
  }
  m.comfort = iso2631_comfort(column(r, [](const SimRecord& s) { return s.truth.zs_ddot; }), record_rate_hz);
  const auto ff = column(r, [](const SimRecord& s) { return s.f_true[0]; });
  const auto fr = column(r, [](const SimRecord& s) { return s.f_true[1]; });
  m.fault_front = fault_estimation_metrics(ff, column(r, [](const SimRecord& s) { return s.f_hat[0]; }));
  m.fault_rear = fault_estimation_metrics(fr, column(r, [](const SimRecord& s) { return s.f_hat[1]; }));
  std::vector<double> t = column(r, [](const SimRecord& s) { return s.t; });
  std::vector<double> fmax(r.size());
  std::vector<bool> detected(r.size());
  std::size_t on = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    fmax[i] = std::max(std::abs(ff[i]), std::abs(fr[i]));
    detected[i] = r[i].detected;
    on += r[i].compensation_on ? 1 : 0;
  }
  m.detection_delay_s = detection_delay_s(t, fmax, detected, 1e-9);
  m.compensation_on_fraction = r.empty() ? 0.0 : static_cast<double>(on) / r.size();
  return m;
}

CaseResult run_case(const Scenario& s, const DesignResult& design, const SimCase& sim_case,
                    const std::atomic<bool>* stop) {
  check_rates(s.rate_hz, s.record_rate_hz);
  CaseResult result;
  result.sim_case = sim_case;
  const HalfCarModel model = build_halfcar_model(design.config.vehicle);
  const RoadProfile road(s.road, s.duration_s);
  const std::vector<FaultEvent> faults = sim_case.fault ? s.faults : std::vector<FaultEvent>{};
  const double fault_unit_n = design.config.design.fault_gain_n;
  const double Tr = 1.0 / s.record_rate_hz;
  const long n_records = std::lround(s.duration_s * s.record_rate_hz);
  result.records.reserve(n_records);
  auto stop_requested = [stop, &result]() {
    if (stop && stop->load(std::memory_order_relaxed)) result.interrupted = true;
    return result.interrupted;
  };

  if (s.time_mode == TimeMode::Continuous) {
    ContinuousLoop loop(design, sim_case.controller);
    PlantCore plant(model, s.plant, road, faults, &loop);
    CompensationSwitch compensation(s.diagnosis, s.record_rate_hz, sim_case.controller, sim_case.compensation);
    for (long k = 0; k < n_records && !stop_requested(); ++k) {
      const double t = k * Tr;
      const double* xf = plant.feedback_state();
      const double f_hat[2] = {xf[loop.states() - 2], xf[loop.states() - 1]};
      // Continuous mode has no residual signal: the diagnosis always watches |f_hat|.
      loop.set_compensation_weight(compensation.update(std::max(std::abs(f_hat[0]), std::abs(f_hat[1])), true));
      SimRecord rec;
      rec.y = plant.measurement();
      Eigen::Vector2d uN, uC;
      loop.parts(xf, rec.y.data(), uN, uC);
      const Status stepped = plant.step_continuous(t, t + Tr);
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
      rec.f_true = {rec.truth.fault_n[0] / fault_unit_n, rec.truth.fault_n[1] / fault_unit_n};
      rec.f_hat = {f_hat[0], f_hat[1]};
      rec.detected = compensation.detected();
      rec.compensation_on = compensation.requested();
      result.records.push_back(rec);
    }
    result.integrator_steps = plant.integrator_steps();
  } else {
    PlantCore plant(model, s.plant, road, faults);
    ObserverCore observer(design, s.rate_hz);
    ControllerCore controller(design, s.rate_hz, s.diagnosis, sim_case.controller, sim_case.compensation);
    const double T = 1.0 / s.rate_hz;
    // Loop steps per record, or plant sub-steps per loop step when recording faster.
    const long loop_per_record = std::max(1L, std::lround(s.record_rate_hz >= s.rate_hz ? 1.0 : s.rate_hz / s.record_rate_hz));
    const long records_per_loop = std::max(1L, std::lround(s.record_rate_hz > s.rate_hz ? s.record_rate_hz / s.rate_hz : 1.0));
    const long n_steps = std::lround(s.duration_s * s.rate_hz);
    std::array<double, kMeasurements> y = plant.measurement();
    ObserverOutput obs_out;
    double residual_norm = 0;
    for (long k = 0; k < n_steps && result.status == 0 && !stop_requested(); ++k) {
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
        if ((k % loop_per_record) == 0) {
          SimRecord rec;
          rec.t = t0;
          rec.truth = plant.truth();
          rec.road_f = rec.truth.road_f;
          rec.road_r = rec.truth.road_r;
          rec.y = y_now;
          rec.u = out.u;
          rec.uN = out.uN;
          rec.uC = out.uC;
          rec.f_true = {rec.truth.fault_n[0] / fault_unit_n, rec.truth.fault_n[1] / fault_unit_n};
          rec.f_hat = in.f_hat;
          rec.detected = out.fault_detected;
          rec.compensation_on = out.compensation_on;
          result.records.push_back(rec);
        }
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
  result.metrics = compute_metrics(result.records, s.record_rate_hz);
  return result;
}

}  // namespace aftc
