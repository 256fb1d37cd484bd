// aftc-supervisor dashboard: the live system (or a recorded run, --run) in the browser.
#include "dashboard.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <thread>

#include "live.hpp"
#include "replay.hpp"
#include "server.hpp"

namespace aftc::supervisor {

CLI::App* add_dashboard_subcommand(CLI::App& cli, dashboard::DashboardConfig& c) {
  auto* d = cli.add_subcommand("dashboard", "the live system in the browser (plots, health, controls), or a recorded run (--run)");
  d->add_option("--listen", c.listen, "HOST:PORT to serve (default 127.0.0.1:8080; port 0: any free port)");
  d->add_option("--token-file", c.token_file, "file whose first line is the token every request must carry (needed off loopback)");
  d->add_flag("--read-only", c.read_only, "no controls: plots and health only");
  d->add_option("--run", c.run_dir, "replay this run directory (aftc-sim or supervisor run) instead of the live system");
  d->add_option("--push-rate", c.push_hz, "stream updates per second to each page (20..50)");
  d->add_option("--max-clients", c.max_clients, "open streams at once (1..64)");
  d->add_option("--web-dir", c.web_dir, "the page's files (default: dashboard/ of the data directory)");
  return d;
}

int cmd_dashboard(const CliOptions& o) {
  using namespace dashboard;
  DashboardConfig c = o.dashboard;
  const ListenAddress address = validate(c);
  const std::string token = c.token_file.empty() ? std::string() : read_token(c.token_file);
  signal(SIGPIPE, SIG_IGN);  // a page closed mid-write is a failed write, not the end of the process
  std::unique_ptr<RecordedRun> run;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<LiveSystem> live;
  if (!c.run_dir.empty()) {
    run = std::make_unique<RecordedRun>(c.run_dir);
  } else {
    const double fault_unit_n = app::vehicle_config(o.common).design.fault_gain_n;
    participant = std::make_unique<dds::Participant>(app::participant_options(o.common, "supervisor"));
    live = std::make_unique<LiveSystem>(*participant, o.common.vehicle_id, fault_unit_n, o.timeout_s);
  }
  DashboardServer server(c, token, live.get(), run.get());
  const int port = server.bind(address);
  std::printf("aftc-supervisor dashboard: http://%s:%d/%s\n", address.host.c_str(), port,
              token.empty() ? "" : "?token=TOKEN (the token of --token-file)");
  std::fflush(stdout);
  spdlog::info("dashboard on {}:{} ({}{}{})", address.host, port, run ? "replay of " + c.run_dir : std::string("live"),
               c.read_only ? ", read-only" : "", token.empty() ? "" : ", token required");
  std::atomic<bool> serving{true};
  std::thread serve([&] {
    server.serve();
    serving = false;
  });
  while (serving && app::sleep_unless_stopped(0.1)) {
  }
  server.stop();
  serve.join();
  if (!app::stop_requested()) {
    spdlog::error("dashboard: the HTTP server ended on its own");
    return app::kExitFailure;
  }
  live.reset();
  spdlog::info("stopped cleanly");
  return app::kExitOk;
}

}  // namespace aftc::supervisor
