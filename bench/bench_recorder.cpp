// Cost of the supervisor's recorder per sample (CaseRecorder, components/supervisor): N truth
// samples of a case, each with its stage stamps, through to_record, the case's CSV, the stamps'
// CSV, the metrics and the stage histograms, written to a temporary directory. CPU per sample,
// and what it is without each CSV.
//
//   aftc-bench-recorder [samples=200000]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "case_recorder.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::vector<aftc_msgs::PlantTruth> truths(std::size_t n) {
  std::vector<aftc_msgs::PlantTruth> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    aftc_msgs::PlantTruth& m = out[k];
    m.seq(k);
    m.t_s(k * 1e-3);
    m.zs_ddot(std::sin(0.01 * k));
    m.phi_ddot(0.1 * std::cos(0.02 * k));
    m.u_cmd({100.0 + std::sin(0.003 * k), -50.0});
    m.fault_n({300.0, 300.0});
    m.f_hat_used({0.3, 0.3});
    m.isolated_kind({1, 1});
    const long long t0 = 1000000000LL + static_cast<long long>(k) * 1000000;
    m.sample_stamp_ns(t0);
    m.ctrl_sample_received_ns(t0 + 30000 + static_cast<long long>(k % 97) * 100);
    m.command_stamp_ns(t0 + 40000 + static_cast<long long>(k % 89) * 100);
    m.command_received_ns(t0 + 70000 + static_cast<long long>(k % 83) * 100);
    m.step_start_ns(t0 + 71000);
    m.step_end_ns(t0 + 90000 + static_cast<long long>(k % 79) * 10);
    m.command_latency_ns(40000 + static_cast<long long>(k % 13) * 1000);
  }
  return out;
}

/// CPU seconds per sample of a recording of `in` with the CSVs named (empty: not written).
double per_sample_us(const std::vector<aftc_msgs::PlantTruth>& in, const std::string& csv, const std::string& stamps) {
  aftc::Scenario s;
  aftc::SimCase c;
  c.fault = true;
  aftc::supervisor::CaseRecorderOptions o;
  o.csv_path = csv;
  o.stamps_path = stamps;
  o.fault_unit_n = 1000.0;
  o.expected = in.size();
  const double t0 = cpu_seconds();
  aftc::supervisor::CaseRecorder recorder(s, c, o);
  for (std::size_t k = 0; k < in.size(); ++k) {
    recorder.add(in[k]);
    if (k % 100 == 0) recorder.flush();  // as the supervisor does at least every 100 ms
  }
  const aftc::supervisor::CaseRecording r = recorder.finish();
  const double t1 = cpu_seconds();
  if (r.stats.samples != in.size()) std::fprintf(stderr, "aftc-bench-recorder: %zu samples recorded\n", r.stats.samples);
  return (t1 - t0) / static_cast<double>(in.size()) * 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 200000;
  if (n == 0) {
    std::fprintf(stderr, "usage: aftc-bench-recorder [samples=200000]\n");
    return 2;
  }
  const std::vector<aftc_msgs::PlantTruth> in = truths(n);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("aftc-bench-recorder-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "case.csv").string(), stamps = (dir / "stamps.csv").string();
  std::printf("recorder CPU per sample over %zu samples [us]\n", n);
  std::printf("  both CSVs       %.2f\n", per_sample_us(in, csv, stamps));
  std::printf("  case CSV only   %.2f\n", per_sample_us(in, csv, ""));
  std::printf("  stamps CSV only %.2f\n", per_sample_us(in, "", stamps));
  std::printf("  no CSV          %.2f\n", per_sample_us(in, "", ""));
  std::filesystem::remove_all(dir);
  return 0;
}
