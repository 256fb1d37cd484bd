// Plant core: the half-car integrated by SUNDIALS CVODE (BDF, dense direct solver; the default
// and the reference) or by the exact discretization of the linear plant (exact_integrator.hpp),
// driven by a road profile and actuator faults. Pure (no DDS, no clock): time is passed in.
//
//   step(u_cmd, t0, t1): the command [N] is held over [t0, t1]; the integrator restarts at t0
//   and at every road breakpoint or fault event inside the step (discontinuities of the input).
//   After step(), measurement() is y(t1) = [zs' m/s, phi' rad/s, defl_f m, defl_r m] (+ optional
//   seeded Gaussian sensor noise) and truth() describes t0 with the force applied from t0 on.
//
// Optional realism (all off by default, so that the plant is exactly the paper's linear model):
//   saturation   |applied force| <= force_limit_n (the actuator's physical limit)
//   actuator lag F' = (sat(u_cmd) - F)/tau: the actuator force follows the command; with a rate
//                limit r > 0, |F'| <= r (the lag's slope clipped)
//   tyre lift-off the tyre cannot pull: dynamic tyre force ktf (zuf - zrf) <= static wheel load
// Force path: u_cmd -> saturate -> [lag] -> fault (effectiveness, offset, stuck) -> saturate.
//
// Integrator exact: the plant is linear between restarts (no saturation, no lift-off: refused at
// configuration), its input w = [applied force, road] (with actuator lag: [fault offset or stuck
// force, road, command], the lag and the actuator gains in the matrices) is affine between
// restarts: held command, fault offsets that are ramps, the random and csv roads interpolated
// linearly. The step is split at fault events, road breakpoints and every kink of the road's
// interpolation (RoadProfile::next_kink_after), and each piece is advanced by the exact
// discretization with w the line through its values at the piece's two Gauss-Legendre points
// (never at its ends, where an input may jump). Exact for affine inputs; for the bump's cosine
// the 2-point rule leaves an error of order h^4.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "aftc/runtime/fault_schedule.hpp"
#include "aftc/config/config_error.hpp"
#include "aftc/model/halfcar_model.hpp"
#include "aftc/runtime/exact_integrator.hpp"
#include "aftc/runtime/ode_integrator.hpp"
#include "aftc/runtime/road.hpp"
#include "aftc/runtime/status.hpp"

namespace aftc {

/// Two times closer than this are the same time for the plant [s]: fault events, road
/// breakpoints and step ends (double rounding puts e.g. a bump's end 2e-16 s before a step end).
constexpr double kTimeToleranceS = 1e-9;

enum class PlantIntegrator { Cvode, Exact };

struct PlantConfig {
  PlantIntegrator integrator = PlantIntegrator::Cvode;
  OdeTolerances tolerances;  ///< CVODE's
  bool saturation = false;
  double force_limit_n = 3000.0;
  bool actuator_lag = false;
  double actuator_time_constant_s = 0.01;
  /// |F'| <= this with the actuator lag [N/s]; 0: no rate limit (needs actuator_lag).
  double actuator_rate_limit_n_per_s = 0.0;
  bool tyre_liftoff = false;
  double gravity_m_s2 = 9.81;
  bool sensor_noise = false;
  /// Standard deviations of the noise on y [m/s, rad/s, m, m].
  std::array<double, 4> sensor_noise_std{1e-3, 1e-3, 1e-4, 1e-4};
  std::uint64_t sensor_noise_seed = 1;
};

/// Checks the plant's settings (tolerances, limits, time constant, noise; integrator exact only
/// with a linear plant: no saturation, no tyre lift-off).
/// @throws InvalidSetting naming the first field (as in a scenario's plant section) that is wrong.
void validate_plant_config(const PlantConfig& c);

const char* to_string(PlantIntegrator i) noexcept;

/// What really happens at time t (for monitoring, recording and metrics).
struct PlantTruth {
  double t = 0;
  std::array<double, kStates> x{};   ///< state (see halfcar_model.hpp)
  double zs_ddot = 0;                ///< body heave acceleration [m/s^2]
  double phi_ddot = 0;               ///< body pitch acceleration [rad/s^2]
  double defl_f = 0, defl_r = 0;     ///< suspension deflections zsf - zuf, zsr - zur [m]
  double tire_load_f = 0, tire_load_r = 0;  ///< dynamic tyre loads ktf (zuf - zrf) [N]
  double road_f = 0, road_r = 0;     ///< road heights [m]
  std::array<double, 2> u_cmd{};     ///< commanded forces [N]
  std::array<double, 2> force{};     ///< applied actuator forces [N]
  /// Equivalent additive fault: force - the healthy actuator's force (the lagged, limited
  /// command; u_cmd for the ideal actuator) [N]. The lag and the limit are no fault.
  std::array<double, 2> fault_n{};
  bool wheel_lifted_f = false, wheel_lifted_r = false;
};

/// Continuous-time feedback integrated together with the plant (aftc-sim "continuous" mode):
/// extra states xf with  xf' = derivative(xf, y, u)  and command  u = output(xf, y).
class ContinuousFeedback {
 public:
  virtual ~ContinuousFeedback() = default;
  virtual int states() const noexcept = 0;
  virtual void output(const double* xf, const double* y, double* u_cmd) const noexcept = 0;
  virtual void derivative(const double* xf, const double* y, const double* u_cmd,
                          double* dxf) const noexcept = 0;
};

class PlantCore {
 public:
  /// `feedback` (optional, not owned, must outlive the core) selects the continuous mode (CVODE
  /// only). Throws std::invalid_argument on an invalid config or fault schedule, InvalidSetting
  /// (field integrator) for integrator exact with feedback.
  PlantCore(const HalfCarModel& model, const PlantConfig& config, const RoadProfile& road,
            std::vector<FaultEvent> faults, ContinuousFeedback* feedback = nullptr);
  ~PlantCore();
  PlantCore(const PlantCore&) = delete;
  PlantCore& operator=(const PlantCore&) = delete;

  /// Zero state (static equilibrium) at time t0; resets the feedback states to zero too.
  void reset(double t0);

  /// Sampled mode: applies u_cmd over [t0, t1]. Returns ok, InvalidInterval (t1 <= t0, or a
  /// plant with feedback), InvalidInput (command not finite) or IntegrationFailed with CVODE's
  /// flag (the state is then left at the last good time). noexcept: the real-time path returns
  /// status.
  Status step(const std::array<double, 2>& u_cmd, double t0, double t1) noexcept;

  /// Continuous mode (feedback given): integrates plant and feedback together over [t0, t1].
  /// restart: the feedback's right-hand side jumps at t0 (its settings changed), so CVODE
  /// restarts there; with false it goes on from the last step's end, t0, unless a fault event
  /// or road breakpoint falls at t0 (the sampled mode restarts every step: its command jumps).
  /// Returns as step() does.
  Status step_continuous(double t0, double t1, bool restart = true) noexcept;

  /// y at the current time (after the last step), with sensor noise if configured.
  const std::array<double, kMeasurements>& measurement() const noexcept { return y_; }
  /// Truth at the start of the last step (t0) with the force applied from t0.
  const PlantTruth& truth() const noexcept { return truth_; }
  /// Truth evaluated now for a given command (without stepping): for the first sample.
  PlantTruth truth_now(const std::array<double, 2>& u_cmd) const noexcept;

  double time() const noexcept { return t_; }
  ActuatorFaults& faults() noexcept { return faults_; }
  const ActuatorFaults& faults() const noexcept { return faults_; }
  const double* feedback_state() const noexcept;
  long integrator_steps() const noexcept;

 private:
  static int rhs(double t, const double* z, double* dz, void* self) noexcept;
  static int jacobian(double t, const double* z, double* J, void* self) noexcept;
  /// Continuous mode: difference quotients of rhs() (no allocation).
  static int jacobian_dq(double t, const double* z, double* J, void* self) noexcept;
  void derivatives(double t, const double* z, const std::array<double, 2>& u_cmd, double* dz,
                   PlantTruth* truth) const noexcept;
  std::array<double, 2> command_at(const double* z) const noexcept;
  int integrate(double t0, double t1, bool continuous, bool restart = true) noexcept;
  /// A fault event not yet applied at t, a road breakpoint or a kink of the road's interpolation
  /// at t (a random road's grid point, a track's row): the plant's right-hand side or its slope
  /// jumps there.
  bool plant_jumps_at(double t) const noexcept;
  /// The next restart after t, at most t1: a fault event or road breakpoint.
  double next_restart(double t, double t1) const noexcept;
  std::array<double, 2> actuator_now(bool continuous) const noexcept;
  void integrate_exact(double t0, double t1) noexcept;
  void exact_piece(double t, double te) noexcept;
  void set_exact_system() noexcept;
  ExactIntegrator::InputVector exact_input(double t) const noexcept;
  void measure() noexcept;

  static constexpr int kMaxStates = 64;  // plant + lag + feedback, for scratch arrays
  HalfCarModel model_;
  PlantConfig config_;
  const RoadProfile& road_;
  ActuatorFaults faults_;
  ContinuousFeedback* feedback_ = nullptr;
  int n_plant_ = kStates;  // + 2 with actuator lag
  int n_total_ = kStates;
  std::array<double, 2> static_load_{0, 0};
  std::unique_ptr<OdeIntegrator> ode_;      // integrator cvode
  std::unique_ptr<ExactIntegrator> exact_;  // integrator exact
  std::vector<double> z_;
  std::array<double, 2> u_held_{0, 0};
  double t_ = 0;
  std::array<double, kMeasurements> y_{};
  PlantTruth truth_;
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace aftc
