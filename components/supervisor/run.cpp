// aftc-supervisor run: drives a scenario's cases over DDS in lockstep or real time and writes a
// run directory like aftc-sim's (report.json with a transport section, one CSV per case and/or
// run.mat as --format says).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>

#include "aftc/config/config_error.hpp"
#include "aftc/dds/convert.hpp"
#include "aftc/sim/mat_recording.hpp"
#include "aftc/sim/run_report.hpp"
#include "commands.hpp"
#include "stages.hpp"
#include "supervisor.hpp"

namespace aftc::supervisor {
namespace {

/// A case's status when its samples stopped coming (the components stalled or were lost).
constexpr int kStatusIncomplete = -300;

/// One `run`: its inputs, the link to the components and what the cases gave so far.
struct RunContext {
  RunContext(const CliOptions& options, const Scenario& scenario, const DesignResult& design_result, SupervisorLink& l)
      : o(options), s(scenario), design(design_result), link(l) {}
  const CliOptions& o;
  const Scenario& s;
  const DesignResult& design;
  SupervisorLink& link;
  std::string out_dir;
  RecordingFormat format = RecordingFormat::Csv;
  bool lockstep = true;
  unsigned base_run_id = 0;
  std::size_t expected = 0;  ///< samples per case
  std::chrono::steady_clock::time_point t_start;
  std::vector<CaseResult> results;
  nlohmann::ordered_json transport = nlohmann::ordered_json::array();
  int rc = app::kExitOk;
  int retries = 0;
};

/// The scenario of `run`: --rate overrides its rate_hz (and a record rate equal to it); a run
/// over DDS is sampled and records one sample per loop period.
Scenario load_run_scenario(const CliOptions& o) {
  Scenario s = load_scenario(o.run_scenario);
  if (o.common.rate_hz > 0) {
    if (s.record_rate_hz == s.rate_hz) s.record_rate_hz = o.common.rate_hz;
    s.rate_hz = o.common.rate_hz;
  }
  if (std::abs(s.record_rate_hz - s.rate_hz) > 1e-9) {
    throw ConfigError(o.run_scenario, "record_rate_hz", std::to_string(s.record_rate_hz),
                      "a run over DDS records one sample per loop period: record_rate_hz must equal rate_hz");
  }
  if (s.time_mode != TimeMode::Sampled) {
    throw ConfigError(o.run_scenario, "time_mode", to_string(s.time_mode), "a run over DDS is sampled");
  }
  return s;
}

/// Waits for the components and every data path before the first case (secure matching takes
/// up to seconds, and a lockstep sample written before its reader matched is never delivered).
/// A component whose readers still lack writers after --wait is reported, and the run goes on.
/// Returns -1 to go on, else the exit code.
int wait_for_data_paths(SupervisorLink& link, const CliOptions& o) {
  if (const auto missing = link.wait_alive(kComponents, o.wait_s); !missing.empty()) return not_found(missing, o.wait_s);
  const long long match_end = dds::monotonic_ns() + static_cast<long long>(o.wait_s * 1e9);
  while ((link.run_control_matched() < 3 || link.fault_matched() < 1) && dds::monotonic_ns() < match_end) {
    if (!app::sleep_unless_stopped(0.02)) return app::kExitFailure;
  }
  if (link.run_control_matched() < 3) return not_found({"run_control readers"}, o.wait_s);
  for (const auto& comp : kComponents) {
    const double left = std::max(0.1, (match_end - dds::monotonic_ns()) * 1e-9);
    if (!link.wait_health(comp, [](const aftc_msgs::ComponentHealth& h) { return h.unmatched_readers() == 0; }, left)) {
      spdlog::warn("{}: {} data reader(s) still without a writer after {:.1f} s; running anyway", comp,
                   link.health().at(comp).msg.unmatched_readers(), o.wait_s);
    }
  }
  return -1;
}

/// The case's fault schedule, each event acknowledged by the plant. False if one was not.
bool send_fault_schedule(RunContext& ctx, const SimCase& c, unsigned run_id) {
  for (std::size_t j = 0; j < ctx.s.faults.size(); ++j) {
    FaultEvent e = ctx.s.faults[j];
    e.id = "r" + std::to_string(run_id) + "-e" + std::to_string(j);
    aftc_msgs::FaultCommand fc = dds::to_fault_command(e, ctx.o.common.vehicle_id, run_id);
    ctx.link.send(fc);
    const bool acked = ctx.link.wait_health("plant", [&](const aftc_msgs::ComponentHealth& h) {
      return std::string(h.last_fault_command_id()) == e.id;
    }, ctx.o.timeout_s);
    if (!acked) {
      std::fprintf(stderr, "aftc-supervisor: plant did not acknowledge fault event %zu of case %s\n", j, c.name.c_str());
      return false;
    }
  }
  return true;
}

aftc_msgs::RunControl run_control_for(const RunContext& ctx, const SimCase& c, unsigned run_id, dds::RunAction action) {
  aftc_msgs::RunControl r;
  r.vehicle_id(ctx.o.common.vehicle_id);
  r.run_id(run_id);
  r.action(static_cast<unsigned char>(action));
  r.timing(static_cast<unsigned char>(ctx.lockstep ? dds::Timing::Lockstep : dds::Timing::Realtime));
  r.duration_s(ctx.s.duration_s);
  r.case_name(c.name);
  r.controller_type(dds::to_wire(c.controller));
  r.compensation_mode(dds::to_wire(c.compensation));
  r.rate_hz(ctx.s.rate_hz);
  r.reconfigure(c.reconfigure);
  r.preview(c.preview);
  return r;
}

/// Prepare, and wait until all three are ready for this run. A refusal undoes the prepare of
/// the others (Stop). Returns -1 when all are ready, else the exit code.
int prepare_case(RunContext& ctx, const SimCase& c, unsigned run_id) {
  aftc_msgs::RunControl control = run_control_for(ctx, c, run_id, dds::RunAction::Prepare);
  ctx.link.send(control);
  for (const auto& comp : kComponents) {
    const bool answered = ctx.link.wait_health(comp, [&](const aftc_msgs::ComponentHealth& h) {
      return h.run_id() == run_id || h.refused_run_id() == run_id;
    }, ctx.o.timeout_s);
    if (answered && ctx.link.health().at(comp).msg.refused_run_id() == run_id) {
      std::fprintf(stderr, "aftc-supervisor: %s refused case %s: %s\n", comp.c_str(), c.name.c_str(),
                   std::string(ctx.link.health().at(comp).msg.refusal_reason()).c_str());
      control.action(static_cast<unsigned char>(dds::RunAction::Stop));  // the others prepared it: undo
      ctx.link.send(control);
      deliver_before_exit(ctx.link);
      return app::kExitUsage;
    }
    if (!answered) {
      std::fprintf(stderr, "aftc-supervisor: %s did not get ready for case %s within %.1f s\n", comp.c_str(),
                   c.name.c_str(), ctx.o.timeout_s);
      return app::kExitNotFound;
    }
  }
  return -1;
}

/// The plant's refusal of run `run_id` (e.g. a restarted plant: the run began with another), if any.
std::optional<std::string> plant_refusal(const SupervisorLink& link, unsigned run_id) {
  const auto& health = link.health();
  const auto it = health.find("plant");
  if (it == health.end() || it->second.msg.refused_run_id() != run_id) return std::nullopt;
  return std::string(it->second.msg.refusal_reason());
}

/// The plant's report of run `run_id` failing (its integration), if it did.
std::optional<aftc_msgs::ComponentHealth> plant_failure(const SupervisorLink& link, unsigned run_id) {
  const auto health = link.health();
  const auto it = health.find("plant");
  if (it == health.end() || it->second.msg.failed_run_id() != run_id) return std::nullopt;
  return it->second.msg;
}

/// Records the running case through `recorder`: its CSV (if CSVs are written) and stamps grow
/// as the samples come, flushed every 100 ms, so that a killed supervisor leaves a valid
/// prefix (at most a torn last line, which readers drop). Returns true when every sample was
/// recorded; false when the components stopped delivering or the plant reported the run failed
/// (then the samples before the failure are recorded).
bool record_case(RunContext& ctx, CaseRecorder& recorder, unsigned run_id) {
  unsigned long long next = 0;
  std::vector<aftc_msgs::PlantTruth> chunk;
  while (true) {
    chunk.clear();
    const bool alive = ctx.link.poll_contiguous(next, 0.1, ctx.lockstep ? 10.0 : 2.0, chunk);
    for (const auto& m : chunk) recorder.add(m);
    if (!recorder.flush()) throw std::runtime_error("cannot write the recording of run " + std::to_string(run_id));
    if (recorder.samples() >= ctx.expected) return true;
    if (!alive) return false;
    // A failed plant sends no more samples: the truth it sent before its failure report is in.
    if (plant_failure(ctx.link, run_id) && chunk.empty()) return false;
    // Nor does a plant that refused the run (a new plant process: the run died with the old one).
    if (plant_refusal(ctx.link, run_id) && chunk.empty()) return false;
  }
}

/// The deadline misses of a case: counted from the arrival stamps in a real-time run (each one
/// an arrival gap longer than the deadline); a lockstep step has no deadline, so there they are
/// not applicable.
nlohmann::ordered_json deadline_entry(bool lockstep, const std::map<std::string, HealthEntry>& h) {
  if (lockstep) return "not applicable (lockstep: a step has no real-time deadline)";
  nlohmann::ordered_json out = {{"counted_from", "arrival stamps: gaps longer than the deadline"}};
  for (const char* name : {"plant", "controller", "observer"}) {
    if (!h.count(name)) continue;
    const auto& m = h.at(name).msg;
    if (!m.deadline_monitored()) {
      out[name] = "not monitored";
      continue;
    }
    out[name] = {{"reader", m.deadline_missed_reader()}, {"writer", m.deadline_missed_writer()},
                 {"deadline_ms", m.deadline_ms()}, {"longest_gap_ms", m.longest_gap_ms()}};
  }
  return out;
}

/// The case's transport figures for report.json; the plant's own real-time misses (samples it
/// published late, times it re-anchored its schedule) from its health at the end of the case.
nlohmann::ordered_json transport_entry(const SimCase& c, const TransportStats& stats, double wall, bool lockstep,
                                       const std::map<std::string, HealthEntry>& h, const StageReport& stages) {
  auto of = [&](const char* name, auto field) -> unsigned long long {
    return h.count(name) ? field(h.at(name).msg) : 0;
  };
  using Health = aftc_msgs::ComponentHealth;
  nlohmann::ordered_json e = {{"case", c.name},
          {"samples", stats.samples},
          {"missing_samples", stats.missing_truth},
          {"late_commands", stats.late_commands},
          {"plant_late_samples", of("plant", [](const Health& m) { return m.late_samples(); })},
          {"plant_schedule_overruns", of("plant", [](const Health& m) { return m.schedule_overruns(); })},
          {"wall_s", wall},
          {"steps_per_s", stats.samples / std::max(1e-9, wall)},
          {"sensor_to_command_us", {{"p50", stats.sensor_to_command_us.p50},
                                    {"p99", stats.sensor_to_command_us.p99},
                                    {"p999", stats.sensor_to_command_us.p999},
                                    {"max", stats.sensor_to_command_us.max}}},
          {"deadline_missed", deadline_entry(lockstep, h)}};
  const nlohmann::ordered_json stage_figures = to_json(stages);
  for (const auto& [key, value] : stage_figures.items()) e[key] = value;
  return e;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// run.mat (with every case so far) and report.json, both atomically: a killed supervisor keeps
/// the finished cases.
void write_run_files(const RunContext& ctx, nlohmann::ordered_json report) {
  annotate_recordings(report, ctx.format, ctx.results);
  if (writes_mat(ctx.format)) {
    const std::string path = ctx.out_dir + "/" + kMatFileName;
    if (write_run_mat(path, report, ctx.results).mat73) {
      std::fprintf(stderr, "aftc-supervisor: %s written as MATLAB 7.3 (HDF5): a case exceeds what a MATLAB 5 variable holds\n",
                   path.c_str());
    }
  }
  write_file_atomically(ctx.out_dir + "/report.json", report.dump(2) + "\n");
}

/// A recorded case: transport figures, its line on stdout, report.json so far.
void finish_case(RunContext& ctx, CaseResult result, const TransportStats& stats, double wall, const StageReport& stages) {
  ctx.transport.push_back(transport_entry(result.sim_case, stats, wall, ctx.lockstep, ctx.link.health(), stages));
  std::printf("case %-16s %zu samples in %.2f s (%.0f steps/s), %zu late commands, latency p50 %.0f us p99 %.0f us\n",
              result.sim_case.name.c_str(), stats.samples, wall, stats.samples / std::max(1e-9, wall), stats.late_commands,
              stats.sensor_to_command_us.p50, stats.sensor_to_command_us.p99);
  std::fflush(stdout);
  ctx.results.push_back(std::move(result));
  auto partial = make_report(ctx.s, ctx.design, ctx.results, seconds_since(ctx.t_start));
  partial["transport"] = {{"timing", ctx.o.timing}, {"domain", ctx.o.common.domain}, {"cases", ctx.transport}};
  write_run_files(ctx, std::move(partial));
}

/// Where a case that stopped delivering stands: the last truth's stage stamps (how far its
/// step got) and each component's own count, so that a stall can be traced to its stage.
void report_stall(const RunContext& ctx, const std::optional<aftc_msgs::PlantTruth>& last, unsigned run_id) {
  std::string where = "no truth sample recorded";
  if (last) {
    const aftc_msgs::PlantTruth& m = *last;
    const long long t0 = m.sample_stamp_ns();
    auto rel = [&](long long t) { return t > 0 ? std::to_string((t - t0) / 1000) + " us" : std::string("-"); };
    where = "last truth " + std::to_string(m.seq()) + ": sample published +0, at the controller " +
            rel(m.ctrl_sample_received_ns()) + ", estimate there " + rel(m.ctrl_estimate_received_ns()) +
            ", command published " + rel(m.command_stamp_ns()) + ", at the plant " + rel(m.command_received_ns()) +
            ", step done " + rel(m.step_end_ns());
  }
  std::string seqs;
  for (const auto& [name, e] : ctx.link.health()) {
    seqs += " " + name + " run " + std::to_string(e.msg.run_id()) + " seq " + std::to_string(e.msg.seq()) + ";";
  }
  std::fprintf(stderr, "aftc-supervisor: run %u stalled: %s; health:%s\n", run_id, where.c_str(), seqs.c_str());
}

/// Attempt `attempt` of case i: fault schedule, prepare, start, record. Returns -1 when the
/// case is done (its result kept) or, for a stalled lockstep attempt, to be run again (`retry`);
/// else the exit code to return at once.
int run_attempt(RunContext& ctx, std::size_t i, int attempt, bool& retry) {
  const SimCase& c = ctx.s.cases[i];
  const unsigned run_id = ctx.base_run_id + static_cast<unsigned>(i) * 10 + static_cast<unsigned>(attempt) + 1;
  if (c.fault && !send_fault_schedule(ctx, c, run_id)) return app::kExitNotFound;
  if (const int rc = prepare_case(ctx, c, run_id); rc >= 0) return rc;
  CaseRecorderOptions recorder_options;
  if (writes_csv(ctx.format)) recorder_options.csv_path = ctx.out_dir + "/" + c.name + ".csv";
  std::filesystem::create_directories(ctx.out_dir + "/stamps");
  recorder_options.stamps_path = ctx.out_dir + "/stamps/" + c.name + ".csv";
  recorder_options.keep_records = writes_mat(ctx.format);  // run.mat is written from the records
  recorder_options.fault_unit_n = ctx.design.config.design.fault_gain_n;
  recorder_options.expected = ctx.expected;
  CaseRecorder recorder(ctx.s, c, recorder_options);
  ctx.link.start_recording(run_id);
  aftc_msgs::RunControl start = run_control_for(ctx, c, run_id, dds::RunAction::Start);
  ctx.link.send(start);
  const auto t_case = std::chrono::steady_clock::now();
  const bool complete = record_case(ctx, recorder, run_id);
  const double wall = seconds_since(t_case);
  ctx.link.stop_recording();
  CaseRecording recording = recorder.finish();
  const TransportStats& stats = recording.stats;
  CaseResult result;
  result.sim_case = c;
  result.records = std::move(recording.records);
  result.streamed_samples = stats.samples;
  result.metrics = recording.metrics;
  const StageReport& stages = recording.stages;
  if (!complete) {
    if (const auto failure = plant_failure(ctx.link, run_id)) {
      // Deterministic: a lockstep run would fail again. The case carries the solver's code, as in aftc-sim.
      std::fprintf(stderr, "aftc-supervisor: case %s failed: plant %s\n", c.name.c_str(),
                   std::string(failure->detail()).c_str());
      result.status = failure->failure_code() != 0 ? failure->failure_code() : kStatusIncomplete;
      ctx.rc = app::kExitFailure;
      finish_case(ctx, std::move(result), stats, wall, stages);
      return -1;
    }
    std::fprintf(stderr, "aftc-supervisor: case %s incomplete: %zu of %zu samples recorded (run %u)\n",
                 c.name.c_str(), stats.samples, ctx.expected, run_id);
    if (const auto refusal = plant_refusal(ctx.link, run_id)) {
      std::fprintf(stderr, "aftc-supervisor: the plant refused run %u: %s\n", run_id, refusal->c_str());
    }
    report_stall(ctx, recording.last, run_id);
    // Lockstep is deterministic: a stalled case (no progress for 10 s) is run once more from
    // scratch with a new run id; the result is the same, and the retry is reported.
    if (ctx.lockstep && attempt == 0 && !app::stop_requested()) {
      ++ctx.retries;
      std::fprintf(stderr, "aftc-supervisor: lockstep stalled at sample %zu: running case %s again\n",
                   stats.samples, c.name.c_str());
      retry = true;
      return -1;
    }
    result.status = kStatusIncomplete;
    ctx.rc = app::kExitFailure;
  }
  finish_case(ctx, std::move(result), stats, wall, stages);
  return -1;
}

/// After the cases: stop the components, the final report.json, the tables.
int finish_run(RunContext& ctx) {
  aftc_msgs::RunControl stop;
  stop.vehicle_id(ctx.o.common.vehicle_id);
  stop.action(static_cast<unsigned char>(dds::RunAction::Stop));
  ctx.link.send(stop);
  auto report = make_report(ctx.s, ctx.design, ctx.results, seconds_since(ctx.t_start));
  report["transport"] = {{"timing", ctx.o.timing}, {"domain", ctx.o.common.domain}, {"lockstep_retries", ctx.retries},
                         {"cases", ctx.transport}};
  write_run_files(ctx, std::move(report));
  deliver_before_exit(ctx.link);  // the recording is on disk first; then the stop, delivered
  if (app::stop_requested()) {
    std::fprintf(stderr, "aftc-supervisor: interrupted; %zu case(s) written to %s\n", ctx.results.size(),
                 ctx.out_dir.c_str());
    ctx.rc = 130;
  }
  print_tables(std::cout, ctx.s, ctx.results);
  std::cout << "\nrun directory " << ctx.out_dir << "\n";
  return ctx.rc;
}

}  // namespace

int cmd_run(const CliOptions& o) {
  const Scenario s = load_run_scenario(o);
  // --config wins over the scenario's vehicle, as for the components that `launch` starts.
  const DesignResult design = app::load_design(o.common, o.common.config.empty() ? s.vehicle : load_vehicle_config(o.common.config));
  const std::string out_dir = o.out_dir.empty() ? "out/" + s.name + "-dds" : o.out_dir;
  std::filesystem::create_directories(out_dir);

  dds::Participant p(app::participant_options(o.common, "supervisor"));
  LinkOptions link_options;
  link_options.record_truth = true;
  SupervisorLink link(p, o.common.vehicle_id, link_options);
  if (const int rc = wait_for_data_paths(link, o); rc >= 0) return rc;

  RunContext ctx(o, s, design, link);
  ctx.out_dir = out_dir;
  ctx.format = parse_recording_format(o.format);
  ctx.lockstep = o.timing == "lockstep";
  ctx.base_run_id = static_cast<unsigned>((std::time(nullptr) % 400000) * 10000);
  ctx.expected = static_cast<std::size_t>(std::llround(s.duration_s * s.rate_hz));
  ctx.t_start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < s.cases.size() && !app::stop_requested(); ++i) {
    for (int attempt = 0; attempt < (ctx.lockstep ? 2 : 1); ++attempt) {
      bool retry = false;
      if (const int rc = run_attempt(ctx, i, attempt, retry); rc >= 0) return rc;
      if (!retry) break;
    }
    // A case the components could not deliver ends the run; a case whose plant failed is a
    // result like aftc-sim's (the next case starts afresh).
    if (!ctx.results.empty() && ctx.results.back().status == kStatusIncomplete) break;
  }
  return finish_run(ctx);
}

}  // namespace aftc::supervisor
