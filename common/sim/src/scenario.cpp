#include "aftc/sim/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "aftc/config/config_error.hpp"
#include "aftc/sim/simulation.hpp"
#include "aftc/config/yaml_fields.hpp"
#include "aftc/sim/sweep.hpp"

namespace aftc {

const char* to_string(TimeMode m) { return m == TimeMode::Sampled ? "sampled" : "continuous"; }

void take_vehicle_actuator(const ActuatorParams& actuator, PlantConfig& c) {
  c.actuator_lag = actuator.time_constant_s > 0;
  if (c.actuator_lag) c.actuator_time_constant_s = actuator.time_constant_s;
  c.force_limit_n = actuator.force_limit_n;
  c.actuator_rate_limit_n_per_s = c.actuator_lag ? actuator.rate_limit_n_per_s : 0.0;
}

namespace {

std::string resolve(const std::string& scenario_path, const std::string& relative) {
  namespace fs = std::filesystem;
  const fs::path p(relative);
  if (p.is_absolute()) return relative;
  return (fs::path(scenario_path).parent_path() / p).lexically_normal().string();
}

const auto positive = [](double v) { return v > 0; };

void read_road(const YamlMap& r, Scenario& s) {
  r.reject_unknown({"type", "speed_kmh", "speed_m_s", "height_m", "length_m", "start_s", "iso_class",
                    "roughness_gq_m3", "cutoff_per_m", "grid_step_s", "csv", "rear", "seed", "white_noise"});
  RoadConfig& c = s.road;
  r.read("type", c.type, {"flat", "bump", "random", "csv"});
  if (r.has("speed_kmh") && r.has("speed_m_s")) r.fail("speed_kmh", "", "give speed_kmh or speed_m_s, not both");
  double kmh = -1;
  r.read("speed_kmh", kmh, positive, "must be > 0");
  if (kmh > 0) c.speed_m_s = kmh / 3.6;
  r.read("speed_m_s", c.speed_m_s, positive, "must be > 0");
  r.read("height_m", c.bump_height_m, [](double v) { return v >= 0 && v < 1.0; }, "must be in [0, 1) m");
  r.read("length_m", c.bump_length_m, positive, "must be > 0");
  r.read("start_s", c.bump_start_s, [](double v) { return v >= 0; }, "must be >= 0");
  r.read("iso_class", c.iso_class, {"A", "B", "C", "D", "E", "F", "G", "H"});
  r.read("roughness_gq_m3", c.roughness_gq_m3, [](double v) { return v >= 0 && v < 1; }, "must be in [0, 1) m^3");
  r.read("cutoff_per_m", c.cutoff_per_m, [](double v) { return v >= 0; }, "must be >= 0");
  r.read("white_noise", c.white_noise, {"iso8608", "unit_intensity"});
  r.read("grid_step_s", c.grid_step_s, [](double v) { return v > 0 && v <= 0.01; }, "must be in (0, 0.01] s");
  int seed = -1;
  r.read("seed", seed, [](int v) { return v >= 0; }, "must be >= 0");
  c.seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : s.seed;
  std::string rear = "identical";
  r.read("rear", rear, {"identical", "delayed"});
  c.rear_delayed = rear == "delayed";
  c.wheelbase_m = s.vehicle.vehicle.a + s.vehicle.vehicle.b;
  if (c.type == "csv") {
    std::string csv;
    r.read("csv", csv);
    if (csv.empty()) r.fail("csv", "", "a csv road needs the path of its profile");
    c.csv_path = resolve(s.source_path, csv);
  }
  if (c.type == "random" || c.type == "bump") {
    if (!r.has("speed_kmh") && !r.has("speed_m_s")) r.fail("speed_kmh", "", "missing: the road needs the vehicle speed");
  }
}

void read_faults(const YamlMap& f, Scenario& s) {
  f.reject_unknown({"unit", "events"});
  f.read("unit", s.fault_unit, {"newton", "paper"});
  const double scale = s.fault_unit == "paper" ? s.vehicle.design.fault_gain_n : 1.0;
  if (!f.has("events")) return;
  const YAML::Node events = f.node()["events"];
  if (!events.IsSequence()) f.fail("events", yaml_text(events), "must be a list of events");
  for (std::size_t i = 0; i < events.size(); ++i) {
    const YamlMap e(events[i], f.file(), f.field("events[" + std::to_string(i) + "]"));
    e.reject_unknown({"t", "actuator", "kind", "value", "id"});
    FaultEvent ev;
    if (!e.has("t")) e.fail("t", "", "missing event time");
    e.read("t", ev.time_s, [](double v) { return v >= 0; }, "must be >= 0 s");
    std::string actuator = "both", kind;
    e.read("actuator", actuator);
    const std::optional<Actuator> parsed_actuator = parse_actuator(actuator);
    if (!parsed_actuator) e.fail("actuator", actuator, "must be front, rear or both");
    ev.actuator = *parsed_actuator;
    if (!e.has("kind")) e.fail("kind", "", "missing (ramp, offset, loss, stuck, clear)");
    e.read("kind", kind);
    const std::optional<FaultKind> parsed_kind = parse_fault_kind(kind);
    if (!parsed_kind) e.fail("kind", kind, "must be ramp, offset, loss, stuck or clear");
    ev.kind = *parsed_kind;
    e.read("value", ev.value);
    e.read("id", ev.id);
    if (ev.kind == FaultKind::Ramp || ev.kind == FaultKind::Offset) ev.value *= scale;
    if (ev.time_s > s.duration_s) e.fail("t", std::to_string(ev.time_s), "after the end of the run (duration_s)");
    if (const Status checked = check_fault_event(ev); !checked) {
      const std::string reason = checked.reason;
      const std::string field = reason.substr(0, reason.find(':'));
      e.fail(field, field == "time_s" ? std::to_string(ev.time_s) : std::to_string(ev.value), reason.substr(field.size() + 2));
    }
    s.faults.push_back(ev);
  }
}

/// The plant section, over the vehicle's actuator: lag, time constant, force and rate limit come
/// from the vehicle file's actuator section unless the plant section sets them (a mismatch study).
void read_plant(const YamlMap& p, const ActuatorParams& actuator, PlantConfig& c) {
  take_vehicle_actuator(actuator, c);
  p.reject_unknown({"integrator", "rtol", "atol", "saturation", "force_limit_n", "actuator_lag", "actuator_time_constant_s",
                    "actuator_rate_limit_n_per_s", "tyre_liftoff", "sensor_noise", "sensor_noise_std", "sensor_noise_seed", "max_steps"});
  std::string integrator = to_string(c.integrator);
  p.read("integrator", integrator, {"cvode", "exact"});
  c.integrator = integrator == "exact" ? PlantIntegrator::Exact : PlantIntegrator::Cvode;
  p.read("rtol", c.tolerances.relative, [](double v) { return v > 0 && v < 1; }, "must be in (0, 1)");
  p.read("atol", c.tolerances.absolute, positive, "must be > 0");
  int max_steps = static_cast<int>(c.tolerances.max_steps_per_call);
  p.read("max_steps", max_steps, [](int v) { return v >= 10; }, "must be >= 10");
  c.tolerances.max_steps_per_call = max_steps;
  p.read("saturation", c.saturation);
  p.read("force_limit_n", c.force_limit_n, positive, "must be > 0");
  p.read("actuator_lag", c.actuator_lag);
  p.read("actuator_time_constant_s", c.actuator_time_constant_s, positive, "must be > 0");
  if (!c.actuator_lag) c.actuator_rate_limit_n_per_s = 0.0;  // the vehicle's rate limit acts on its lag
  p.read("actuator_rate_limit_n_per_s", c.actuator_rate_limit_n_per_s, [](double v) { return v >= 0; },
         "must be >= 0 (0: none)");
  p.read("tyre_liftoff", c.tyre_liftoff);
  p.read("sensor_noise", c.sensor_noise);
  p.read_array("sensor_noise_std", c.sensor_noise_std.data(), 4, [](double v) { return v >= 0; }, "must be >= 0");
  int seed = 1;
  p.read("sensor_noise_seed", seed, [](int v) { return v >= 0; }, "must be >= 0");
  c.sensor_noise_seed = static_cast<std::uint64_t>(seed);
  try {
    validate_plant_config(c);
  } catch (const InvalidSetting& invalid) {
    p.fail(invalid.field(), p.has(invalid.field()) ? yaml_text(p.node()[invalid.field()]) : "(default)", invalid.reason());
  }
}

/// A cross-field diagnosis error as a ConfigError carrying the value in effect (as written, or
/// the default).
[[noreturn]] void fail_diagnosis(const YamlMap& d, const DiagnosisConfig& c, const InvalidSetting& invalid) {
  const std::string& key = invalid.field();
  const std::string& reason = invalid.reason();
  auto text = [&](const std::string& k, double v) {
    if (d.has(k)) return yaml_text(d.node()[k]);
    std::ostringstream o;
    o << v << " (default)";
    return o.str();
  };
  if (key == "off_threshold") {
    d.fail(key, text(key, c.off_threshold), reason + " (on_threshold = " + text("on_threshold", c.on_threshold) + ")");
  }
  if (key == "confirm_samples") d.fail(key, text(key, c.confirm_samples), reason);
  d.fail(key, d.has(key) ? yaml_text(d.node()[key]) : "", reason);
}

void read_diagnosis(const YamlMap& d, DiagnosisConfig& c) {
  d.reject_unknown({"signal", "on_threshold", "off_threshold", "confirm_samples", "release_s", "fade_s"});
  d.read("signal", c.signal, {"f_hat", "residual"});
  d.read("on_threshold", c.on_threshold, positive, "must be > 0");
  d.read("off_threshold", c.off_threshold, [](double v) { return v >= 0; }, "must be >= 0");
  d.read("confirm_samples", c.confirm_samples, [](int v) { return v >= 1; }, "must be >= 1");
  d.read("release_s", c.release_s, [](double v) { return v >= 0; }, "must be >= 0");
  d.read("fade_s", c.fade_s, [](double v) { return v >= 0 && v <= 10; }, "must be in [0, 10] s");
  // Cross-field checks: the error carries the value in effect (as written, or the default).
  try {
    validate_diagnosis_config(c);
    return;
  } catch (const InvalidSetting& invalid) {
    fail_diagnosis(d, c, invalid);
  }
}

void read_isolation(const YamlMap& d, IsolationConfig& c) {
  d.reject_unknown({"enabled", "window_s", "confirm_s", "recover_confirm_s", "release_s", "active_threshold_n",
                    "min_excitation_n", "min_instrument_correlation", "stuck_ratio", "stuck_flat_ratio",
                    "stuck_max_eff", "loss_max_eff", "loss_min_r2", "recover_min_eff", "loss_response",
                    "min_effectiveness", "return_fade_s", "settle_s", "stuck_hold_s", "stuck_probe_n",
                    "stuck_probe_hz", "stuck_response"});
  d.read("enabled", c.enabled);
  for (auto [key, value] : {std::pair<const char*, double*>{"window_s", &c.window_s}, {"confirm_s", &c.confirm_s},
                            {"recover_confirm_s", &c.recover_confirm_s},
                            {"release_s", &c.release_s}, {"active_threshold_n", &c.active_threshold_n},
                            {"min_excitation_n", &c.min_excitation_n},
                            {"min_instrument_correlation", &c.min_instrument_correlation},
                            {"stuck_ratio", &c.stuck_ratio}, {"stuck_flat_ratio", &c.stuck_flat_ratio},
                            {"stuck_max_eff", &c.stuck_max_eff},
                            {"loss_max_eff", &c.loss_max_eff}, {"loss_min_r2", &c.loss_min_r2},
                            {"recover_min_eff", &c.recover_min_eff}, {"min_effectiveness", &c.min_effectiveness},
                            {"return_fade_s", &c.return_fade_s}, {"settle_s", &c.settle_s},
                            {"stuck_hold_s", &c.stuck_hold_s}, {"stuck_probe_n", &c.stuck_probe_n},
                            {"stuck_probe_hz", &c.stuck_probe_hz}}) {
    d.read(key, *value);
  }
  std::string response = to_string(c.loss_response);
  d.read("loss_response", response, {"compensate", "rescale"});
  c.loss_response = response == "rescale" ? LossResponse::Rescale : LossResponse::Compensate;
  std::string stuck = to_string(c.stuck_response);
  d.read("stuck_response", stuck, {"auto", "controller_i", "takeover"});
  c.stuck_response = stuck == "takeover" ? StuckResponse::Takeover
                     : stuck == "auto"   ? StuckResponse::Auto
                                         : StuckResponse::ControllerI;
  try {
    validate_isolation_config(c);
  } catch (const InvalidSetting& invalid) {
    const std::string& key = invalid.field();
    d.fail(key, d.has(key) ? yaml_text(d.node()[key]) : "(default)", invalid.reason());
  }
}

void read_preview(const YamlMap& d, Scenario& s) {
  d.reject_unknown({"enabled", "speed_error", "speed_uncertainty", "min_speed_m_s", "innovation_ref", "confidence_threshold",
                    "confidence_release", "window_s", "fade_in_s", "fade_out_s", "track_delay", "search_range",
                    "delay_window_s", "min_correlation", "tracked_uncertainty"});
  PreviewConfig& c = s.preview;
  d.read("enabled", c.enabled);
  d.read("track_delay", c.track_delay);
  d.read("speed_error", s.preview_speed_error, [](double v) { return v > -0.9 && v < 10; }, "must be in (-0.9, 10)");
  for (auto [key, value] : {std::pair<const char*, double*>{"min_speed_m_s", &c.min_speed_m_s},
                            {"speed_uncertainty", &c.speed_uncertainty},
                            {"innovation_ref", &c.innovation_ref}, {"confidence_threshold", &c.confidence_threshold},
                            {"confidence_release", &c.confidence_release}, {"window_s", &c.window_s},
                            {"fade_in_s", &c.fade_in_s}, {"fade_out_s", &c.fade_out_s},
                            {"search_range", &c.search_range}, {"delay_window_s", &c.delay_window_s},
                            {"min_correlation", &c.min_correlation}, {"tracked_uncertainty", &c.tracked_uncertainty}}) {
    d.read(key, *value);
  }
  try {
    validate_preview_config(c);
  } catch (const InvalidSetting& invalid) {
    const std::string& key = invalid.field();
    d.fail(key, d.has(key) ? yaml_text(d.node()[key]) : "(default)", invalid.reason());
  }
}

void read_cases(const YamlMap& root, Scenario& s) {
  if (!root.has("cases")) {  // default: the paper's six cases
    for (ControllerType c : {ControllerType::Passive, ControllerType::I, ControllerType::II}) {
      for (bool fault : {false, true}) {
        s.cases.push_back({std::string(to_string(c)) + (fault ? "_fault" : "_nofault"), c, fault, CompensationMode::Auto});
      }
    }
    return;
  }
  const YAML::Node cases = root.node()["cases"];
  if (!cases.IsSequence() || cases.size() == 0) root.fail("cases", yaml_text(cases), "must be a non-empty list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const YamlMap c(cases[i], root.file(), "cases[" + std::to_string(i) + "]");
    c.reject_unknown({"name", "controller", "fault", "compensation", "reconfigure", "preview"});
    SimCase sc;
    std::string controller = "II", compensation = "auto";
    c.read("controller", controller);
    const std::optional<ControllerType> type = parse_controller_type(controller);
    if (!type) c.fail("controller", controller, "must be passive, I or II");
    sc.controller = *type;
    c.read("fault", sc.fault);
    c.read("compensation", compensation);
    const std::optional<CompensationMode> mode = parse_compensation_mode(compensation);
    if (!mode) c.fail("compensation", compensation, "must be auto, on or off");
    sc.compensation = *mode;
    c.read("reconfigure", sc.reconfigure);
    c.read("preview", sc.preview);
    sc.name = std::string(to_string(sc.controller)) + (sc.fault ? "_fault" : "_nofault");
    c.read("name", sc.name);
    if (!names.insert(sc.name).second) c.fail("name", sc.name, "duplicate case name");
    s.cases.push_back(sc);
  }
}

}  // namespace

PreviewConfig preview_for_run(const Scenario& s) {
  PreviewConfig c = s.preview;
  c.speed_m_s = s.road.speed_m_s * (1 + s.preview_speed_error);
  return c;
}

void check_plant_integrator(const Scenario& s) {
  if (s.plant.integrator == PlantIntegrator::Exact && s.time_mode == TimeMode::Continuous) {
    throw ConfigError(s.source_path, "plant.integrator", "exact",
                      "the exact integrator runs the sampled loop only; time mode continuous integrates the "
                      "controller with the plant and needs integrator cvode");
  }
  if (s.time_mode == TimeMode::Continuous && s.vehicle.design.preview.enabled && s.preview.enabled) {
    throw ConfigError(s.source_path, "time_mode", "continuous",
                      "the vehicle's wheelbase preview runs in the sampled loop only (time_mode sampled, or "
                      "preview.enabled false)");
  }
}

Scenario load_scenario(const std::string& path) {
  const YamlMap root(load_yaml_file(path), path, "");
  root.reject_unknown({"name", "description", "vehicle", "duration_s", "rate_hz", "record_rate_hz", "time_mode",
                       "seed", "road", "fault", "diagnosis", "isolation", "plant", "preview", "cases", "paper_reference",
                       "sweep"});
  Scenario s;
  s.source_path = path;
  s.name = std::filesystem::path(path).stem().string();
  root.read("name", s.name);
  root.read("description", s.description);
  if (root.has("vehicle")) {
    std::string vehicle;
    root.read("vehicle", vehicle);
    s.vehicle_path = resolve(path, vehicle);
    std::error_code ec;  // the non-throwing overload: a weird path (too long, ...) is just "not found"
    if (!std::filesystem::is_regular_file(s.vehicle_path, ec)) {
      root.fail("vehicle", vehicle, "vehicle config not found (looked for " + s.vehicle_path + ")");
    }
    s.vehicle = load_vehicle_config(s.vehicle_path);  // its own errors name the vehicle file
  }
  root.read("duration_s", s.duration_s, [](double v) { return v > 0 && v <= 3600; }, "must be in (0, 3600] s");
  root.read("rate_hz", s.rate_hz, [](double v) { return v >= 10 && v <= 100000; }, "must be in [10, 100000] Hz");
  s.record_rate_hz = s.rate_hz;  // default: one record per loop period
  root.read("record_rate_hz", s.record_rate_hz, [](double v) { return v >= 1 && v <= 100000; }, "must be in [1, 100000] Hz");
  try {
    check_rates(s.rate_hz, s.record_rate_hz);
  } catch (const InvalidSetting& invalid) {
    root.fail("rate_hz", std::to_string(s.rate_hz), invalid.reason());
  }
  std::string mode = "sampled";
  root.read("time_mode", mode, {"sampled", "continuous"});
  s.time_mode = mode == "continuous" ? TimeMode::Continuous : TimeMode::Sampled;
  int seed = 1;
  root.read("seed", seed, [](int v) { return v >= 0; }, "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  s.road.seed = s.seed;
  if (!root.has("road")) root.fail("road", "", "missing road section");
  read_road(root.map("road"), s);
  read_faults(root.map("fault"), s);
  read_diagnosis(root.map("diagnosis"), s.diagnosis);
  read_isolation(root.map("isolation"), s.isolation);
  read_plant(root.map("plant"), s.vehicle.actuator, s.plant);
  read_preview(root.map("preview"), s);
  read_cases(root, s);
  check_plant_integrator(s);
  if (root.has("sweep")) s.sweep = read_sweep(root.map("sweep"), s);
  if (root.has("paper_reference")) {
    const YAML::Node ref = root.node()["paper_reference"];
    if (!ref.IsMap()) root.fail("paper_reference", yaml_text(ref), "must be a mapping of name: number");
    const YamlMap r(ref, path, "paper_reference");
    for (const auto& kv : ref) {
      double v = 0;
      r.read(kv.first.Scalar(), v);
      s.paper_reference[kv.first.Scalar()] = v;
    }
  }
  // The road must be constructible (csv readable, parameters consistent): fail now, not mid-run.
  try {
    RoadProfile probe(s.road, s.duration_s);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path, "road", "", e.what());
  } catch (const ConfigError& e) {
    throw ConfigError(path, e.field(), e.value(), std::string("road profile: ") + e.what());
  }
  return s;
}

}  // namespace aftc
