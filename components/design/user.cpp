#include "user.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>

#include "aftc/design/gains_file.hpp"
#include "aftc/design/user_gains.hpp"
#include "report.hpp"

namespace {

/// The built-in design's figures on the criteria a user's controller is reported on (the
/// paper's H-infinity norm, the comfort H2 costs): the same verification as for method user.
aftc::DesignResult builtin_on_user_criteria(const aftc::DesignResult& builtin) {
  aftc::DesignResult b = builtin;
  b.config.design.controller.method = aftc::ControllerMethod::User;
  aftc::verify_design(b);
  return b;
}

void print_row(const char* name, double user, double builtin) {
  std::printf("  %-34s %14.6g %14.6g\n", name, user, builtin);
}

void print_beside(const aftc::DesignResult& u, const aftc::SampledFigures& su, const aftc::DesignResult& b,
                  const aftc::SampledFigures& sb, const std::string& builtin_method) {
  std::printf("\nBeside the built-in design (%s):\n  %-34s %14s %14s\n", builtin_method.c_str(), "", "user",
              "built-in");
  print_row("controller order", static_cast<double>(u.K.Ac.rows()), static_cast<double>(b.K.Ac.rows()));
  print_row("paper H-inf norm ||Tzw|| (AB13DD)", u.hinf_norm_verified, b.hinf_norm_verified);
  print_row("comfort H2 cost (all inputs)", u.h2_cost, b.h2_cost);
  print_row("comfort H2 cost (road and loads)", u.h2_cost_road, b.h2_cost_road);
  print_row("observer norm ||Tf~w|| (AB13DD)", u.observer_norm_verified, b.observer_norm_verified);
  print_row("loop max Re(eig) [rad/s]", u.controller_loop_poles.max_real, b.controller_loop_poles.max_real);
  print_row("observer max Re(eig) [rad/s]", u.observer_poles.max_real, b.observer_poles.max_real);
  print_row("sampled loop spectral radius", su.controller_loop_spectral_radius, sb.controller_loop_spectral_radius);
  print_row("sampled observer spectral radius", su.observer_spectral_radius, sb.observer_spectral_radius);
  std::printf("  (passive: H-inf norm %.6g, H2 cost of road and loads %.6g)\n", u.passive_norm, u.passive_h2_cost);
}

}  // namespace

int run_user_design(const aftc::VehicleConfig& config, const UserOptions& o, const std::string& out_path,
                    double rate_hz, bool json) {
  const aftc::DesignResult builtin = aftc::design(config);
  const aftc::UserController K = aftc::read_controller_file(o.controller_file);
  std::optional<aftc::Matrix> L;
  if (!o.observer_file.empty()) L = aftc::read_observer_file(o.observer_file);
  // The built-in design's final configuration (for iso_h2: its references), so that both are
  // reported on the same criteria.
  const auto t0 = std::chrono::steady_clock::now();
  const aftc::DesignResult d = aftc::user_design(builtin.config, K, L, {o.controller_file, o.observer_file}, rate_hz);
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const aftc::DesignResult b = builtin_on_user_criteria(builtin);
  const aftc::SampledFigures s = aftc::sampled_figures(d, rate_hz), sb = aftc::sampled_figures(builtin, rate_hz);
  export_gains(d, o);
  if (!out_path.empty()) aftc::write_gains_file(d, out_path, rate_hz);
  const std::string method = aftc::to_string(builtin.config.design.controller.method);
  if (json) {
    nlohmann::ordered_json j = report_json(d, s, elapsed_s);
    j["controller_file"] = o.controller_file;
    j["observer_file"] = o.observer_file;
    j["builtin"] = report_json(b, sb, 0.0);
    j["builtin"]["method"] = method;
    j["builtin"].erase("elapsed_s");
    std::cout << j.dump(2) << std::endl;
    return 0;
  }
  print_report(d, s, o.controller_file + (L ? " and " + o.observer_file : std::string()), elapsed_s);
  print_beside(d, s, b, sb, method);
  if (!out_path.empty()) std::printf("Gains written to %s\n", out_path.c_str());
  return 0;
}

void export_gains(const aftc::DesignResult& d, const UserOptions& o) {
  if (!o.export_controller.empty()) aftc::write_controller_file(d, o.export_controller);
  if (!o.export_observer.empty()) aftc::write_observer_file(d.L, o.export_observer);
}
