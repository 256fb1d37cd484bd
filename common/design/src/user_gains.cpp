#include "aftc/design/user_gains.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "aftc/config/config_error.hpp"
#include "aftc/design/anti_windup.hpp"
#include "aftc/config/yaml_fields.hpp"
#include "aftc/model/sampled_gains.hpp"
#include "matrix_yaml.hpp"

namespace aftc {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// Cc of a static controller may be written [] (as Octave writes an empty matrix) or [[], []].
Matrix read_output_matrix(const YamlMap& root, Eigen::Index n) {
  if (n == 0 && matrix_rows(root, "Cc") == 0) return Matrix::Zero(kInputs, 0);
  return read_matrix(root, "Cc", kInputs, n);
}

void write_text(const std::string& text, const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw ConfigError(path, "<file>", "", "cannot write file");
  out << text;
  out.flush();
  if (!out) throw ConfigError(path, "<file>", "", "write failed");
}

}  // namespace

UserController read_controller_file(const std::string& path) {
  const YamlMap root(load_yaml_file(path), path, "");
  root.reject_unknown({"description", "time", "rate_hz", "Ac", "Bc", "Cc", "Dc"});
  if (!root.has("time")) root.fail("time", "", "missing (continuous or discrete)");
  std::string time;
  root.read("time", time, {"continuous", "discrete"});
  const bool discrete = time == "discrete";
  double rate_hz = 0;
  if (discrete) {
    if (!root.has("rate_hz")) root.fail("rate_hz", "", "missing (the rate of a discrete controller) [Hz]");
    root.read("rate_hz", rate_hz, [](double r) { return r > 0 && r <= 1e6; }, "must be in (0, 1e6] Hz");
  } else if (root.has("rate_hz")) {
    root.fail("rate_hz", yaml_text(root.node()["rate_hz"]), "only for time: discrete");
  }
  const Eigen::Index n = matrix_rows(root, "Ac");
  const Matrix A = read_matrix(root, "Ac", n, n);
  const Matrix B = read_matrix(root, "Bc", n, kMeasurements);
  const Matrix C = read_output_matrix(root, n);
  const Matrix D = read_matrix(root, "Dc", kInputs, kMeasurements);
  UserController u;
  if (discrete) {
    u.discrete = DiscreteController{rate_hz, A, B, C, D};
  } else {
    u.K = Controller{A, B, C, D};
  }
  return u;
}

Matrix read_observer_file(const std::string& path) {
  const YamlMap root(load_yaml_file(path), path, "");
  root.reject_unknown({"description", "L"});
  return read_matrix(root, "L", kAugmentedStates, kMeasurements);
}

void write_controller_file(const LoopGains& gains, const std::string& path) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("aftc controller: u = [uf, ur] N from y = [zs', phi', defl_f, defl_r] (docs/own_gains.md)");
  out << YAML::BeginMap;
  const DiscreteController* d = gains.K_discrete.given() ? &gains.K_discrete : nullptr;
  out << YAML::Key << "time" << YAML::Value << (d ? "discrete" : "continuous");
  if (d) out << YAML::Key << "rate_hz" << YAML::Value << d->rate_hz;
  const std::pair<const char*, const Matrix*> matrices[] = {{"Ac", d ? &d->Ad : &gains.K.Ac},
                                                            {"Bc", d ? &d->Bd : &gains.K.Bc},
                                                            {"Cc", d ? &d->Cd : &gains.K.Cc},
                                                            {"Dc", d ? &d->Dd : &gains.K.Dc}};
  for (const auto& [key, m] : matrices) {
    out << YAML::Key << key << YAML::Value;
    emit_matrix(out, *m);
  }
  out << YAML::EndMap;
  write_text(std::string(out.c_str()) + "\n", path);
}

void write_observer_file(const Matrix& L, const std::string& path) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("aftc observer gain L (10 x 4, augmented state of docs/MODEL.md)");
  out << YAML::BeginMap << YAML::Key << "L" << YAML::Value;
  emit_matrix(out, L);
  out << YAML::EndMap;
  write_text(std::string(out.c_str()) + "\n", path);
}

namespace {

/// The continuous Controller I of `u` (for a discrete one: its continuous equivalent).
void set_controller(DesignResult& r, const UserController& u, const UserFiles& files, double rate_hz) {
  if (!u.discrete.given()) {
    r.K = u.K;
    return;
  }
  const DiscreteController& d = u.discrete;
  if (d.rate_hz != rate_hz) {
    throw ConfigError(files.controller, "rate_hz", number(d.rate_hz),
                      "a discrete controller runs only at its rate, and the loop rate of the gains is " +
                          number(rate_hz) + " Hz (aftc-design --rate)");
  }
  try {
    const StateSpace c = continuous_equivalent_zoh(DiscreteStateSpace{d.Ad, d.Bd, d.Cd, d.Dd, 1.0 / d.rate_hz});
    r.K = Controller{c.A, c.B, c.C, c.D};
  } catch (const std::domain_error& e) {
    throw ConfigError(files.controller, "Ac", "", e.what());
  }
  r.K_discrete = d;
}

/// Stability of both loops, continuous and sampled at rate_hz, refused with the figures.
void check_stability(const DesignResult& r, const UserFiles& files, double rate_hz) {
  const HalfCarModel model = build_halfcar_model(r.config);
  const PoleSummary loop = vehicle_controller_loop_poles(model, r.K);
  const SampledFigures s = sampled_figures(r, rate_hz);
  const std::string figures = "(continuous: max Re(eig) = " + number(loop.max_real) + " rad/s; sampled at " +
                              number(rate_hz) + " Hz: spectral radius " + number(s.controller_loop_spectral_radius) + ")";
  if (!(loop.max_real < 0)) {
    throw ConfigError(files.controller, "Ac, Bc, Cc, Dc", "max Re(eig) = " + number(loop.max_real) + " rad/s",
                      "the loop of the vehicle and this controller is unstable " + figures);
  }
  if (!(s.controller_loop_spectral_radius < 1)) {
    throw ConfigError(files.controller, "Ac, Bc, Cc, Dc", "spectral radius = " + number(s.controller_loop_spectral_radius),
                      "the loop of the vehicle and this controller is unstable sampled at the loop rate " + figures);
  }
  const AugmentedFaultModel aug = build_augmented_fault_model(model, r.M);
  const double abscissa = spectral_abscissa(observer_error_system(aug, r.L, r.config.design.observer.eps_obs).A);
  const std::string obs = files.observer.empty() ? "<built-in observer>" : files.observer;
  if (!(abscissa < 0) || !(s.observer_spectral_radius < 1)) {
    throw ConfigError(obs, "L", "max Re(eig) = " + number(abscissa) + " rad/s",
                      "the observer error system is unstable (sampled at " + number(rate_hz) +
                          " Hz: spectral radius " + number(s.observer_spectral_radius) + ")");
  }
}

}  // namespace

DesignResult user_design(const VehicleConfig& config, const UserController& K, const std::optional<Matrix>& L,
                         const UserFiles& files, double rate_hz) {
  validate(config, "<design config>");
  DesignResult r;
  r.config = config;
  r.config.design.controller.method = ControllerMethod::User;
  r.M = config.design.fault_gain_n * Matrix::Identity(kInputs, kFaults);
  set_controller(r, K, files, rate_hz);
  if (r.K.Ac.rows() > 0) {
    try {
      r.K_conditioning = design_anti_windup(r.K).Lc;
    } catch (const DesignError& e) {
      throw ConfigError(files.controller, "Ac, Cc", "", std::string("no anti-windup conditioning: ") + e.what());
    }
  }
  if (L) {
    r.L = *L;
    r.config.design.observer.method = ObserverMethod::User;
  } else {
    const HalfCarModel model = build_halfcar_model(config.vehicle);
    r.L = synthesize_observer(build_augmented_fault_model(model, r.M), config.design.observer).L;
  }
  r.observer_method = r.config.design.observer.method;
  check_stability(r, files, rate_hz);
  try {
    verify_design(r);
  } catch (const DesignError& e) {
    throw ConfigError(files.controller, "Ac, Bc, Cc, Dc", "", std::string("verification failed: ") + e.what());
  }
  return r;
}

}  // namespace aftc
