#include "aftc/sim/shard.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "aftc/config/config_error.hpp"

namespace aftc {

namespace {

constexpr const char* kFormat = "aftc-partial-summary";
constexpr int kVersion = 1;

/// JSON has no NaN or infinity: those are written as strings.
nlohmann::ordered_json value_json(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
}
double value_from_json(const nlohmann::ordered_json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string t = j.get<std::string>();
  if (t == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (t == "inf") return std::numeric_limits<double>::infinity();
  if (t == "-inf") return -std::numeric_limits<double>::infinity();
  throw std::invalid_argument("'" + t + "' is not a number");
}

std::string names(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

Shard make_shard(std::size_t index, std::size_t count) {
  if (count < 1) throw InvalidSetting("shard", "the number of shards must be at least 1");
  if (index >= count) {
    throw InvalidSetting("shard", "shard " + std::to_string(index) + " of " + std::to_string(count) +
                                      ": shards are numbered 0 to " + std::to_string(count - 1));
  }
  return {index, count};
}

std::string to_string(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

std::vector<std::size_t> shard_runs(std::size_t runs, const Shard& s) {
  std::vector<std::size_t> out;
  for (std::size_t i = s.index; i < runs; i += s.count) out.push_back(i);
  return out;
}

std::string fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

nlohmann::ordered_json to_json(const PartialSummary& p) {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["study_id"] = p.study_id;
  j["scenario"] = p.scenario;
  j["runs"] = p.runs;
  j["cases_per_run"] = p.cases_per_run;
  j["sweep"] = p.sweep;
  j["shard"] = {{"index", p.shard.index}, {"count", p.shard.count}};
  std::size_t complete = 0;
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const StudyRun& r : p.entries) {
    nlohmann::ordered_json cases = nlohmann::ordered_json::array();
    for (const auto& [name, metrics] : r.metrics) {
      nlohmann::ordered_json m = nlohmann::ordered_json::object();
      for (const auto& [k, v] : metrics) m[k] = value_json(v);
      cases.push_back({{"name", name}, {"metrics", m}});
    }
    entries.push_back({{"index", r.index}, {"name", r.name}, {"group", r.group}, {"complete", r.complete}, {"cases", cases}});
    complete += r.complete ? 1 : 0;
  }
  j["complete_runs"] = complete;
  j["run_entries"] = entries;
  return j;
}

PartialSummary partial_from_json(const nlohmann::ordered_json& j, const std::string& source) {
  std::string field = "format";
  try {
    const std::string format = j.at("format").get<std::string>();
    if (format != kFormat) throw ConfigError(source, "format", format, std::string("not a partial summary (") + kFormat + ")");
    field = "version";
    if (j.at("version").get<int>() != kVersion) {
      throw ConfigError(source, "version", j.at("version").dump(), "this aftc-sim reads version " + std::to_string(kVersion));
    }
    PartialSummary p;
    for (const char* f : {"study_id", "scenario", "runs", "cases_per_run", "sweep", "shard"}) {
      field = f;
      (void)j.at(f);
    }
    p.study_id = j["study_id"].get<std::string>();
    p.scenario = j["scenario"].get<std::string>();
    p.runs = j["runs"].get<std::size_t>();
    p.cases_per_run = j["cases_per_run"].get<std::size_t>();
    p.sweep = j["sweep"];
    field = "shard";
    try {
      p.shard = make_shard(j["shard"].at("index").get<std::size_t>(), j["shard"].at("count").get<std::size_t>());
    } catch (const InvalidSetting& e) {
      throw ConfigError(source, "shard", j["shard"].dump(), e.reason());
    }
    field = "run_entries";
    for (const auto& e : j.at("run_entries")) {
      StudyRun r;
      r.index = e.at("index").get<std::size_t>();
      r.name = e.at("name").get<std::string>();
      r.group = e.at("group").get<std::string>();
      r.complete = e.at("complete").get<bool>();
      for (const auto& c : e.at("cases")) {
        std::map<std::string, double> m;
        for (const auto& [k, v] : c.at("metrics").items()) m[k] = value_from_json(v);
        r.metrics.emplace_back(c.at("name").get<std::string>(), std::move(m));
      }
      p.entries.push_back(std::move(r));
    }
    return p;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(source, field, "", std::string("not a valid partial summary: ") + e.what());
  }
}

PartialSummary merge_shards(const std::vector<std::pair<std::string, PartialSummary>>& shards) {
  if (shards.empty()) throw MergeError("no shards given");
  std::vector<std::string> problems;
  const auto& [first_dir, first] = shards.front();
  auto identity = [](const PartialSummary& p) {
    return "scenario " + p.scenario + ", study " + p.study_id + ", " + std::to_string(p.runs) + " runs in " +
           std::to_string(p.shard.count) + " shards";
  };
  std::map<std::size_t, std::string> seen;  // shard index -> directory
  PartialSummary whole = first;
  whole.shard = {};
  whole.entries.clear();
  for (const auto& [dir, p] : shards) {
    if (p.study_id != first.study_id || p.runs != first.runs || p.shard.count != first.shard.count ||
        p.scenario != first.scenario || p.cases_per_run != first.cases_per_run) {
      problems.push_back(dir + ": a shard of another sweep (" + identity(p) + "); " + first_dir + " is of " + identity(first));
      continue;
    }
    const std::string label = "shard " + to_string(p.shard) + " (" + dir + ")";
    if (seen.count(p.shard.index)) {
      problems.push_back("shard " + to_string(p.shard) + " given twice: " + seen[p.shard.index] + " and " + dir);
      continue;
    }
    seen[p.shard.index] = dir;
    const std::vector<std::size_t> own = shard_runs(p.runs, p.shard);
    std::vector<std::size_t> listed;
    for (const StudyRun& r : p.entries) listed.push_back(r.index);
    if (listed != own) {
      problems.push_back(label + ": lists runs that are not those of shard " + to_string(p.shard));
      continue;
    }
    std::vector<std::string> incomplete;
    for (const StudyRun& r : p.entries) {
      if (!r.complete) incomplete.push_back(r.name);
    }
    if (!incomplete.empty()) {
      problems.push_back(label + ": " + std::to_string(incomplete.size()) + " run(s) not complete: " + names(incomplete));
    }
  }
  std::vector<std::string> missing;
  for (std::size_t k = 0; k < first.shard.count; ++k) {
    if (!seen.count(k)) missing.push_back(to_string(Shard{k, first.shard.count}));
  }
  if (!missing.empty()) problems.push_back("missing shard(s) " + names(missing) + " of " + identity(first));
  if (!problems.empty()) {
    std::string text;
    for (const auto& s : problems) text += (text.empty() ? "" : "\n") + s;
    throw MergeError(text);
  }
  whole.entries.resize(first.runs);
  for (const auto& [dir, p] : shards) {
    for (const StudyRun& r : p.entries) whole.entries[r.index] = r;
  }
  return whole;
}

StudySummary summarize(const PartialSummary& study) {
  BatchSummary summary;
  StudySummary out;
  nlohmann::ordered_json dirs = nlohmann::ordered_json::array();
  for (const StudyRun& r : study.entries) {
    if (!r.complete) continue;
    summary.add(r.group, r.metrics);
    dirs.push_back(r.name);
    ++out.complete_runs;
  }
  nlohmann::ordered_json& j = out.json;
  j["scenario"] = study.scenario;
  j["runs"] = study.runs;
  j["complete_runs"] = out.complete_runs;
  j["sweep"] = study.sweep;
  j["run_directories"] = dirs;
  j["groups"] = summary.to_json()["groups"];
  std::ostringstream table;
  table << "Study " << study.scenario << ": " << out.complete_runs << " of " << study.runs << " run(s) complete, "
        << study.cases_per_run << " case(s) each\n\n";
  summary.print_table(table);
  out.table = table.str();
  return out;
}

}  // namespace aftc
