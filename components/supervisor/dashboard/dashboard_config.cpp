#include "dashboard_config.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <filesystem>
#include <fstream>

#include "../../common/data_dir.hpp"
#include "aftc/config/config_error.hpp"

namespace aftc::supervisor::dashboard {

namespace fs = std::filesystem;

ListenAddress parse_listen(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw ConfigError("--listen", "--listen", text, "must be HOST:PORT (e.g. 127.0.0.1:8080)");
  }
  ListenAddress a;
  a.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  for (const char ch : port) {
    if (!std::isdigit(static_cast<unsigned char>(ch))) throw ConfigError("--listen", "--listen", text, "the port must be a number");
  }
  if (port.size() > 5 || std::stoi(port) > 65535) throw ConfigError("--listen", "--listen", text, "the port must be 0..65535");
  a.port = std::stoi(port);
  if (a.host == "localhost") a.host = "127.0.0.1";
  in_addr addr{};
  if (inet_pton(AF_INET, a.host.c_str(), &addr) != 1) {
    throw ConfigError("--listen", "--listen", text, "the host must be an IPv4 address or localhost");
  }
  a.loopback = (ntohl(addr.s_addr) >> 24) == 127;
  return a;
}

std::string read_token(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "--token-file", path, "cannot be read");
  std::string line;
  std::getline(in, line);
  const auto first = line.find_first_not_of(" \t\r");
  const auto last = line.find_last_not_of(" \t\r");
  const std::string token = first == std::string::npos ? "" : line.substr(first, last - first + 1);
  if (token.size() < 16) throw ConfigError(path, "token", "", "the first line must hold a token of at least 16 characters");
  for (const char ch : token) {
    if (!std::isgraph(static_cast<unsigned char>(ch))) throw ConfigError(path, "token", "", "no blanks or control characters in the token");
  }
  return token;
}

ListenAddress validate(DashboardConfig& c) {
  const ListenAddress a = parse_listen(c.listen);
  if (!a.loopback && c.token_file.empty()) {
    throw ConfigError("--listen", "--listen", c.listen, "not a loopback address: serving it needs --token-file FILE");
  }
  if (!c.token_file.empty()) read_token(c.token_file);
  if (!(c.push_hz >= 20 && c.push_hz <= 50)) throw ConfigError("--push-rate", "--push-rate", std::to_string(c.push_hz), "must be 20..50 per second");
  if (c.max_clients < 1 || c.max_clients > 64) throw ConfigError("--max-clients", "--max-clients", std::to_string(c.max_clients), "must be 1..64");
  if (!c.run_dir.empty() && !fs::is_directory(c.run_dir)) throw ConfigError("--run", "--run", c.run_dir, "not a directory");
  const fs::path chart = fs::path(c.chart_dir) / "dygraph.min.js";
  if (!fs::exists(chart)) {
    throw ConfigError(chart.string(), "chart library", "", "missing: install the Debian package libjs-dygraphs");
  }
  if (c.web_dir.empty()) c.web_dir = fs::path(app::data_file("dashboard/index.html", "the dashboard page", "--web-dir")).parent_path().string();
  for (const char* f : {"index.html", "dashboard.js", "dashboard.css"}) {
    if (!fs::exists(fs::path(c.web_dir) / f)) throw ConfigError((fs::path(c.web_dir) / f).string(), "dashboard page", "", "missing");
  }
  return a;
}

}  // namespace aftc::supervisor::dashboard
