// aftc-supervisor dashboard: its subcommand and options (main.cpp adds them and dispatches).
#pragma once

#include <CLI/CLI.hpp>

#include "../commands.hpp"

namespace aftc::supervisor {

/// Adds the `dashboard` subcommand with its options (into `c`).
CLI::App* add_dashboard_subcommand(CLI::App& cli, dashboard::DashboardConfig& c);

/// Serves until SIGINT/SIGTERM. Exit codes as every subcommand (2: bad options or files).
int cmd_dashboard(const CliOptions& o);

}  // namespace aftc::supervisor
