#include "case_recorder.hpp"

#include <stdexcept>

#include "aftc/dds/convert.hpp"
#include "aftc/sim/run_report.hpp"

namespace aftc::supervisor {

SimRecord to_record(const aftc_msgs::PlantTruth& m, double fault_unit_n) {
  SimRecord r;
  r.t = m.t_s();
  r.road_f = m.road()[0];
  r.road_r = m.road()[1];
  for (int i = 0; i < 4; ++i) r.y[i] = m.y()[i];
  r.truth = dds::to_core(m);
  const PlantTruth& s = r.truth;
  // The force really applied decides the record: if the plant held the previous command, the
  // record shows the held command.
  r.u = s.u_cmd;
  r.uN = {m.uN()[0], m.uN()[1]};
  r.uC = {m.uC()[0], m.uC()[1]};
  r.f_true = {s.fault_n[0] / fault_unit_n, s.fault_n[1] / fault_unit_n};
  r.f_hat = {m.f_hat_used()[0], m.f_hat_used()[1]};
  r.detected = m.fault_detected();
  r.compensation_on = m.compensation_on();
  r.estimate_valid = m.estimate_valid();
  r.estimate_age = static_cast<long long>(m.seq()) - static_cast<long long>(m.estimate_seq());
  r.command_late = m.command_late();
  r.command_missing = m.command_missing();
  r.stamp_ns = m.sample_stamp_ns();
  r.isolation = dds::isolation_of(m);
  r.reconfigured = {m.reconfigured()[0], m.reconfigured()[1]};
  r.command_seen = {m.command_seen()[0], m.command_seen()[1]};
  r.limited = {m.limited()[0], m.limited()[1]};
  r.preview = {m.preview()[0], m.preview()[1]};
  r.preview_weight = m.preview_weight();
  r.preview_confidence = m.preview_confidence();
  r.preview_state = m.preview_state() <= 7 ? static_cast<PreviewState>(m.preview_state()) : PreviewState::Off;
  r.road_height_front = m.road_estimate();
  r.speed_measured = m.speed_measured();
  return r;
}

namespace {

/// Opens `path` for writing with a 1 MiB buffer and writes `header` and a newline.
std::FILE* open_csv(const std::string& path, const std::string& header, std::vector<char>& buffer) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  buffer.resize(1 << 20);
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  std::fputs(header.c_str(), f);
  std::fputc('\n', f);
  return f;
}

bool write_line(std::FILE* f, const std::string& line) {
  return std::fwrite(line.data(), 1, line.size(), f) == line.size() && std::fputc('\n', f) != EOF;
}

}  // namespace

CaseRecorder::CaseRecorder(const Scenario& s, const SimCase& sim_case, CaseRecorderOptions options)
    : options_(std::move(options)), metrics_(CaseMetricsAccumulator::for_case(s, sim_case)) {
  if (!options_.csv_path.empty()) csv_ = open_csv(options_.csv_path, csv_header(), csv_buffer_);
  if (!options_.stamps_path.empty()) stamps_ = open_csv(options_.stamps_path, stamps_header(), stamps_buffer_);
  if (options_.keep_records) records_.reserve(options_.expected);
}

CaseRecorder::~CaseRecorder() {
  if (csv_) std::fclose(csv_);
  if (stamps_) std::fclose(stamps_);
}

bool CaseRecorder::add(const aftc_msgs::PlantTruth& m) {
  if (pending_) account(*pending_, m.seq() == pending_->seq() + 1 ? &m : nullptr);
  pending_ = m;
  if (stamps_) write_ok_ = write_line(stamps_, stamps_line(m)) && write_ok_;
  if (m.seq() >= options_.expected) return write_ok_;
  const SimRecord r = to_record(m, options_.fault_unit_n);
  metrics_.add(r);
  if (csv_) write_ok_ = write_line(csv_, csv_line(r)) && write_ok_;
  if (options_.keep_records) records_.push_back(r);
  if (m.command_late()) ++stats_.late_commands;
  latency_.add(m.command_latency_ns());
  return write_ok_;
}

void CaseRecorder::account(const aftc_msgs::PlantTruth& m, const aftc_msgs::PlantTruth* next) {
  if (m.seq() < options_.expected) stages_.add(m, next);
}

bool CaseRecorder::flush() {
  for (std::FILE* f : {csv_, stamps_}) {
    if (f) write_ok_ = std::fflush(f) == 0 && write_ok_;
  }
  return write_ok_;
}

CaseRecording CaseRecorder::finish() {
  if (pending_) account(*pending_, nullptr);
  bool ok = flush();
  for (std::FILE** f : {&csv_, &stamps_}) {
    if (*f) ok = std::fclose(*f) == 0 && ok;
    *f = nullptr;
  }
  if (!ok) throw std::runtime_error("write failed: " + options_.csv_path + " or " + options_.stamps_path);
  CaseRecording out;
  out.records = std::move(records_);
  out.metrics = metrics_.result();
  out.stats = stats_;
  out.stats.samples = metrics_.samples();
  out.stats.missing_truth = options_.expected - std::min(options_.expected, out.stats.samples);
  const StageSummary latency = latency_.summary();
  out.stats.sensor_to_command_us = {latency.p50, latency.p99, latency.p999, latency.max, latency.count};
  out.stages = stages_.report();
  out.last = pending_;
  return out;
}

}  // namespace aftc::supervisor
