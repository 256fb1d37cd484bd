#include "aftc/sim/sweep.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "aftc/config/config_error.hpp"

namespace aftc {

namespace {

constexpr std::uint64_t kMaxSeed = 2147483647;  // a scenario's seed is a non-negative int

std::uint64_t parse_seed(const std::string& text, const std::string& part) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
    throw InvalidSetting("seeds", "'" + part + "' is not a seed or a range a-b of seeds (non-negative integers)");
  }
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  if (errno != 0 || v > kMaxSeed) throw InvalidSetting("seeds", "'" + part + "': seeds must be below 2^31");
  return v;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string number_text(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

}  // namespace

std::vector<std::uint64_t> parse_seed_list(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream in(text);
  std::string part;
  bool any = false;
  while (std::getline(in, part, ',')) {
    part = trimmed(part);
    any = true;
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      seeds.push_back(parse_seed(part, part));
      continue;
    }
    const std::uint64_t a = parse_seed(trimmed(part.substr(0, dash)), part);
    const std::uint64_t b = parse_seed(trimmed(part.substr(dash + 1)), part);
    if (b < a) throw InvalidSetting("seeds", "the range '" + part + "' is empty (its end is below its start)");
    if (b - a >= kMaxSweepRuns) {
      throw InvalidSetting("seeds", "the range '" + part + "' has " + std::to_string(b - a + 1) + " seeds; at most " +
                                        std::to_string(kMaxSweepRuns) + " runs");
    }
    for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
    if (seeds.size() > kMaxSweepRuns) break;
  }
  if (!any || seeds.empty()) throw InvalidSetting("seeds", "no seed given");
  return seeds;
}

void apply_seed(Scenario& s, std::uint64_t seed) {
  s.seed = seed;
  s.road.seed = seed;
}

SweepConfig read_sweep(const YamlMap& m, const Scenario& s) {
  m.reject_unknown({"seeds", "speeds_kmh", "road_classes", "fault_scales"});
  SweepConfig c;
  if (m.has("seeds")) {
    const YAML::Node n = m.node()["seeds"];
    std::string text;
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) text += (i ? "," : "") + yaml_text(n[i]);
    } else {
      text = yaml_text(n);
    }
    try {
      c.seeds = parse_seed_list(text);
    } catch (const InvalidSetting& e) {
      m.fail("seeds", text, e.reason());
    }
  }
  auto numbers = [&](const std::string& key, std::vector<double>& out, auto ok, const std::string& requirement) {
    if (!m.has(key)) return;
    const YAML::Node n = m.node()[key];
    if (!n.IsSequence() || n.size() == 0) m.fail(key, yaml_text(n), "must be a non-empty list");
    for (std::size_t i = 0; i < n.size(); ++i) {
      double v = 0;
      try {
        v = n[i].as<double>();
      } catch (const YAML::Exception&) {
        m.fail(key, yaml_text(n[i]), "must be a list of numbers");
      }
      if (!std::isfinite(v) || !ok(v)) m.fail(key, yaml_text(n[i]), requirement);
      out.push_back(v);
    }
  };
  numbers("speeds_kmh", c.speeds_kmh, [](double v) { return v > 0 && v <= 400; }, "speeds must be in (0, 400] km/h");
  numbers("fault_scales", c.fault_scales, [](double v) { return v >= 0 && v <= 1000; }, "factors must be in [0, 1000]");
  if (m.has("road_classes")) {
    const YAML::Node n = m.node()["road_classes"];
    if (!n.IsSequence() || n.size() == 0) m.fail("road_classes", yaml_text(n), "must be a non-empty list");
    if (s.road.type != "random") m.fail("road_classes", yaml_text(n), "road classes need a random road (road.type is " + s.road.type + ")");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = yaml_text(n[i]);
      try {
        (void)iso8608_roughness(k);
      } catch (const std::invalid_argument&) {
        m.fail("road_classes", k, "must be ISO 8608 classes A..H");
      }
      c.road_classes.push_back(k);
    }
  }
  std::size_t runs = 1;
  for (std::size_t k : {c.seeds.size(), c.speeds_kmh.size(), c.road_classes.size(), c.fault_scales.size()}) {
    runs *= std::max<std::size_t>(1, k);
    if (runs > kMaxSweepRuns) break;
  }
  if (runs > kMaxSweepRuns) {
    m.fail("seeds", "", "the sweep has more than " + std::to_string(kMaxSweepRuns) + " runs (the product of its lists)");
  }
  return c;
}

std::vector<SweepRun> expand_sweep(const Scenario& base, const SweepConfig& sweep) {
  const std::vector<std::uint64_t> seeds = sweep.seeds.empty() ? std::vector<std::uint64_t>{base.seed} : sweep.seeds;
  const std::vector<double> speeds = sweep.speeds_kmh.empty() ? std::vector<double>{base.road.speed_m_s * 3.6} : sweep.speeds_kmh;
  const std::vector<std::string> classes = sweep.road_classes.empty() ? std::vector<std::string>{""} : sweep.road_classes;
  const std::vector<double> scales = sweep.fault_scales.empty() ? std::vector<double>{1.0} : sweep.fault_scales;
  const double runs = static_cast<double>(seeds.size()) * speeds.size() * classes.size() * scales.size();
  if (runs > static_cast<double>(kMaxSweepRuns)) {
    throw ConfigError(base.source_path, "sweep", number_text(runs), "at most " + std::to_string(kMaxSweepRuns) + " runs");
  }
  std::vector<SweepRun> out;
  for (double speed : speeds) {
    for (const std::string& k : classes) {
      for (double scale : scales) {
        std::string group;
        auto part = [&](const std::string& p) { group += (group.empty() ? "" : "_") + p; };
        if (!sweep.speeds_kmh.empty()) part("speed-" + number_text(speed) + "kmh");
        if (!sweep.road_classes.empty()) part("class-" + k);
        if (!sweep.fault_scales.empty()) part("fault-x" + number_text(scale));
        for (std::uint64_t seed : seeds) {
          SweepRun r;
          r.group = group.empty() ? "all" : group;
          r.name = (group.empty() ? "" : group + "_") + "seed-" + std::to_string(seed);
          r.seed = seed;
          r.speed_kmh = speed;
          r.road_class = k;
          r.fault_scale = scale;
          r.scenario = base;
          r.scenario.sweep = {};
          apply_seed(r.scenario, seed);
          if (!sweep.speeds_kmh.empty()) r.scenario.road.speed_m_s = speed / 3.6;
          if (!k.empty()) {
            r.scenario.road.iso_class = k;
            r.scenario.road.roughness_gq_m3 = 0;
          }
          for (FaultEvent& e : r.scenario.faults) {
            if (e.kind == FaultKind::Ramp || e.kind == FaultKind::Offset) e.value *= scale;
          }
          out.push_back(std::move(r));
        }
      }
    }
  }
  return out;
}

}  // namespace aftc
