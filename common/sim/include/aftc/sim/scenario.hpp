// Scenario files (deploy/scenarios/*.yaml): everything a run needs — vehicle, road, fault
// schedule, duration, loop rate, time mode, seed, diagnosis, plant options and the list of cases.
// Loaded and validated at once; every error names the file, the field and the value.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/fault_schedule.hpp"
#include "aftc/runtime/plant_core.hpp"
#include "aftc/runtime/road.hpp"
#include "aftc/config/vehicle_config.hpp"

namespace aftc {

struct SimCase {
  std::string name;  ///< e.g. "II_fault"
  ControllerType controller = ControllerType::II;
  bool fault = false;
  CompensationMode compensation = CompensationMode::Auto;
  /// Controller II reconfigures on the isolated fault kind (if the scenario's isolation is
  /// enabled); false: every fault compensated as additive (the paper's Controller II).
  bool reconfigure = true;
  /// Controller I runs the gains' wheelbase preview (if they have one and the scenario's
  /// preview is enabled); false: the same controller without it.
  bool preview = true;
};

enum class TimeMode { Sampled, Continuous };

/// A study over several runs of a scenario (section sweep:, or aftc-sim --seeds): the cross
/// product of the lists given; an empty list keeps the scenario's own value.
struct SweepConfig {
  std::vector<std::uint64_t> seeds;       ///< the scenario's seed (the random road's)
  std::vector<double> speeds_kmh;         ///< road.speed
  std::vector<std::string> road_classes;  ///< road.iso_class (random roads: A..H)
  std::vector<double> fault_scales;       ///< factor on every ramp slope and offset of the fault schedule
  bool empty() const { return seeds.empty() && speeds_kmh.empty() && road_classes.empty() && fault_scales.empty(); }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_path;     ///< the scenario file
  std::string vehicle_path;    ///< vehicle config used ("" = built-in defaults)
  VehicleConfig vehicle;
  double duration_s = 10.0;
  double rate_hz = 1000.0;     ///< controller/observer loop rate
  double record_rate_hz = 1000.0;  ///< default in a file: its rate_hz
  TimeMode time_mode = TimeMode::Sampled;
  std::uint64_t seed = 1;
  RoadConfig road;
  std::string fault_unit = "newton";  ///< newton | paper (x design.fault_gain_n)
  std::vector<FaultEvent> faults;     ///< amplitudes converted to newtons
  DiagnosisConfig diagnosis;
  IsolationConfig isolation;  ///< section isolation: (fault_isolation.hpp)
  PlantConfig plant;
  /// Section preview: the wheelbase preview at run time (wheelbase_preview.hpp). Its speed_m_s
  /// is set per run: the road's speed times (1 + preview_speed_error).
  PreviewConfig preview;
  /// Relative error of the speed the controller believes (e.g. 0.1: it believes 10% faster).
  double preview_speed_error = 0;
  std::vector<SimCase> cases;
  /// Optional numbers reported by the paper, keyed "<case name>.<indicator>" (e.g.
  /// "I_fault.zs_ddot") or "fault_rms_true"/"fault_rms_estimate", shown beside ours.
  std::map<std::string, double> paper_reference;
  SweepConfig sweep;  ///< section sweep: (empty: a single run)
};

/// The plant's actuator set to the vehicle's: lag and time constant, force limit, and the rate
/// limit (which acts on the lag: none without one). A scenario's plant section may then differ.
void take_vehicle_actuator(const ActuatorParams& actuator, PlantConfig& plant);

/// Loads and validates a scenario. Relative paths inside (vehicle config, road csv) are relative
/// to the scenario file. Throws ConfigError.
Scenario load_scenario(const std::string& path);

const char* to_string(TimeMode m);

/// The preview's run-time settings of a scenario for its road's speed (preview_speed_error applied).
PreviewConfig preview_for_run(const Scenario& s);

/// Time mode and plant integrator fit together (integrator exact: time mode sampled only), and
/// time mode continuous is not asked to run a vehicle's wheelbase preview (sampled loop only).
/// load_scenario checks it; call it again after changing the time mode.
/// @throws ConfigError naming the scenario file and plant.integrator.
void check_plant_integrator(const Scenario& s);

}  // namespace aftc
