#include "server.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "live.hpp"
#include "replay.hpp"
// Last: <resolv.h> (through httplib.h) defines a macro _res that breaks Eigen's headers.
#include <httplib.h>

namespace aftc::supervisor::dashboard {

namespace {

using nlohmann::json;

void reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void error(httplib::Response& res, int status, const std::string& reason) { reply(res, status, {{"error", reason}}); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Compares without an early exit, so that the time taken says nothing about the token.
bool same_token(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % (b.empty() ? 1 : b.size())]);
  return diff == 0 && !b.empty();
}

double query_number(const httplib::Request& req, const char* key, double fallback, bool& ok) {
  if (!req.has_param(key)) return fallback;
  const std::string s = req.get_param_value(key);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) ok = false;
  return v;
}

}  // namespace

DashboardServer::DashboardServer(const DashboardConfig& config, const std::string& token, LiveSystem* live,
                                 const RecordedRun* run)
    : config_(config), token_(token), live_(live), run_(run), server_(std::make_unique<httplib::Server>()) {
  const std::size_t threads = static_cast<std::size_t>(config_.max_clients) + 8;
  server_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server_->set_payload_max_length(config_.max_body_bytes);
  server_->set_keep_alive_timeout(2);
  server_->set_read_timeout(5);
  server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (authorized(req)) return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("WWW-Authenticate", "Bearer");
    error(res, 401, "missing or wrong token: give it as 'Authorization: Bearer TOKEN' or '?token=TOKEN'");
    return httplib::Server::HandlerResponse::Handled;
  });
  server_->set_error_handler([this](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413) {
      error(res, 413, "request body larger than " + std::to_string(config_.max_body_bytes) + " bytes");
    } else if (res.status == 404) {
      error(res, 404, "no such page or API path");
    } else {
      error(res, res.status, "request refused");
    }
  });
  server_->set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("dashboard: {} {}: {}", req.method, req.path, what);
    error(res, 500, what);
  });
  add_static_routes();
  if (live_) add_live_routes();
  if (run_) add_replay_routes();
}

DashboardServer::~DashboardServer() { stop(); }

bool DashboardServer::authorized(const httplib::Request& req) const {
  if (token_.empty()) return true;
  const std::string header = req.get_header_value("Authorization");
  if (header.rfind("Bearer ", 0) == 0 && same_token(header.substr(7), token_)) return true;
  return req.has_param("token") && same_token(req.get_param_value("token"), token_);
}

void DashboardServer::add_static_routes() {
  namespace fs = std::filesystem;
  struct File {
    const char* url;
    std::string path;
    const char* mime;
  };
  const std::vector<File> files = {
      {"/", (fs::path(config_.web_dir) / "index.html").string(), "text/html; charset=utf-8"},
      {"/dashboard.js", (fs::path(config_.web_dir) / "dashboard.js").string(), "text/javascript; charset=utf-8"},
      {"/dashboard.css", (fs::path(config_.web_dir) / "dashboard.css").string(), "text/css; charset=utf-8"},
      {"/lib/dygraph.min.js", (fs::path(config_.chart_dir) / "dygraph.min.js").string(), "text/javascript; charset=utf-8"},
      {"/lib/dygraph.min.css", (fs::path(config_.chart_dir) / "dygraph.min.css").string(), "text/css; charset=utf-8"}};
  for (const File& f : files) {
    auto content = std::make_shared<std::string>(read_file(f.path));
    const std::string mime = f.mime;
    server_->Get(f.url, [content, mime](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      res.set_content(*content, mime.c_str());
    });
  }
  server_->Get("/api/config", [this](const httplib::Request&, httplib::Response& res) {
    json windows = json::array();
    for (const Window& w : kWindows) windows.push_back(w.seconds);
    reply(res, 200, {{"mode", live_ ? "live" : "replay"}, {"read_only", config_.read_only || !live_},
                     {"windows", windows}, {"channels", channel_names()}, {"push_hz", config_.push_hz},
                     {"run_dir", run_ ? run_->dir() : ""}, {"round_trip", live_ != nullptr || (run_ && run_->has_round_trip())}});
  });
}

void DashboardServer::add_live_routes() {
  server_->Get("/api/stream", [this](const httplib::Request& req, httplib::Response& res) { stream(req, res); });
  server_->Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
    reply(res, 200, live_->health(config_.alive_s));
  });
  auto control = [this](const std::function<Reply(const std::string&)>& action) {
    return [this, action](const httplib::Request& req, httplib::Response& res) {
      if (config_.read_only) return error(res, 403, "the dashboard is read-only (--read-only): no controls");
      const Reply r = action(req.body);
      spdlog::info("dashboard: {} {} -> {} {}", req.method, req.path, r.status, r.body.dump());
      reply(res, r.status, r.body);
    };
  };
  server_->Post("/api/inject", control([this](const std::string& b) { return live_->inject(b, false); }));
  server_->Post("/api/clear", control([this](const std::string& b) { return live_->inject(b, true); }));
  server_->Post("/api/mode", control([this](const std::string& b) { return live_->mode(b); }));
}

void DashboardServer::stream(const httplib::Request& req, httplib::Response& res) {
  std::size_t w = 0;
  const std::string window = req.has_param("window") ? req.get_param_value("window") : "10";
  bool found = false;
  for (std::size_t i = 0; i < std::size(kWindows); ++i) {
    if (window == std::to_string(static_cast<int>(kWindows[i].seconds))) {
      w = i;
      found = true;
    }
  }
  if (!found) return error(res, 400, "window '" + window + "' must be 10 or 60 (seconds)");
  if (streams_.fetch_add(1) >= config_.max_clients) {
    --streams_;
    return error(res, 503, "too many open streams (--max-clients " + std::to_string(config_.max_clients) + ")");
  }
  struct State {
    unsigned generation = ~0u;
    long long after = 0;
    std::chrono::steady_clock::time_point next_push{}, next_health{};
  };
  auto state = std::make_shared<State>();
  res.set_header("Cache-Control", "no-cache");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, state, w](std::size_t, httplib::DataSink& sink) {
        // On a fixed schedule (not a sleep after the work): the push rate holds under load; a
        // stream that fell more than a period behind starts its schedule again from now.
        using clock = std::chrono::steady_clock;
        const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / config_.push_hz));
        if (state->next_push != clock::time_point{}) std::this_thread::sleep_until(state->next_push);
        const auto start = clock::now();
        state->next_push = state->next_push + period < start ? start + period : state->next_push + period;
        if (stopping_) return false;
        std::string out;
        const json b = live_->buckets(w, state->generation, state->after);
        if (b["reset"].get<bool>() || !b["rows"].empty()) out += "event: buckets\ndata: " + b.dump() + "\n\n";
        if (start >= state->next_health) {
          out += "event: health\ndata: " + live_->health(config_.alive_s).dump() + "\n\n";
          state->next_health = start + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / config_.health_hz));
        }
        if (out.empty()) out = ": idle\n\n";  // a write each period also finds closed pages
        return sink.write(out.data(), out.size());
      },
      [this](bool) { --streams_; });
}

void DashboardServer::add_replay_routes() {
  server_->Get("/api/report", [this](const httplib::Request&, httplib::Response& res) { reply(res, 200, run_->report()); });
  server_->Get("/api/case", [this](const httplib::Request& req, httplib::Response& res) {
    if (!req.has_param("name")) return error(res, 400, "parameter 'name' (the case) is required");
    bool ok = true;
    const double t0 = query_number(req, "t0", 0, ok), t1 = query_number(req, "t1", 0, ok);
    const double points = query_number(req, "points", 1000, ok);
    if (!ok) return error(res, 400, "t0, t1 and points must be numbers");
    if (!(points >= 10 && points <= 10000)) return error(res, 400, "points must be 10..10000");
    json out;
    const std::string name = req.get_param_value("name");
    if (!run_->decimate(name, t0, t1, static_cast<std::size_t>(points), out)) {
      return error(res, 404, "no case '" + name + "' in " + run_->dir());
    }
    reply(res, 200, out);
  });
}

int DashboardServer::bind(const ListenAddress& address) {
  if (address.port == 0) {
    const int port = server_->bind_to_any_port(address.host.c_str());
    if (port <= 0) throw std::runtime_error("cannot bind " + address.host + " (any port)");
    return port;
  }
  if (!server_->bind_to_port(address.host.c_str(), address.port)) {
    throw std::runtime_error("cannot bind " + address.host + ":" + std::to_string(address.port) + " (in use?)");
  }
  return address.port;
}

void DashboardServer::serve() { server_->listen_after_bind(); }

void DashboardServer::stop() {
  stopping_ = true;
  if (server_) server_->stop();
}

}  // namespace aftc::supervisor::dashboard
