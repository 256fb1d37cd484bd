// The configuration of `aftc-supervisor dashboard` (command-line options; the DDS side takes
// the supervisor's common options) and its checks, done before anything starts: a bad value
// is a ConfigError naming the option and the value (exit 2).
#pragma once

#include <string>

namespace aftc::supervisor::dashboard {

struct DashboardConfig {
  std::string listen = "127.0.0.1:8080";  ///< --listen HOST:PORT (port 0: any free port)
  std::string token_file;                 ///< --token-file: needed for a non-loopback address
  bool read_only = false;                 ///< --read-only: no controls
  std::string run_dir;                    ///< --run DIR: replay a recorded run instead of the live system
  double push_hz = 25;                    ///< --push-rate: stream events per second to each page [20, 50]
  double health_hz = 4;                   ///< health table updates per second
  double alive_s = 0.6;                   ///< a component not heard for this long shows as dead
  int max_clients = 8;                    ///< --max-clients: open streams at once
  std::size_t max_body_bytes = 4096;      ///< request bodies above: 413
  std::string chart_dir = "/usr/share/javascript/dygraphs";  ///< Debian's libjs-dygraphs
  std::string web_dir;                    ///< the page (default: dashboard/ of the data directory)
};

/// What the checks made of the configuration.
struct ListenAddress {
  std::string host;
  int port = 0;
  bool loopback = false;
};

/// HOST:PORT with an IPv4 address (or localhost) and a port 0..65535; throws ConfigError.
ListenAddress parse_listen(const std::string& text);

/// The token in `path`: its first line without surrounding blanks, at least 16 characters,
/// no blanks inside; throws ConfigError naming the file.
std::string read_token(const std::string& path);

/// Checks every value (ranges, files, the token rule for a non-loopback address) and fills
/// web_dir; returns the listen address. Throws ConfigError.
ListenAddress validate(DashboardConfig& c);

}  // namespace aftc::supervisor::dashboard
