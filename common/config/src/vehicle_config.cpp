#include "aftc/config/vehicle_config.hpp"

#include <cmath>
#include <sstream>

#include "aftc/config/config_error.hpp"
#include "aftc/config/yaml_fields.hpp"

namespace aftc {

bool VehicleParams::operator==(const VehicleParams& o) const {
  return ms == o.ms && muf == o.muf && mur == o.mur && Iy == o.Iy && kf == o.kf && kr == o.kr &&
         ktf == o.ktf && ktr == o.ktr && cf == o.cf && cr == o.cr && a == o.a && b == o.b;
}

const char* to_string(ObserverMethod m) {
  return m == ObserverMethod::Riccati ? "riccati" : m == ObserverMethod::Lmi ? "lmi" : "user";
}

const char* to_string(ControllerMethod m) {
  switch (m) {
    case ControllerMethod::IsoH2: return "iso_h2";
    case ControllerMethod::IsoHinf: return "iso_hinf";
    case ControllerMethod::User: return "user";
    case ControllerMethod::PaperHinf: break;
  }
  return "paper_hinf";
}

std::optional<ControllerMethod> parse_controller_method(const std::string& s) {
  for (ControllerMethod m : {ControllerMethod::PaperHinf, ControllerMethod::IsoH2, ControllerMethod::IsoHinf,
                             ControllerMethod::User}) {
    if (s == to_string(m)) return m;
  }
  return std::nullopt;
}

namespace {

const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void require(bool ok, const std::string& source, const std::string& field, double value,
             const std::string& reason) {
  if (!ok) throw ConfigError(source, field, num(value), reason);
}

}  // namespace

void validate(const VehicleConfig& c, const std::string& source) {
  const VehicleParams& v = c.vehicle;
  const std::pair<const char*, double> positives[] = {
      {"vehicle.ms", v.ms},   {"vehicle.muf", v.muf}, {"vehicle.mur", v.mur}, {"vehicle.Iy", v.Iy},
      {"vehicle.kf", v.kf},   {"vehicle.kr", v.kr},   {"vehicle.ktf", v.ktf}, {"vehicle.ktr", v.ktr},
      {"vehicle.a", v.a},     {"vehicle.b", v.b}};
  for (const auto& [field, value] : positives) {
    require(std::isfinite(value) && value > 0.0, source, field, value, "must be a finite number > 0");
  }
  require(std::isfinite(v.cf) && v.cf >= 0.0, source, "vehicle.cf", v.cf, "must be >= 0");
  require(std::isfinite(v.cr) && v.cr >= 0.0, source, "vehicle.cr", v.cr, "must be >= 0");

  const ActuatorParams& act = c.actuator;
  require(std::isfinite(act.time_constant_s) && act.time_constant_s >= 0 && act.time_constant_s <= 1.0, source,
          "actuator.time_constant_s", act.time_constant_s, "must be in [0, 1] s (0: an ideal actuator)");
  require(std::isfinite(act.force_limit_n) && act.force_limit_n > 0, source, "actuator.force_limit_n",
          act.force_limit_n, "must be a finite number > 0");
  require(std::isfinite(act.rate_limit_n_per_s) && act.rate_limit_n_per_s >= 0, source,
          "actuator.rate_limit_n_per_s", act.rate_limit_n_per_s, "must be >= 0 (0: no rate limit)");

  const DesignConfig& d = c.design;
  require(std::isfinite(d.fault_gain_n) && d.fault_gain_n > 0, source, "design.fault_gain_n",
          d.fault_gain_n, "must be > 0 (newtons per fault unit)");
  const ControllerDesignConfig& k = d.controller;
  for (std::size_t i = 0; i < k.Sz.size(); ++i) {
    require(std::isfinite(k.Sz[i]) && k.Sz[i] > 0, source, "design.controller.Sz[" + std::to_string(i) + "]",
            k.Sz[i], "must be > 0");
  }
  for (std::size_t i = 0; i < k.Sw.size(); ++i) {
    require(std::isfinite(k.Sw[i]) && k.Sw[i] > 0, source, "design.controller.Sw[" + std::to_string(i) + "]",
            k.Sw[i], "must be > 0");
  }
  require(std::isfinite(k.eps_reg) && k.eps_reg > 0 && k.eps_reg < 1, source,
          "design.controller.eps_reg", k.eps_reg, "must be in (0, 1)");
  require(std::isfinite(k.gamma_backoff) && k.gamma_backoff > 1.0 && k.gamma_backoff <= 10.0, source,
          "design.controller.gamma_backoff", k.gamma_backoff, "must be in (1, 10]");
  require(std::isfinite(k.bisection_rel_tol) && k.bisection_rel_tol >= 1e-12 && k.bisection_rel_tol <= 1e-2,
          source, "design.controller.bisection_rel_tol", k.bisection_rel_tol, "must be in [1e-12, 1e-2]");
  require(std::isfinite(k.single_actuator_pitch_weight) && k.single_actuator_pitch_weight > 0, source,
          "design.controller.single_actuator_pitch_weight", k.single_actuator_pitch_weight, "must be > 0");
  require(std::isfinite(k.single_actuator_force_ref_n) && k.single_actuator_force_ref_n > 0, source,
          "design.controller.single_actuator_force_ref_n", k.single_actuator_force_ref_n, "must be > 0");
  const IsoDesignConfig& iso = k.iso;
  const std::pair<std::string, double> iso_positives[] = {
      {"comfort_ref_m_s2", iso.comfort_ref_m_s2}, {"force_ref_n", iso.force_ref_n},
      {"deflection_ref_m[0]", iso.deflection_ref_m[0]}, {"deflection_ref_m[1]", iso.deflection_ref_m[1]},
      {"tyre_load_ref_n[0]", iso.tyre_load_ref_n[0]}, {"tyre_load_ref_n[1]", iso.tyre_load_ref_n[1]},
      {"constraint_speeds_m_s[0]", iso.constraint_speeds_m_s[0]},
      {"constraint_speeds_m_s[1]", iso.constraint_speeds_m_s[1]},
      {"max_deflection_vs_passive", iso.max_deflection_vs_passive},
      {"max_tyre_load_vs_passive", iso.max_tyre_load_vs_passive}, {"rattle_space_m", iso.rattle_space_m},
      {"load_corner_hz", iso.load_corner_hz}, {"load_rms_n", iso.load_rms_n},
      {"road_gq_m3", iso.road_gq_m3}, {"road_speed_m_s", iso.road_speed_m_s},
      {"sensor_noise_density[0]", iso.sensor_noise_density[0]},
      {"sensor_noise_density[1]", iso.sensor_noise_density[1]},
      {"sensor_noise_density[2]", iso.sensor_noise_density[2]},
      {"sensor_noise_density[3]", iso.sensor_noise_density[3]}};
  for (const auto& [field, value] : iso_positives) {
    require(std::isfinite(value) && value > 0.0, source, "design.controller.iso." + field, value,
            "must be a finite number > 0");
  }
  require(std::isfinite(iso.pitch_arm_m) && iso.pitch_arm_m >= 0.0, source, "design.controller.iso.pitch_arm_m",
          iso.pitch_arm_m, "must be >= 0");
  const PreviewDesignConfig& pv = d.preview;
  require(!pv.enabled || k.method == ControllerMethod::IsoH2, source, "design.preview.enabled", 1.0,
          "needs design.controller.method iso_h2 (the preview extends the observer-based H2 controller)");
  require(std::isfinite(pv.road_corner_hz) && pv.road_corner_hz > 0, source, "design.preview.road_corner_hz",
          pv.road_corner_hz, "must be > 0");
  require(std::isfinite(pv.horizon_s) && pv.horizon_s > 0 && pv.horizon_s <= 5, source, "design.preview.horizon_s",
          pv.horizon_s, "must be in (0, 5] s");
  const ObserverDesignConfig& o = d.observer;
  require(std::isfinite(o.beta) && o.beta > 0, source, "design.observer.beta", o.beta, "must be > 0");
  require(std::isfinite(o.eps_obs) && o.eps_obs > 0, source, "design.observer.eps_obs", o.eps_obs,
          "must be > 0 (the noise-free problem is ill-posed, see MODEL.md)");
  require(std::isfinite(o.lmi_gain_weight) && o.lmi_gain_weight > 0, source,
          "design.observer.lmi_gain_weight", o.lmi_gain_weight, "must be > 0");
}

void read_controller_design(const YamlMap& k, ControllerDesignConfig& kc, bool reject_unknown) {
  const std::string gt0 = "must be > 0";
  if (reject_unknown) {
    k.reject_unknown({"method", "Sz", "Sw", "eps_reg", "gamma_backoff", "bisection_rel_tol", "iso",
                      "single_actuator_pitch_weight", "single_actuator_force_ref_n"});
  }
  std::string method = to_string(kc.method);
  // A user's controller is only recorded in gains files (read with reject_unknown false).
  if (reject_unknown) {
    k.read("method", method, {"paper_hinf", "iso_h2", "iso_hinf"});
  } else {
    k.read("method", method, {"paper_hinf", "iso_h2", "iso_hinf", "user"});
  }
  const std::optional<ControllerMethod> parsed = parse_controller_method(method);
  if (!parsed) k.fail("method", method, "must be paper_hinf, iso_h2 or iso_hinf");
  kc.method = *parsed;
  k.read_array("Sz", kc.Sz.data(), kc.Sz.size(), positive, gt0);
  k.read_array("Sw", kc.Sw.data(), kc.Sw.size(), positive, gt0);
  k.read("eps_reg", kc.eps_reg);
  k.read("gamma_backoff", kc.gamma_backoff);
  k.read("bisection_rel_tol", kc.bisection_rel_tol);
  k.read("single_actuator_pitch_weight", kc.single_actuator_pitch_weight, positive, gt0);
  k.read("single_actuator_force_ref_n", kc.single_actuator_force_ref_n, positive, gt0);
  const YamlMap iso = k.map("iso");
  if (reject_unknown) {
    iso.reject_unknown({"comfort_ref_m_s2", "pitch_arm_m", "force_ref_n", "deflection_ref_m", "tyre_load_ref_n",
                        "variance_constraints", "constraint_speeds_m_s", "max_deflection_vs_passive", "max_tyre_load_vs_passive",
                        "load_corner_hz", "load_rms_n", "rattle_space_m", "road_gq_m3", "road_speed_m_s", "sensor_noise_density"});
  }
  IsoDesignConfig& i = kc.iso;
  iso.read("comfort_ref_m_s2", i.comfort_ref_m_s2, positive, gt0);
  iso.read("pitch_arm_m", i.pitch_arm_m, non_negative, "must be >= 0");
  iso.read("force_ref_n", i.force_ref_n, positive, gt0);
  iso.read_array("deflection_ref_m", i.deflection_ref_m.data(), 2, positive, gt0);
  iso.read_array("tyre_load_ref_n", i.tyre_load_ref_n.data(), 2, positive, gt0);
  iso.read("variance_constraints", i.variance_constraints);
  iso.read_array("constraint_speeds_m_s", i.constraint_speeds_m_s.data(), 2, positive, gt0);
  iso.read("max_deflection_vs_passive", i.max_deflection_vs_passive, positive, gt0);
  iso.read("max_tyre_load_vs_passive", i.max_tyre_load_vs_passive, positive, gt0);
  iso.read("load_corner_hz", i.load_corner_hz, positive, gt0);
  iso.read("load_rms_n", i.load_rms_n, positive, gt0);
  iso.read("rattle_space_m", i.rattle_space_m, positive, gt0);
  iso.read("road_gq_m3", i.road_gq_m3, positive, gt0);
  iso.read("road_speed_m_s", i.road_speed_m_s, positive, gt0);
  iso.read_array("sensor_noise_density", i.sensor_noise_density.data(), i.sensor_noise_density.size(), positive,
                 gt0);
}

void read_preview_design(const YamlMap& m, PreviewDesignConfig& p, bool reject_unknown) {
  if (reject_unknown) m.reject_unknown({"enabled", "road_corner_hz", "horizon_s"});
  m.read("enabled", p.enabled);
  m.read("road_corner_hz", p.road_corner_hz, positive, "must be > 0");
  m.read("horizon_s", p.horizon_s, [](double v) { return v > 0 && v <= 5; }, "must be in (0, 5] s");
}

void read_actuator(const YamlMap& m, ActuatorParams& a, bool reject_unknown) {
  if (reject_unknown) m.reject_unknown({"time_constant_s", "force_limit_n", "rate_limit_n_per_s"});
  m.read("time_constant_s", a.time_constant_s, [](double v) { return v >= 0.0 && v <= 1.0; },
         "must be in [0, 1] s (0: an ideal actuator)");
  m.read("force_limit_n", a.force_limit_n, positive, "must be > 0");
  m.read("rate_limit_n_per_s", a.rate_limit_n_per_s, non_negative, "must be >= 0 (0: no rate limit)");
}

VehicleConfig load_vehicle_config(const std::string& path) {
  const YamlMap root(load_yaml_file(path), path, "");
  root.reject_unknown({"vehicle", "actuator", "design"});
  VehicleConfig c;

  const YamlMap v = root.map("vehicle");
  v.reject_unknown({"ms", "muf", "mur", "Iy", "kf", "kr", "ktf", "ktr", "cf", "cr", "a", "b"});
  const std::string gt0 = "must be > 0";
  VehicleParams& p = c.vehicle;
  v.read("ms", p.ms, positive, gt0);
  v.read("muf", p.muf, positive, gt0);
  v.read("mur", p.mur, positive, gt0);
  v.read("Iy", p.Iy, positive, gt0);
  v.read("kf", p.kf, positive, gt0);
  v.read("kr", p.kr, positive, gt0);
  v.read("ktf", p.ktf, positive, gt0);
  v.read("ktr", p.ktr, positive, gt0);
  v.read("cf", p.cf, non_negative, "must be >= 0");
  v.read("cr", p.cr, non_negative, "must be >= 0");
  v.read("a", p.a, positive, gt0);
  v.read("b", p.b, positive, gt0);

  read_actuator(root.map("actuator"), c.actuator, true);

  const YamlMap d = root.map("design");
  d.reject_unknown({"fault_gain_n", "controller", "observer", "preview"});
  d.read("fault_gain_n", c.design.fault_gain_n, positive, gt0);

  read_controller_design(d.map("controller"), c.design.controller, true);
  read_preview_design(d.map("preview"), c.design.preview, true);

  const YamlMap o = d.map("observer");
  o.reject_unknown({"method", "beta", "eps_obs", "lmi_gain_weight"});
  ObserverDesignConfig& oc = c.design.observer;
  std::string method = to_string(oc.method);
  o.read("method", method, {"riccati", "lmi"});
  oc.method = method == "lmi" ? ObserverMethod::Lmi : ObserverMethod::Riccati;
  o.read("beta", oc.beta);
  o.read("eps_obs", oc.eps_obs);
  o.read("lmi_gain_weight", oc.lmi_gain_weight);

  validate(c, path);
  return c;
}

}  // namespace aftc
