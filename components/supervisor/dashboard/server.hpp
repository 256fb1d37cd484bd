// The dashboard's HTTP server (cpp-httplib): the page and Debian's chart library from their
// installed files, a Server-Sent Events stream of decimated plot buckets and the health table,
// the controls, and for a recorded run its report and cases.
//
//   GET  /                      the page (dashboard/index.html of the data directory)
//   GET  /dashboard.js, .css    its script and style;  GET /lib/dygraph.min.{js,css}: libjs-dygraphs
//   GET  /api/config            {mode: live|replay, read_only, windows, channels}
//   GET  /api/stream?window=W   live: text/event-stream, events "buckets" (push rate) and "health"
//   GET  /api/status            live: the health table once (status --json)
//   POST /api/inject, /api/clear, /api/mode   live, unless --read-only: JSON bodies (requests.hpp)
//   GET  /api/report            replay: report.json
//   GET  /api/case?name=&t0=&t1=&points=      replay: one case decimated over [t0, t1]
//
// Every request needs the token when there is one (header "Authorization: Bearer T" or query
// "token=T"), else 401. Bodies above the limit: 413; bad bodies and values: 400 with the reason.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "dashboard_config.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace aftc::supervisor::dashboard {

class LiveSystem;
class RecordedRun;

class DashboardServer {
 public:
  /// Exactly one of `live` and `run` is given; both outlive the server.
  DashboardServer(const DashboardConfig& config, const std::string& token, LiveSystem* live, const RecordedRun* run);
  ~DashboardServer();

  /// Binds; returns the port bound (the one asked for, or a free one for port 0). Throws
  /// std::runtime_error when the address cannot be bound.
  int bind(const ListenAddress& address);
  /// Serves until stop() (blocking; call from its own thread).
  void serve();
  /// Ends serve() and every open stream.
  void stop();

  int open_streams() const { return streams_.load(); }

 private:
  void add_static_routes();
  void add_live_routes();
  void add_replay_routes();
  bool authorized(const httplib::Request& req) const;
  void stream(const httplib::Request& req, httplib::Response& res);

  DashboardConfig config_;
  std::string token_;
  LiveSystem* live_;
  const RecordedRun* run_;
  std::unique_ptr<httplib::Server> server_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> streams_{0};
};

}  // namespace aftc::supervisor::dashboard
