// Batch studies: a scenario run over seeds, speeds, road classes and fault sizes (the cross
// product), each run a complete scenario run, and the statistics over the seeds.
//
// Section sweep: of a scenario (every key optional; aftc-sim --seeds replaces seeds):
//   seeds: 1-100            # a range, a list [1, 2, 7] or both "1-10,20,30-32"
//   speeds_kmh: [20, 40]    # road speed
//   road_classes: [B, C, D] # ISO 8608 class of a random road
//   fault_scales: [0.5, 1]  # factor on every ramp slope and offset of the fault schedule
// At most kMaxSweepRuns runs; an empty range, an unknown key, a road class on a road that is not
// random and a bad value are refused naming file, field and value.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "aftc/config/yaml_fields.hpp"
#include "aftc/sim/scenario.hpp"

namespace aftc {

constexpr std::size_t kMaxSweepRuns = 10000;

/// Parses a seed list: comma-separated seeds and ranges a-b (a <= b), all >= 0 and below 2^31.
/// @throws InvalidSetting (field seeds) naming the bad part.
std::vector<std::uint64_t> parse_seed_list(const std::string& text);

/// Reads section sweep: of scenario s (already read: road type and fault schedule).
/// @throws ConfigError naming the file and sweep.<key>.
SweepConfig read_sweep(const YamlMap& m, const Scenario& s);

/// One run of a study: the scenario with the sweep's values applied.
struct SweepRun {
  std::string name;   ///< e.g. "seed-7" or "speed-40kmh_class-D_fault-x0.5_seed-7"
  std::string group;  ///< the name without the seed ("all" if only seeds vary): statistics per group
  std::uint64_t seed = 0;
  double speed_kmh = 0;
  std::string road_class;  ///< "" unless swept
  double fault_scale = 1;
  Scenario scenario;
};

/// The runs of a sweep in group-major, seed-minor order. `source` names the origin of the
/// settings in errors (the scenario file, or "--seeds").
/// @throws ConfigError (field sweep) if the sweep has more than kMaxSweepRuns runs or none.
std::vector<SweepRun> expand_sweep(const Scenario& base, const SweepConfig& sweep);

/// Applies one seed to a scenario (seed and the random road's seed), as aftc-sim --seed does.
void apply_seed(Scenario& s, std::uint64_t seed);

}  // namespace aftc
