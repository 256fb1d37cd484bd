#include "aftc/runtime/plant_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aftc {

void validate_plant_config(const PlantConfig& c) {
  if (!(c.tolerances.relative > 0 && c.tolerances.relative < 1)) throw InvalidSetting("rtol", "must be in (0, 1)");
  if (!(c.tolerances.absolute > 0 && std::isfinite(c.tolerances.absolute))) throw InvalidSetting("atol", "must be > 0");
  if (c.tolerances.max_steps_per_call < 10) throw InvalidSetting("max_steps_per_call", "must be >= 10");
  if (!(c.force_limit_n > 0 && std::isfinite(c.force_limit_n))) throw InvalidSetting("force_limit_n", "must be > 0");
  if (!(c.actuator_time_constant_s > 0 && std::isfinite(c.actuator_time_constant_s))) {
    throw InvalidSetting("actuator_time_constant_s", "must be > 0");
  }
  if (!(c.actuator_rate_limit_n_per_s >= 0 && std::isfinite(c.actuator_rate_limit_n_per_s))) {
    throw InvalidSetting("actuator_rate_limit_n_per_s", "must be >= 0 (0: none)");
  }
  if (c.actuator_rate_limit_n_per_s > 0 && !c.actuator_lag) {
    throw InvalidSetting("actuator_rate_limit_n_per_s", "a rate limit needs the actuator lag (actuator_lag: true)");
  }
  if (c.integrator == PlantIntegrator::Exact && c.actuator_rate_limit_n_per_s > 0) {
    throw InvalidSetting("integrator", "exact needs a linear plant, and a rate limit makes it nonlinear "
                                       "(set actuator_rate_limit_n_per_s: 0 or integrator: cvode)");
  }
  if (!(c.gravity_m_s2 > 0 && std::isfinite(c.gravity_m_s2))) throw InvalidSetting("gravity_m_s2", "must be > 0");
  for (double s : c.sensor_noise_std) {
    if (!(s >= 0 && std::isfinite(s))) throw InvalidSetting("sensor_noise_std", "must be >= 0");
  }
  if (c.integrator == PlantIntegrator::Exact && c.saturation) {
    throw InvalidSetting("integrator", "exact needs a linear plant, and saturation makes it nonlinear "
                                       "(set saturation: false or integrator: cvode)");
  }
  if (c.integrator == PlantIntegrator::Exact && c.tyre_liftoff) {
    throw InvalidSetting("integrator", "exact needs a linear plant, and tyre_liftoff makes it nonlinear "
                                       "(set tyre_liftoff: false or integrator: cvode)");
  }
}

const char* to_string(PlantIntegrator i) noexcept { return i == PlantIntegrator::Exact ? "exact" : "cvode"; }

PlantCore::PlantCore(const HalfCarModel& model, const PlantConfig& config, const RoadProfile& road,
                     std::vector<FaultEvent> faults, ContinuousFeedback* feedback)
    : model_(model), config_(config), road_(road), faults_(std::move(faults)), feedback_(feedback),
      noise_rng_(config.sensor_noise_seed) {
  validate_plant_config(config);
  faults_.reserve(256);
  n_plant_ = kStates + (config.actuator_lag ? 2 : 0);
  n_total_ = n_plant_ + (feedback ? feedback->states() : 0);
  const VehicleParams& p = model.params;
  static_load_[0] = config.gravity_m_s2 * (p.ms * p.b / (p.a + p.b) + p.muf);
  static_load_[1] = config.gravity_m_s2 * (p.ms * p.a / (p.a + p.b) + p.mur);
  if (n_total_ > kMaxStates) throw std::invalid_argument("plant: too many feedback states");
  z_.assign(n_total_, 0.0);
  if (config.integrator == PlantIntegrator::Exact) {
    if (feedback) throw InvalidSetting("integrator", "exact integrates the sampled plant only; time mode continuous needs cvode");
    exact_ = std::make_unique<ExactIntegrator>(n_plant_, config.actuator_lag ? 6 : 4);
  } else {
    // The analytic Jacobian covers the plant; with feedback states difference quotients into
    // stack scratch (CVODE's own difference quotients allocate vectors at every Jacobian update).
    ode_ = std::make_unique<OdeIntegrator>(n_total_, &PlantCore::rhs,
                                           feedback ? &PlantCore::jacobian_dq : &PlantCore::jacobian, this,
                                           config.tolerances);
  }
  reset(0.0);
}

PlantCore::~PlantCore() = default;

void PlantCore::reset(double t0) {
  std::fill(z_.begin(), z_.end(), 0.0);
  t_ = t0;
  u_held_ = {0, 0};
  if (ode_) ode_->reset(t0, z_.data());
  measure();
  truth_ = truth_now({0, 0});
}

const double* PlantCore::feedback_state() const noexcept {
  return feedback_ ? z_.data() + n_plant_ : nullptr;
}

long PlantCore::integrator_steps() const noexcept { return ode_ ? ode_->total_steps() : exact_->steps(); }

std::array<double, 2> PlantCore::command_at(const double* z) const noexcept {
  if (!feedback_) return u_held_;
  std::array<double, kMeasurements> y{};
  for (int i = 0; i < kMeasurements; ++i) {
    double s = 0;
    for (int j = 0; j < kStates; ++j) s += model_.C1(i, j) * z[j];
    y[i] = s;
  }
  std::array<double, 2> u{};
  feedback_->output(z + n_plant_, y.data(), u.data());
  return u;
}

void PlantCore::derivatives(double t, const double* z, const std::array<double, 2>& u_cmd, double* dz,
                            PlantTruth* truth) const noexcept {
  const double limit = config_.force_limit_n;
  auto sat = [&](double f) { return config_.saturation ? std::clamp(f, -limit, limit) : f; };
  std::array<double, 2> actuator{sat(u_cmd[0]), sat(u_cmd[1])};
  if (config_.actuator_lag) {
    const double tau = config_.actuator_time_constant_s, rate = config_.actuator_rate_limit_n_per_s;
    for (int a = 0; a < 2; ++a) {
      const double slope = (actuator[a] - z[kStates + a]) / tau;
      dz[kStates + a] = rate > 0 ? std::clamp(slope, -rate, rate) : slope;
    }
    actuator = {z[kStates], z[kStates + 1]};
  }
  std::array<double, 2> force = faults_.applied(actuator, t);
  force = {sat(force[0]), sat(force[1])};
  const RoadSample road = road_.at(t);
  const double d[2] = {road.front_m, road.rear_m};
  for (int i = 0; i < kStates; ++i) {
    double s = model_.B(i, 0) * force[0] + model_.B(i, 1) * force[1] + model_.Bd(i, 0) * d[0] +
               model_.Bd(i, 1) * d[1];
    for (int j = 0; j < kStates; ++j) s += model_.A(i, j) * z[j];
    dz[i] = s;
  }
  // Dynamic tyre forces T = kt (zu - zr); with lift-off the tyre cannot pull: T <= static load.
  const double tyre[2] = {model_.params.ktf * (z[4] - d[0]), model_.params.ktr * (z[5] - d[1])};
  const double unsprung[2] = {model_.params.muf, model_.params.mur};
  bool lifted[2] = {false, false};
  if (config_.tyre_liftoff) {
    for (int w = 0; w < 2; ++w) {
      if (tyre[w] > static_load_[w]) {
        lifted[w] = true;
        dz[6 + w] += (tyre[w] - static_load_[w]) / unsprung[w];  // A holds -T/mu; make it -Fs/mu
      }
    }
  }
  if (feedback_) {
    std::array<double, kMeasurements> y{};
    for (int i = 0; i < kMeasurements; ++i) {
      double s = 0;
      for (int j = 0; j < kStates; ++j) s += model_.C1(i, j) * z[j];
      y[i] = s;
    }
    feedback_->derivative(z + n_plant_, y.data(), u_cmd.data(), dz + n_plant_);
  }
  if (truth) {
    truth->t = t;
    std::copy(z, z + kStates, truth->x.begin());
    truth->zs_ddot = dz[1];
    truth->phi_ddot = dz[3];
    truth->defl_f = z[0] - model_.params.a * z[2] - z[4];
    truth->defl_r = z[0] + model_.params.b * z[2] - z[5];
    truth->tire_load_f = lifted[0] ? static_load_[0] : tyre[0];
    truth->tire_load_r = lifted[1] ? static_load_[1] : tyre[1];
    truth->road_f = d[0];
    truth->road_r = d[1];
    truth->u_cmd = u_cmd;
    truth->force = force;
    // The fault's own part: the force beyond what the healthy actuator (lag, limit) applies.
    truth->fault_n = {force[0] - sat(actuator[0]), force[1] - sat(actuator[1])};
    truth->wheel_lifted_f = lifted[0];
    truth->wheel_lifted_r = lifted[1];
  }
}

int PlantCore::rhs(double t, const double* z, double* dz, void* self) noexcept {
  const auto* plant = static_cast<const PlantCore*>(self);
  plant->derivatives(t, z, plant->command_at(z), dz, nullptr);
  return 0;
}

int PlantCore::jacobian(double t, const double* z, double* J, void* self) noexcept {
  // Column-major n x n. Linear part: d(dx)/dx = A, d(dx)/dF = B * effectiveness, lag -1/tau.
  const auto* plant = static_cast<const PlantCore*>(self);
  const int n = plant->n_total_;
  std::fill(J, J + n * n, 0.0);
  const HalfCarModel& m = plant->model_;
  for (int j = 0; j < kStates; ++j)
    for (int i = 0; i < kStates; ++i) J[i + j * n] = m.A(i, j);
  if (plant->config_.tyre_liftoff) {
    const double d[2] = {plant->road_.at(t).front_m, plant->road_.at(t).rear_m};
    const double kt[2] = {m.params.ktf, m.params.ktr};
    const double mu[2] = {m.params.muf, m.params.mur};
    for (int w = 0; w < 2; ++w) {
      if (kt[w] * (z[4 + w] - d[w]) > plant->static_load_[w]) J[(6 + w) + (4 + w) * n] += kt[w] / mu[w];
    }
  }
  if (plant->config_.actuator_lag) {
    const double tau = plant->config_.actuator_time_constant_s;
    for (int a = 0; a < 2; ++a) {
      const double gain = plant->faults_.stuck(a) ? 0.0 : plant->faults_.effectiveness(a);
      for (int i = 0; i < kStates; ++i) J[i + (kStates + a) * n] = m.B(i, a) * gain;
      // Rate-limited (the slope clipped): the lag's slope does not depend on F there.
      const double rate = plant->config_.actuator_rate_limit_n_per_s;
      const std::array<double, 2> u = plant->command_at(z);
      const double limit = plant->config_.force_limit_n;
      const double target = plant->config_.saturation ? std::clamp(u[a], -limit, limit) : u[a];
      const bool clipped = rate > 0 && std::abs((target - z[kStates + a]) / tau) > rate;
      J[(kStates + a) + (kStates + a) * n] = clipped ? 0.0 : -1.0 / tau;
    }
  }
  return 0;
}

int PlantCore::jacobian_dq(double t, const double* z, double* J, void* self) noexcept {
  // Column-major n x n by forward differences. The loop is linear but for saturation, lift-off
  // and faults, so the increment only has to stay well above round-off.
  const auto* plant = static_cast<const PlantCore*>(self);
  const int n = plant->n_total_;
  std::array<double, kMaxStates> zp{}, f0{}, f1{};
  std::copy(z, z + n, zp.begin());
  rhs(t, z, f0.data(), self);
  const double scale = std::sqrt(std::numeric_limits<double>::epsilon());
  for (int j = 0; j < n; ++j) {
    const double h = scale * std::max(std::abs(z[j]), 1e-3);
    zp[j] = z[j] + h;
    rhs(t, zp.data(), f1.data(), self);
    zp[j] = z[j];
    const double step = (z[j] + h) - z[j];  // the increment really applied
    for (int i = 0; i < n; ++i) J[i + j * n] = (f1[i] - f0[i]) / step;
  }
  return 0;
}

void PlantCore::measure() noexcept {
  for (int i = 0; i < kMeasurements; ++i) {
    double s = 0;
    for (int j = 0; j < kStates; ++j) s += model_.C1(i, j) * z_[j];
    if (config_.sensor_noise) s += config_.sensor_noise_std[i] * noise_(noise_rng_);
    y_[i] = s;
  }
}

PlantTruth PlantCore::truth_now(const std::array<double, 2>& u_cmd) const noexcept {
  PlantTruth truth;
  std::array<double, kMaxStates> dz{};
  derivatives(t_, z_.data(), feedback_ ? command_at(z_.data()) : u_cmd, dz.data(), &truth);
  return truth;
}

std::array<double, 2> PlantCore::actuator_now(bool continuous) const noexcept {
  if (config_.actuator_lag) return {z_[kStates], z_[kStates + 1]};
  const auto u = continuous ? command_at(z_.data()) : u_held_;
  const double limit = config_.force_limit_n;
  return config_.saturation ? std::array<double, 2>{std::clamp(u[0], -limit, limit), std::clamp(u[1], -limit, limit)} : u;
}

// Time comparisons use kTimeToleranceS: an event or breakpoint that close to the current time
// is applied now, one that close to t1 is left to the next step (which applies it at its
// start), so no interval shorter than the tolerance is ever handed to the integrator.
double PlantCore::next_restart(double t, double t1) const noexcept {
  constexpr double tol = kTimeToleranceS;
  double t_next = t1;
  const double fault_t = faults_.next_event_time();
  if (fault_t > t + tol && fault_t < t_next - tol) t_next = fault_t;
  for (double b : road_.breakpoints()) {
    if (b > t + tol && b < t_next - tol) t_next = b;
  }
  return t_next;
}

bool PlantCore::plant_jumps_at(double t) const noexcept {
  constexpr double tol = kTimeToleranceS;
  if (faults_.next_event_time() <= t + tol) return true;
  for (double b : road_.breakpoints()) {
    if (std::abs(b - t) <= tol) return true;
  }
  return std::abs(road_.next_kink_after(t - 2 * tol, tol) - t) <= tol;
}

int PlantCore::integrate(double t0, double t1, bool continuous, bool restart) noexcept {
  // Restart at t0 (the held command jumps here) and at every discontinuity inside the step.
  constexpr double tol = kTimeToleranceS;
  faults_.advance_to(t0 + tol, actuator_now(continuous));
  if (exact_) {
    integrate_exact(t0, t1);
    return 0;
  }
  int flag = restart || std::abs(ode_->time() - t0) > tol ? ode_->reset(t0, z_.data()) : 0;
  if (flag < 0) return flag;
  double t = t0;
  while (t < t1) {
    const double t_next = next_restart(t, t1);
    flag = ode_->advance(t_next, z_.data());
    if (flag < 0) return flag;
    t = t_next;
    if (t < t1) {
      faults_.advance_to(t + tol, actuator_now(continuous));
      flag = ode_->reset(t, z_.data());
      if (flag < 0) return flag;
    }
  }
  return 0;
}

void PlantCore::integrate_exact(double t0, double t1) noexcept {
  constexpr double tol = kTimeToleranceS;
  double t = t0;
  while (t < t1) {
    double t_next = next_restart(t, t1);
    const double kink = road_.next_kink_after(t, tol);
    if (kink < t_next - tol) t_next = kink;
    exact_piece(t, t_next);
    t = t_next;
    if (t < t1) faults_.advance_to(t + tol, actuator_now(false));
  }
}

ExactIntegrator::InputVector PlantCore::exact_input(double t) const noexcept {
  const RoadSample road = road_.at(t);
  ExactIntegrator::InputVector w(config_.actuator_lag ? 6 : 4);
  if (config_.actuator_lag) {
    const std::array<double, 2> offset = faults_.applied({0, 0}, t);  // offset, or the stuck force
    w << offset[0], offset[1], road.front_m, road.rear_m, u_held_[0], u_held_[1];
  } else {
    const std::array<double, 2> force = faults_.applied(u_held_, t);
    w << force[0], force[1], road.front_m, road.rear_m;
  }
  return w;
}

void PlantCore::set_exact_system() noexcept {
  // The matrices depend on the fault state only with the actuator lag (its gains stand in A).
  ExactIntegrator::Key gain{1.0, 1.0};
  if (config_.actuator_lag) {
    for (int a = 0; a < 2; ++a) gain[a] = faults_.stuck(a) ? 0.0 : faults_.effectiveness(a);
  }
  if (exact_->has_system() && exact_->key() == gain) return;
  const int n = n_plant_;
  ExactIntegrator::StateMatrix Ac = ExactIntegrator::StateMatrix::Zero(n, n);
  ExactIntegrator::InputMatrix Bc = ExactIntegrator::InputMatrix::Zero(n, config_.actuator_lag ? 6 : 4);
  Ac.topLeftCorner(kStates, kStates) = model_.A;
  Bc.block(0, 2, kStates, 2) = model_.Bd;
  if (config_.actuator_lag) {
    const double tau = config_.actuator_time_constant_s;
    for (int a = 0; a < 2; ++a) {
      Ac.block(0, kStates + a, kStates, 1) = model_.B.col(a) * gain[a];
      Ac(kStates + a, kStates + a) = -1.0 / tau;
      Bc(kStates + a, 4 + a) = 1.0 / tau;
    }
  }
  Bc.block(0, 0, kStates, 2) = model_.B;  // the applied force, or the offset added to the lag's
  exact_->set_system(gain, Ac, Bc);
}

void PlantCore::exact_piece(double t, double te) noexcept {
  // w affine through its values at the Gauss-Legendre points s_a, s_b of [t, te], extended to
  // the ends: w0 = w(s_a) - s_a/(s_b - s_a) (w(s_b) - w(s_a)), w1 = w0 + h/(s_b - s_a) (...).
  const double h = te - t;
  const double off = 0.5 / std::sqrt(3.0);
  const double sa = h * (0.5 - off), sb = h * (0.5 + off);
  const ExactIntegrator::InputVector wa = exact_input(t + sa), wb = exact_input(t + sb);
  const ExactIntegrator::InputVector slope = (wb - wa) / (sb - sa);
  const ExactIntegrator::InputVector w0 = wa - sa * slope;
  const ExactIntegrator::InputVector w1 = w0 + h * slope;
  set_exact_system();
  ExactIntegrator::Vector z = Eigen::Map<const Eigen::VectorXd>(z_.data(), n_plant_);
  exact_->advance(h, te, w0, w1, z);
  std::copy(z.data(), z.data() + n_plant_, z_.begin());
}

Status PlantCore::step(const std::array<double, 2>& u_cmd, double t0, double t1) noexcept {
  if (feedback_) return Status::InvalidInterval("sampled step on a plant with continuous feedback");
  if (!(t1 - t0 > kTimeToleranceS)) return Status::InvalidInterval("step interval is empty, reversed or shorter than the time tolerance");
  if (!std::isfinite(u_cmd[0]) || !std::isfinite(u_cmd[1])) return Status::InvalidInput("command is not finite");
  u_held_ = u_cmd;
  t_ = t0;
  {
    // Truth at t0 after processing events due at t0.
    std::array<double, 2> act = u_cmd;
    if (config_.actuator_lag) act = {z_[kStates], z_[kStates + 1]};
    faults_.advance_to(t0 + kTimeToleranceS, act);
    std::array<double, kMaxStates> dz{};
    derivatives(t0, z_.data(), u_cmd, dz.data(), &truth_);
  }
  const int flag = integrate(t0, t1, false);
  if (flag < 0) return Status::IntegrationFailed(flag, cvode_failure_text(flag));
  t_ = t1;
  measure();
  return Status::Ok();
}

Status PlantCore::step_continuous(double t0, double t1, bool restart) noexcept {
  if (!feedback_) return Status::InvalidInterval("continuous step on a plant without feedback");
  if (!(t1 - t0 > kTimeToleranceS)) return Status::InvalidInterval("step interval is empty, reversed or shorter than the time tolerance");
  t_ = t0;
  restart = restart || plant_jumps_at(t0);  // before the fault events at t0 are applied
  faults_.advance_to(t0 + kTimeToleranceS, command_at(z_.data()));
  truth_ = truth_now({0, 0});
  const int flag = integrate(t0, t1, true, restart);
  if (flag < 0) return Status::IntegrationFailed(flag, cvode_failure_text(flag));
  t_ = t1;
  measure();
  return Status::Ok();
}

}  // namespace aftc
