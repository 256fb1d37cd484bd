// Shards of a study: the split (every run in exactly one shard, independent of anything but K and
// N), the partial summaries' round trip through their JSON, and the merge: any split, in any
// order of the shards, gives the whole study's summary bit for bit; shards that do not make one
// complete study are refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "aftc/config/config_error.hpp"
#include "aftc/sim/shard.hpp"

using namespace aftc;

namespace {

/// A study of `runs` runs in 3 groups (group-major like expand_sweep), 2 cases, metrics of very
/// different magnitudes so that the order of the additions shows in the last bits; some failed
/// cases and some incomplete runs only if asked.
PartialSummary synthetic_study(std::size_t runs, std::mt19937_64& rng) {
  PartialSummary p;
  p.study_id = "0123456789abcdef";
  p.scenario = "synthetic";
  p.runs = runs;
  p.cases_per_run = 2;
  p.sweep = {{"seeds", {1, 2, 3}}};
  std::lognormal_distribution<double> size(0.0, 3.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < runs; ++i) {
    StudyRun r;
    r.index = i;
    r.group = "speed-" + std::to_string(10 * (1 + 3 * i / runs)) + "kmh";
    r.name = r.group + "_seed-" + std::to_string(i);
    r.complete = true;
    for (const char* c : {"I_fault", "II_fault"}) {
      std::map<std::string, double> m;
      if (unit(rng) > 0.1) {  // one case in ten failed: no metrics
        m["rms.zs_ddot"] = size(rng);
        m["peak.zs_ddot"] = 1e6 * size(rng) + unit(rng);
        m["comfort.zs_ddot_wk_rms"] = 1e-9 * size(rng);
        if (unit(rng) > 0.3) m["detection_delay_s"] = 0.01 * unit(rng);
      }
      r.metrics.emplace_back(c, m);
    }
    p.entries.push_back(std::move(r));
  }
  return p;
}

/// The shards of a study, each through its JSON text as a shard writes it and merge reads it.
std::vector<std::pair<std::string, PartialSummary>> split(const PartialSummary& whole, std::size_t n) {
  std::vector<std::pair<std::string, PartialSummary>> shards;
  for (std::size_t k = 0; k < n; ++k) {
    PartialSummary p = whole;
    p.shard = make_shard(k, n);
    p.entries.clear();
    for (std::size_t i : shard_runs(whole.runs, p.shard)) p.entries.push_back(whole.entries[i]);
    const std::string dir = "shards/" + std::to_string(k);
    shards.emplace_back(dir, partial_from_json(nlohmann::ordered_json::parse(to_json(p).dump(1)), dir));
  }
  return shards;
}

std::string merge_error(const std::vector<std::pair<std::string, PartialSummary>>& shards) {
  try {
    merge_shards(shards);
  } catch (const MergeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ShardSplit, EveryRunInExactlyOneShardRoundRobin) {
  for (std::size_t runs : {1u, 2u, 7u, 16u, 100u}) {
    for (std::size_t n : {1u, 2u, 3u, 4u, 16u, 17u, 40u}) {
      std::vector<int> seen(runs, 0);
      std::size_t smallest = runs, largest = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const auto mine = shard_runs(runs, make_shard(k, n));
        EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
        for (std::size_t i : mine) {
          ASSERT_LT(i, runs);
          EXPECT_EQ(i % n, k);
          ++seen[i];
        }
        smallest = std::min(smallest, mine.size());
        largest = std::max(largest, mine.size());
      }
      EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; })) << runs << " runs, " << n;
      EXPECT_LE(largest - smallest, 1u) << "unbalanced: " << runs << " runs in " << n << " shards";
    }
  }
  EXPECT_EQ(shard_runs(10, make_shard(1, 4)), (std::vector<std::size_t>{1, 5, 9}));
  EXPECT_EQ(to_string(make_shard(2, 5)), "2/5");
  EXPECT_THROW(make_shard(0, 0), InvalidSetting);
  EXPECT_THROW(make_shard(4, 4), InvalidSetting);
}

TEST(ShardMerge, AnySplitGivesTheSameSummaryBitForBit) {
  std::mt19937_64 rng(20261223);
  for (int trial = 0; trial < 25; ++trial) {
    const std::size_t runs = 1 + rng() % 60;
    const PartialSummary whole = synthetic_study(runs, rng);
    const StudySummary one_host = summarize(whole);
    ASSERT_EQ(one_host.complete_runs, runs);
    const std::size_t n = 1 + rng() % (runs + 3);  // also more shards than runs: some empty
    auto shards = split(whole, n);
    std::shuffle(shards.begin(), shards.end(), rng);  // the order the directories are given in
    const StudySummary merged = summarize(merge_shards(shards));
    EXPECT_EQ(merged.json.dump(), one_host.json.dump()) << runs << " runs in " << n << " shards";
    EXPECT_EQ(merged.table, one_host.table) << runs << " runs in " << n << " shards";
  }
}

TEST(ShardMerge, TheFoldIsTheStatisticsOfTheValues) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> d(1e4, 3.0);  // a large mean: a naive sum of squares would lose digits
  std::vector<double> v(1000);
  for (double& x : v) x = d(rng);
  const Statistics s = statistics(v);
  double mean = 0, ss = 0;
  for (double x : v) mean += x / v.size();
  for (double x : v) ss += (x - mean) * (x - mean);
  EXPECT_NEAR(s.mean, mean, 1e-12 * mean);
  EXPECT_NEAR(s.sd, std::sqrt(ss / (v.size() - 1)), 1e-9 * s.sd);
  EXPECT_EQ(s.min, *std::min_element(v.begin(), v.end()));
  EXPECT_EQ(s.max, *std::max_element(v.begin(), v.end()));
  Accumulator a, b;  // two halves combined (Chan): the same figures within rounding
  for (std::size_t i = 0; i < v.size(); ++i) (i < 400 ? a : b).combine(Accumulator::of(v[i]));
  a.combine(b);
  EXPECT_EQ(a.n, v.size());
  EXPECT_NEAR(a.statistics().sd, s.sd, 1e-9 * s.sd);
}

TEST(ShardMerge, RefusesShardsThatAreNotOneCompleteStudy) {
  std::mt19937_64 rng(3);
  const PartialSummary whole = synthetic_study(16, rng);
  const auto shards = split(whole, 4);

  auto dup = shards;
  dup[2] = shards[1];
  dup[2].first = "elsewhere/1";
  std::string e = merge_error(dup);
  EXPECT_NE(e.find("shard 1/4 given twice: shards/1 and elsewhere/1"), std::string::npos) << e;
  EXPECT_NE(e.find("missing shard(s) 2/4"), std::string::npos) << e;

  auto missing = shards;
  missing.erase(missing.begin() + 3);
  missing.erase(missing.begin());
  e = merge_error(missing);
  EXPECT_NE(e.find("missing shard(s) 0/4, 3/4"), std::string::npos) << e;

  auto other = shards;
  other[3].second.study_id = "fedcba9876543210";
  other[3].first = "other-study/3";
  e = merge_error(other);
  EXPECT_NE(e.find("other-study/3: a shard of another sweep"), std::string::npos) << e;
  EXPECT_NE(e.find("fedcba9876543210"), std::string::npos) << e;

  auto incomplete = shards;
  incomplete[1].second.entries[0].complete = false;  // runs 1 and 9 of shard 1 cut short
  incomplete[1].second.entries[2].complete = false;
  e = merge_error(incomplete);
  EXPECT_NE(e.find("shard 1/4 (shards/1): 2 run(s) not complete: " + whole.entries[1].name + ", " + whole.entries[9].name),
            std::string::npos)
      << e;

  auto foreign = shards;
  foreign[0].second.entries.pop_back();
  e = merge_error(foreign);
  EXPECT_NE(e.find("shard 0/4 (shards/0): lists runs that are not those of shard 0/4"), std::string::npos) << e;

  EXPECT_EQ(merge_error(shards), "");
  EXPECT_THROW(merge_shards({}), MergeError);
}

TEST(ShardMerge, PartialSummaryFilesAreChecked) {
  std::mt19937_64 rng(5);
  PartialSummary p = synthetic_study(3, rng);
  p.entries[0].metrics[0].second["rms.zs_ddot"] = std::nan("");  // no NaN in JSON: kept as text
  const PartialSummary back = partial_from_json(nlohmann::ordered_json::parse(to_json(p).dump()), "x.json");
  EXPECT_TRUE(std::isnan(back.entries[0].metrics[0].second.at("rms.zs_ddot")));
  EXPECT_EQ(back.entries[1].metrics, p.entries[1].metrics);

  auto refused = [](nlohmann::ordered_json j, const std::string& field) {
    try {
      partial_from_json(j, "shard/partial-summary.json");
      ADD_FAILURE() << "accepted: " << j.dump().substr(0, 200);
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find("shard/partial-summary.json"), std::string::npos) << e.what();
    }
  };
  nlohmann::ordered_json j = to_json(p);
  refused({{"format", "aftc-report"}}, "format");
  nlohmann::ordered_json v = j;
  v["version"] = 2;
  refused(v, "version");
  nlohmann::ordered_json s = j;
  s["shard"] = {{"index", 3}, {"count", 3}};
  refused(s, "shard");
  nlohmann::ordered_json r = j;
  r["run_entries"][0].erase("complete");
  refused(r, "run_entries");
  nlohmann::ordered_json n = j;
  n.erase("study_id");
  refused(n, "study_id");
}
