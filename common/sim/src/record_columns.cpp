#include "aftc/sim/record_columns.hpp"

namespace aftc {
namespace {

using Real = double (*)(const SimRecord&);
using Integer = long long (*)(const SimRecord&);

constexpr RecordColumn real(std::string_view name, std::string_view unit, Real get) {
  return {name, unit, ColumnKind::Real, get, nullptr};
}
constexpr RecordColumn flag(std::string_view name, Integer get) { return {name, "1", ColumnKind::Flag, nullptr, get}; }
constexpr RecordColumn integer(std::string_view name, std::string_view unit, Integer get) {
  return {name, unit, ColumnKind::Integer, nullptr, get};
}

}  // namespace

// clang-format off
const std::array<RecordColumn, kRecordColumnCount> kRecordColumns = {{
    real("t", "s", [](const SimRecord& r) { return r.t; }),
    real("road_f", "m", [](const SimRecord& r) { return r.road_f; }),
    real("road_r", "m", [](const SimRecord& r) { return r.road_r; }),
    real("y_zs_dot", "m/s", [](const SimRecord& r) { return r.y[0]; }),
    real("y_phi_dot", "rad/s", [](const SimRecord& r) { return r.y[1]; }),
    real("y_defl_f", "m", [](const SimRecord& r) { return r.y[2]; }),
    real("y_defl_r", "m", [](const SimRecord& r) { return r.y[3]; }),
    real("zs", "m", [](const SimRecord& r) { return r.truth.x[0]; }),
    real("zs_dot", "m/s", [](const SimRecord& r) { return r.truth.x[1]; }),
    real("phi", "rad", [](const SimRecord& r) { return r.truth.x[2]; }),
    real("phi_dot", "rad/s", [](const SimRecord& r) { return r.truth.x[3]; }),
    real("zuf", "m", [](const SimRecord& r) { return r.truth.x[4]; }),
    real("zur", "m", [](const SimRecord& r) { return r.truth.x[5]; }),
    real("zuf_dot", "m/s", [](const SimRecord& r) { return r.truth.x[6]; }),
    real("zur_dot", "m/s", [](const SimRecord& r) { return r.truth.x[7]; }),
    real("zs_ddot", "m/s^2", [](const SimRecord& r) { return r.truth.zs_ddot; }),
    real("phi_ddot", "rad/s^2", [](const SimRecord& r) { return r.truth.phi_ddot; }),
    real("defl_f", "m", [](const SimRecord& r) { return r.truth.defl_f; }),
    real("defl_r", "m", [](const SimRecord& r) { return r.truth.defl_r; }),
    real("tire_load_f", "N", [](const SimRecord& r) { return r.truth.tire_load_f; }),
    real("tire_load_r", "N", [](const SimRecord& r) { return r.truth.tire_load_r; }),
    real("force_f", "N", [](const SimRecord& r) { return r.truth.force[0]; }),
    real("force_r", "N", [](const SimRecord& r) { return r.truth.force[1]; }),
    real("u_f", "N", [](const SimRecord& r) { return r.u[0]; }),
    real("u_r", "N", [](const SimRecord& r) { return r.u[1]; }),
    real("uN_f", "N", [](const SimRecord& r) { return r.uN[0]; }),
    real("uN_r", "N", [](const SimRecord& r) { return r.uN[1]; }),
    real("uC_f", "N", [](const SimRecord& r) { return r.uC[0]; }),
    real("uC_r", "N", [](const SimRecord& r) { return r.uC[1]; }),
    real("f_f", "fault units", [](const SimRecord& r) { return r.f_true[0]; }),
    real("f_r", "fault units", [](const SimRecord& r) { return r.f_true[1]; }),
    real("fhat_f", "fault units", [](const SimRecord& r) { return r.f_hat[0]; }),
    real("fhat_r", "fault units", [](const SimRecord& r) { return r.f_hat[1]; }),
    flag("detected", [](const SimRecord& r) -> long long { return r.detected ? 1 : 0; }),
    flag("compensation_on", [](const SimRecord& r) -> long long { return r.compensation_on ? 1 : 0; }),
    flag("estimate_valid", [](const SimRecord& r) -> long long { return r.estimate_valid ? 1 : 0; }),
    integer("estimate_age", "samples", [](const SimRecord& r) { return r.estimate_age; }),
    flag("command_late", [](const SimRecord& r) -> long long { return r.command_late ? 1 : 0; }),
    flag("command_missing", [](const SimRecord& r) -> long long { return r.command_missing ? 1 : 0; }),
    integer("iso_f", "code", [](const SimRecord& r) -> long long { return static_cast<int>(r.isolation[0].kind); }),
    integer("iso_r", "code", [](const SimRecord& r) -> long long { return static_cast<int>(r.isolation[1].kind); }),
    real("eff_hat_f", "1", [](const SimRecord& r) { return r.isolation[0].effectiveness; }),
    real("eff_hat_r", "1", [](const SimRecord& r) { return r.isolation[1].effectiveness; }),
    real("stuck_hat_f", "N", [](const SimRecord& r) { return r.isolation[0].stuck_force_n; }),
    real("stuck_hat_r", "N", [](const SimRecord& r) { return r.isolation[1].stuck_force_n; }),
    real("reconf_f", "1", [](const SimRecord& r) { return r.reconfigured[0]; }),
    real("reconf_r", "1", [](const SimRecord& r) { return r.reconfigured[1]; }),
    flag("limited_f", [](const SimRecord& r) -> long long { return r.limited[0] ? 1 : 0; }),
    flag("limited_r", [](const SimRecord& r) -> long long { return r.limited[1] ? 1 : 0; }),
    real("preview_f", "N", [](const SimRecord& r) { return r.preview[0]; }),
    real("preview_r", "N", [](const SimRecord& r) { return r.preview[1]; }),
    real("preview_weight", "1", [](const SimRecord& r) { return r.preview_weight; }),
    real("preview_confidence", "1", [](const SimRecord& r) { return r.preview_confidence; }),
    integer("preview_state", "code", [](const SimRecord& r) -> long long { return static_cast<int>(r.preview_state); }),
    real("road_est_f", "m", [](const SimRecord& r) { return r.road_height_front; }),
    real("speed_measured", "m/s", [](const SimRecord& r) { return r.speed_measured; }),
    integer("stamp_ns", "ns", [](const SimRecord& r) { return r.stamp_ns; }),
}};
// clang-format on

}  // namespace aftc
