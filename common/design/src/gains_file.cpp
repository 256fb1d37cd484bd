#include "aftc/design/gains_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "aftc/config/config_error.hpp"
#include "aftc/design/anti_windup.hpp"
#include "aftc/config/yaml_fields.hpp"
#include "gains_preview.hpp"
#include "matrix_yaml.hpp"
#include "aftc/model/sampled_gains.hpp"

namespace aftc {

namespace {

constexpr const char* kFormat = "aftc-gains";
constexpr int kVersion = 1;

nlohmann::ordered_json poles_json(const PoleSummary& p) {
  return {{"max_real", p.max_real}, {"min_real", p.min_real}, {"max_modulus", p.max_modulus},
          {"min_modulus", p.min_modulus}};
}

nlohmann::ordered_json iso_json(const IsoDesignConfig& i) {
  return {{"comfort_ref_m_s2", i.comfort_ref_m_s2},
          {"pitch_arm_m", i.pitch_arm_m},
          {"force_ref_n", i.force_ref_n},
          {"deflection_ref_m", i.deflection_ref_m},
          {"tyre_load_ref_n", i.tyre_load_ref_n},
          {"variance_constraints", i.variance_constraints},
          {"constraint_speeds_m_s", i.constraint_speeds_m_s},
          {"max_deflection_vs_passive", i.max_deflection_vs_passive},
          {"max_tyre_load_vs_passive", i.max_tyre_load_vs_passive},
          {"load_corner_hz", i.load_corner_hz},
          {"load_rms_n", i.load_rms_n},
          {"rattle_space_m", i.rattle_space_m},
          {"road_gq_m3", i.road_gq_m3},
          {"road_speed_m_s", i.road_speed_m_s},
          {"sensor_noise_density", i.sensor_noise_density}};
}

/// The controller and observer as the cores run them at rate_hz (sampled_gains.hpp).
nlohmann::ordered_json sampled_json(const DesignResult& d, double rate_hz) {
  const DiscreteStateSpace k = sampled_controller(d, rate_hz);
  const DiscreteStateSpace o = sampled_observer(d, rate_hz);
  return {{"rate_hz", rate_hz},
          {"controller", {{"Ad", matrix_json(k.Ad)}, {"Bd", matrix_json(k.Bd)}, {"Cd", matrix_json(k.C)},
                          {"Dd", matrix_json(k.D)}}},
          {"observer", {{"Ad", matrix_json(o.Ad)}, {"Bd", matrix_json(o.Bd)}, {"Ce", matrix_json(o.C)}}}};
}

nlohmann::ordered_json to_json(const DesignResult& d, double rate_hz) {
  const VehicleParams& v = d.config.vehicle;
  const DesignConfig& c = d.config.design;
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["vehicle"] = {{"ms", v.ms},   {"muf", v.muf}, {"mur", v.mur}, {"Iy", v.Iy},
                  {"kf", v.kf},   {"kr", v.kr},   {"ktf", v.ktf}, {"ktr", v.ktr},
                  {"cf", v.cf},   {"cr", v.cr},   {"a", v.a},     {"b", v.b}};
  const ActuatorParams& act = d.config.actuator;
  j["actuator"] = {{"time_constant_s", act.time_constant_s},
                   {"force_limit_n", act.force_limit_n},
                   {"rate_limit_n_per_s", act.rate_limit_n_per_s}};
  j["design"] = {
      {"fault_gain_n", c.fault_gain_n},
      {"controller",
       {{"method", to_string(c.controller.method)},
        {"Sz", c.controller.Sz}, {"Sw", c.controller.Sw}, {"eps_reg", c.controller.eps_reg},
        {"gamma_backoff", c.controller.gamma_backoff},
        {"bisection_rel_tol", c.controller.bisection_rel_tol},
        {"single_actuator_pitch_weight", c.controller.single_actuator_pitch_weight},
        {"single_actuator_force_ref_n", c.controller.single_actuator_force_ref_n},
        {"iso", iso_json(c.controller.iso)}}},
      {"observer",
       {{"method", to_string(c.observer.method)}, {"beta", c.observer.beta},
        {"eps_obs", c.observer.eps_obs}, {"lmi_gain_weight", c.observer.lmi_gain_weight}}},
      {"preview", preview_config_json(c.preview)}};
  j["controller"] = {{"order", d.K.Ac.rows()}};
  if (d.K_discrete.given()) {  // given in discrete time: sampled.controller is it, Ac..Dc its continuous equivalent
    j["controller"]["time"] = "discrete";
    j["controller"]["rate_hz"] = d.K_discrete.rate_hz;
  }
  j["controller"].update({{"Ac", matrix_json(d.K.Ac)}, {"Bc", matrix_json(d.K.Bc)},
                          {"Cc", matrix_json(d.K.Cc)}, {"Dc", matrix_json(d.K.Dc)}});
  if (d.K_conditioning.size() > 0) j["controller"]["Lc"] = matrix_json(d.K_conditioning);
  j["observer"] = {{"L", matrix_json(d.L)}, {"M", matrix_json(d.M)}};
  for (int i = 0; i < 2; ++i) {
    if (!d.has_single_actuator(i)) continue;
    const Controller& k = d.single_actuator[i];
    nlohmann::ordered_json& s = j["single_actuator"][i == 0 ? "front" : "rear"];
    if (d.single_actuator_comfort) {
      s = {{"method", "iso_h2"}, {"h2_cost", d.single_actuator_synthesized[i]}, {"h2_cost_verified", d.single_actuator_verified[i]}};
    } else {
      s = {{"method", "paper_hinf"}, {"gamma", d.single_actuator_synthesized[i]}, {"norm_verified", d.single_actuator_verified[i]}};
    }
    s.update({{"Ac", matrix_json(k.Ac)}, {"Bc", matrix_json(k.Bc)}, {"Cc", matrix_json(k.Cc)}, {"Dc", matrix_json(k.Dc)}});
  }
  if (d.preview.given()) j["preview"] = preview_json(d);
  j["sampled"] = sampled_json(d, rate_hz);
  j["verified"] = {{"gamma_opt", d.gamma_opt},
                   {"gamma", d.gamma},
                   {"hinf_norm_verified", d.hinf_norm_verified},
                   {"hinf_norm_sweep", d.hinf_norm_sweep},
                   {"hinf_peak_frequency_rad_s", d.hinf_peak_frequency_rad_s},
                   {"passive_norm", d.passive_norm},
                   {"h2_cost", d.h2_cost},
                   {"h2_cost_optimal", d.h2_cost_optimal},
                   {"h2_cost_road", d.h2_cost_road},
                   {"passive_h2_cost", d.passive_h2_cost},
                   {"beta", d.beta},
                   {"observer_norm_verified", d.observer_norm_verified},
                   {"observer_norm_sweep", d.observer_norm_sweep},
                   {"closed_loop_stable", d.closed_loop_stable},
                   {"controller_loop_poles", poles_json(d.controller_loop_poles)},
                   {"observer_poles", poles_json(d.observer_poles)}};
  return j;
}

void emit_yaml(YAML::Emitter& out, const nlohmann::ordered_json& j, bool flow) {
  if (j.is_object()) {
    out << YAML::BeginMap;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out << YAML::Key << it.key() << YAML::Value;
      // Matrix rows and short lists in flow style.
      const bool row_list = it.value().is_array();
      emit_yaml(out, it.value(), row_list);
    }
    out << YAML::EndMap;
  } else if (j.is_array()) {
    const bool nested = !j.empty() && j.front().is_array();
    if (flow && !nested) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto& e : j) emit_yaml(out, e, true);
    out << YAML::EndSeq;
  } else if (j.is_boolean()) {
    out << j.get<bool>();
  } else if (j.is_number_integer()) {
    out << j.get<long long>();
  } else if (j.is_number()) {
    out << j.get<double>();
  } else {
    out << j.get<std::string>();
  }
}

bool is_json_path(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

/// Reads `key` of `parent` and refuses it unless it equals `expected` (the exact ZOH of the
/// continuous gains) within 1e-12 of the matrix's largest entry.
void check_sampled_matrix(const YamlMap& parent, const std::string& key, const Matrix& expected, double rate_hz) {
  const Matrix m = read_matrix(parent, key, expected.rows(), expected.cols());
  const double tol = expected.size() > 0 ? 1e-12 * expected.cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index k = 0; k < m.cols(); ++k) {
      if (std::abs(m(i, k) - expected(i, k)) <= tol) continue;
      std::ostringstream value, want;
      value.precision(17);
      want.precision(17);
      value << m(i, k);
      want << expected(i, k) << " at " << rate_hz << " Hz";
      parent.fail(key + "[" + std::to_string(i) + "][" + std::to_string(k) + "]", value.str(),
                  "differs from the exact ZOH of the continuous gains (expected " + want.str() + ")");
    }
  }
}

/// The `sampled` section: present, its rate valid, every matrix the exact ZOH of the continuous
/// controller and observer at that rate. Returns the rate.
double read_sampled(const YamlMap& root, const DesignResult& d) {
  if (!root.has("sampled")) root.fail("sampled", "", "missing (the controller and observer sampled at the loop rate)");
  const YamlMap s = root.map("sampled");
  if (!s.has("rate_hz")) s.fail("rate_hz", "", "missing");
  double rate_hz = 0;
  s.read("rate_hz", rate_hz, [](double r) { return r > 0 && r <= 1e6; }, "must be in (0, 1e6] Hz");
  if (d.K_discrete.given() && rate_hz != d.K_discrete.rate_hz) {
    s.fail("rate_hz", yaml_text(s.node()["rate_hz"]),
           "differs from controller.rate_hz = " + yaml_text(root.map("controller").node()["rate_hz"]) +
               " (a discrete Controller I runs only at its rate)");
  }
  const DiscreteStateSpace k = sampled_controller(d, rate_hz);
  const DiscreteStateSpace o = sampled_observer(d, rate_hz);
  const YamlMap sk = s.map("controller"), so = s.map("observer");
  check_sampled_matrix(sk, "Ad", k.Ad, rate_hz);
  check_sampled_matrix(sk, "Bd", k.Bd, rate_hz);
  check_sampled_matrix(sk, "Cd", k.C, rate_hz);
  check_sampled_matrix(sk, "Dd", k.D, rate_hz);
  check_sampled_matrix(so, "Ad", o.Ad, rate_hz);
  check_sampled_matrix(so, "Bd", o.Bd, rate_hz);
  check_sampled_matrix(so, "Ce", o.C, rate_hz);
  return rate_hz;
}

/// controller.time: discrete (a user's controller given in discrete time): its matrices are
/// sampled.controller, read as they are; Ac..Dc must be their continuous equivalent.
void read_discrete_controller(const YamlMap& root, const YamlMap& k, DesignResult& d) {
  std::string time = "continuous";
  k.read("time", time, {"continuous", "discrete"});
  if (time != "discrete") return;
  DiscreteController kd;
  k.read("rate_hz", kd.rate_hz, [](double r) { return r > 0 && r <= 1e6; }, "must be in (0, 1e6] Hz");
  if (!k.has("rate_hz")) k.fail("rate_hz", "", "missing (the rate of the discrete controller)");
  const YamlMap sk = root.map("sampled").map("controller");
  const Eigen::Index n = d.K.Ac.rows();
  kd.Ad = read_matrix(sk, "Ad", n, n);
  kd.Bd = read_matrix(sk, "Bd", n, kMeasurements);
  kd.Cd = read_matrix(sk, "Cd", kInputs, n);
  kd.Dd = read_matrix(sk, "Dd", kInputs, kMeasurements);
  StateSpace c;
  try {
    c = continuous_equivalent_zoh(DiscreteStateSpace{kd.Ad, kd.Bd, kd.Cd, kd.Dd, 1.0 / kd.rate_hz});
  } catch (const std::domain_error& e) {
    sk.fail("Ad", "", e.what());
  }
  for (const auto& [key, stored, expected] : {std::tuple{"Ac", &d.K.Ac, &c.A}, {"Bc", &d.K.Bc, &c.B},
                                              {"Cc", &d.K.Cc, &c.C}, {"Dc", &d.K.Dc, &c.D}}) {
    if (stored->size() == 0) continue;
    if (!expected->allFinite()) sk.fail("Ad", "", "has no finite continuous equivalent (matrix logarithm)");
    const double tol = 1e-9 * std::max(1.0, expected->cwiseAbs().maxCoeff());
    if ((*stored - *expected).cwiseAbs().maxCoeff() > tol) {
      k.fail(key, "", "is not the continuous equivalent (inverse ZOH) of sampled.controller");
    }
  }
  d.K_discrete = kd;
}

VehicleConfig read_design_config(const YamlMap& root) {
  // The vehicle/design sections use exactly the layout of vehicle.yaml.
  VehicleConfig c;
  const YamlMap v = root.map("vehicle");
  VehicleParams& p = c.vehicle;
  for (auto [key, ref] : std::initializer_list<std::pair<const char*, double*>>{
           {"ms", &p.ms}, {"muf", &p.muf}, {"mur", &p.mur}, {"Iy", &p.Iy}, {"kf", &p.kf},
           {"kr", &p.kr}, {"ktf", &p.ktf}, {"ktr", &p.ktr}, {"cf", &p.cf}, {"cr", &p.cr},
           {"a", &p.a}, {"b", &p.b}}) {
    if (!v.has(key)) v.fail(key, "", "missing");
    v.read(key, *ref);
  }
  // Gains files without an actuator section were made for the ideal actuator (the defaults).
  read_actuator(root.map("actuator"), c.actuator, false);
  const YamlMap d = root.map("design");
  d.read("fault_gain_n", c.design.fault_gain_n);
  read_controller_design(d.map("controller"), c.design.controller, false);
  const YamlMap o = d.map("observer");
  std::string method = "riccati";
  o.read("method", method, {"riccati", "lmi", "user"});
  c.design.observer.method = method == "lmi"    ? ObserverMethod::Lmi
                             : method == "user" ? ObserverMethod::User
                                                : ObserverMethod::Riccati;
  o.read("beta", c.design.observer.beta);
  o.read("eps_obs", c.design.observer.eps_obs);
  o.read("lmi_gain_weight", c.design.observer.lmi_gain_weight);
  read_preview_design(d.map("preview"), c.design.preview, false);
  validate(c, root.file());
  return c;
}

}  // namespace

std::string gains_to_string(const DesignResult& design, const std::string& format, double rate_hz) {
  const nlohmann::ordered_json j = to_json(design, rate_hz);
  if (format == "json") return j.dump(2) + "\n";
  if (format != "yaml") throw std::invalid_argument("gains_to_string: format must be yaml or json");
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("aftc gains file: Controller I (Ac, Bc, Cc, Dc), observer gain L, fault gain M, both sampled");
  emit_yaml(out, j, false);
  return std::string(out.c_str()) + "\n";
}

void write_gains_file(const DesignResult& design, const std::string& path, double rate_hz) {
  const std::string text = gains_to_string(design, is_json_path(path) ? "json" : "yaml", rate_hz);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw ConfigError(path, "<file>", "", "cannot write file");
    out << text;
    out.flush();
    if (!out) throw ConfigError(path, "<file>", "", "write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw ConfigError(path, "<file>", "", "cannot rename temporary file into place");
  }
}

namespace {
/// The optional `single_actuator` section: front and/or rear, each 12 states (14 behind an
/// actuator lag), 5 inputs, 1 output.
void read_single_actuator(const YamlMap& root, DesignResult& d) {
  if (!root.has("single_actuator")) return;
  const YamlMap s = root.map("single_actuator");
  s.reject_unknown({"front", "rear"});
  for (int i = 0; i < 2; ++i) {
    const char* name = i == 0 ? "front" : "rear";
    if (!s.has(name)) continue;
    const YamlMap k = s.map(name);
    // method iso_h2 (the comfort objective; what aftc-design writes) or paper_hinf (files
    // without the key: the paper's weighting). Both sides of a file share one method.
    std::string method = "paper_hinf";
    k.read("method", method, {"iso_h2", "paper_hinf"});
    const bool comfort = method == "iso_h2";
    if (i == 1 && s.has("front") && comfort != d.single_actuator_comfort) {
      k.fail("method", method, "must be the front's (" + std::string(d.single_actuator_comfort ? "iso_h2" : "paper_hinf") + ")");
    }
    d.single_actuator_comfort = comfort;
    if (comfort) {
      k.read("h2_cost", d.single_actuator_synthesized[i], [](double g) { return g > 0; }, "must be > 0");
      k.read("h2_cost_verified", d.single_actuator_verified[i]);
    } else {
      k.read("gamma", d.single_actuator_synthesized[i], [](double g) { return g > 0; }, "must be > 0");
      k.read("norm_verified", d.single_actuator_verified[i]);
    }
    const int order = kStates + 4 + (d.config.actuator.time_constant_s > 0 ? kInputs : 0);
    d.single_actuator[i].Ac = read_matrix(k, "Ac", order, order);
    d.single_actuator[i].Bc = read_matrix(k, "Bc", order, kMeasurements + 1);
    d.single_actuator[i].Cc = read_matrix(k, "Cc", 1, order);
    d.single_actuator[i].Dc = read_matrix(k, "Dc", 1, kMeasurements + 1);
  }
}

/// The controller's anti-windup conditioning gain: the stored one (Ac - Lc Cc must be Hurwitz),
/// or, in a file without it, designed anew; a controller that admits none is a bad file (named
/// as its Ac), a stored gain that fails where one exists is a bad Lc.
Matrix conditioning_gain(const YamlMap& k, const Controller& K) {
  try {
    if (k.has("Lc")) {
      const Matrix Lc = read_matrix(k, "Lc", K.Ac.rows(), kInputs);
      const double abscissa = spectral_abscissa(K.Ac - Lc * K.Cc);
      if (abscissa < 0) return Lc;
      (void)design_anti_windup(K);  // throws when Ac admits none
      k.fail("Lc", "", "Ac - Lc Cc is not Hurwitz (max Re(eig) = " + std::to_string(abscissa) + " rad/s)");
    }
    return design_anti_windup(K).Lc;
  } catch (const DesignError& e) {
    k.fail("Ac", "", std::string("with Cc admits no anti-windup conditioning gain (") + e.what() + ")");
  }
}
}  // namespace

DesignResult read_gains_file(const std::string& path) {
  // yaml-cpp parses both YAML and JSON.
  const YamlMap root(load_yaml_file(path), path, "");
  std::string format;
  root.read("format", format);
  if (format != kFormat) root.fail("format", format, std::string("must be '") + kFormat + "'");
  int version = 0;
  root.read("version", version);
  if (version != kVersion) root.fail("version", std::to_string(version), "unsupported gains file version");

  DesignResult d;
  d.config = read_design_config(root);
  const YamlMap k = root.map("controller");
  int order = -1;
  if (!k.has("order")) k.fail("order", "", "missing");
  k.read("order", order, [](int v) { return v >= 0 && v <= 1000; }, "must be in 0..1000");
  d.K.Ac = read_matrix(k, "Ac", order, order);
  d.K.Bc = read_matrix(k, "Bc", order, kMeasurements);
  d.K.Cc = read_matrix(k, "Cc", kInputs, order);
  d.K.Dc = read_matrix(k, "Dc", kInputs, kMeasurements);
  read_discrete_controller(root, k, d);
  if (order > 0) d.K_conditioning = conditioning_gain(k, d.K);
  const YamlMap o = root.map("observer");
  d.L = read_matrix(o, "L", kAugmentedStates, kMeasurements);
  d.M = read_matrix(o, "M", kInputs, kFaults);
  const YamlMap v = root.map("verified");
  v.read("gamma_opt", d.gamma_opt);
  v.read("gamma", d.gamma, [](double g) { return g >= 0; }, "must be >= 0 (0: an H2 design)");
  v.read("hinf_norm_verified", d.hinf_norm_verified);
  v.read("passive_norm", d.passive_norm);
  v.read("observer_norm_verified", d.observer_norm_verified);
  v.read("closed_loop_stable", d.closed_loop_stable);
  d.observer_method = d.config.design.observer.method;
  if ((d.M - d.config.design.fault_gain_n * Matrix::Identity(2, 2)).norm() != 0.0) {
    o.fail("M", yaml_text(o.node()["M"]), "does not equal design.fault_gain_n * I");
  }
  read_single_actuator(root, d);
  read_preview(root, d);
  d.sampled_rate_hz = read_sampled(root, d);
  return d;
}

DesignResult load_gains_for(const std::string& path, const VehicleConfig& expected) {
  DesignResult d = read_gains_file(path);
  const VehicleParams& g = d.config.vehicle;
  const VehicleParams& e = expected.vehicle;
  const std::pair<const char*, std::pair<double, double>> fields[] = {
      {"ms", {g.ms, e.ms}},    {"muf", {g.muf, e.muf}}, {"mur", {g.mur, e.mur}}, {"Iy", {g.Iy, e.Iy}},
      {"kf", {g.kf, e.kf}},    {"kr", {g.kr, e.kr}},    {"ktf", {g.ktf, e.ktf}}, {"ktr", {g.ktr, e.ktr}},
      {"cf", {g.cf, e.cf}},    {"cr", {g.cr, e.cr}},    {"a", {g.a, e.a}},       {"b", {g.b, e.b}}};
  for (const auto& [name, values] : fields) {
    if (values.first != values.second) {
      std::ostringstream s;
      s.precision(17);
      s << values.first;
      std::ostringstream w;
      w.precision(17);
      w << values.second;
      throw ConfigError(path, std::string("vehicle.") + name, s.str(),
                        "gains were designed for a different vehicle (configuration has " + w.str() + ")");
    }
  }
  if (d.config.actuator != expected.actuator) {
    const ActuatorParams& a = d.config.actuator;
    const ActuatorParams& w = expected.actuator;
    const std::pair<const char*, std::pair<double, double>> act[] = {
        {"time_constant_s", {a.time_constant_s, w.time_constant_s}},
        {"force_limit_n", {a.force_limit_n, w.force_limit_n}},
        {"rate_limit_n_per_s", {a.rate_limit_n_per_s, w.rate_limit_n_per_s}}};
    for (const auto& [name, values] : act) {
      if (values.first == values.second) continue;
      throw ConfigError(path, std::string("actuator.") + name, std::to_string(values.first),
                        "gains were designed for a different actuator (configuration has " +
                            std::to_string(values.second) + ")");
    }
  }
  if (d.config.design.fault_gain_n != expected.design.fault_gain_n) {
    throw ConfigError(path, "design.fault_gain_n", std::to_string(d.config.design.fault_gain_n),
                      "gains were designed for a different fault gain (configuration has " +
                          std::to_string(expected.design.fault_gain_n) + ")");
  }
  try {
    verify_design(d);
  } catch (const DesignError& ex) {
    throw ConfigError(path, "controller/observer", "", std::string("gains fail verification: ") + ex.what());
  }
  return d;
}

}  // namespace aftc
