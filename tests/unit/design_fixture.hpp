// Designs of the paper's vehicle shared by the unit tests of a binary (each computed once).
#pragma once

#include "aftc/design/design.hpp"
#include "aftc/model/halfcar_model.hpp"
#include "aftc/runtime/road.hpp"

namespace aftc::test {

/// The paper's half-car (Table 1) and its fault gain M = 50 I.
inline const HalfCarModel& paper_model() {
  static const HalfCarModel m = build_halfcar_model(VehicleParams{});
  return m;
}
inline Matrix paper_fault_gain() { return 50.0 * Matrix::Identity(2, 2); }

/// ISO 8608 class C random road at `kmh`, the rear on the front's track (delayed) or not.
inline RoadConfig class_c(double kmh, bool delayed) {
  RoadConfig r;
  r.type = "random";
  r.iso_class = "C";
  r.speed_m_s = kmh / 3.6;
  r.rear_delayed = delayed;
  return r;
}

inline const DesignResult& paper_design() {
  static const DesignResult d = design(VehicleConfig{});
  return d;
}

/// The paper's design of the same vehicle behind hydraulic actuators (a 1/60 s lag).
inline const DesignResult& lagged_paper_design() {
  static const DesignResult d = [] {
    VehicleConfig c;
    c.actuator.time_constant_s = 1.0 / 60;
    return design(c);
  }();
  return d;
}

/// The ISO comfort design (design.controller.method iso_h2) of the same vehicle.
inline const DesignResult& comfort_design() {
  static const DesignResult d = [] {
    VehicleConfig c;
    c.design.controller.method = ControllerMethod::IsoH2;
    return design(c);
  }();
  return d;
}

/// The comfort design with the wheelbase preview (deploy/config/vehicle-preview.yaml's design).
inline VehicleConfig preview_config() {
  VehicleConfig c;
  c.design.controller.method = ControllerMethod::IsoH2;
  c.design.preview.enabled = true;
  return c;
}
inline const DesignResult& preview_design() {
  static const DesignResult d = design(preview_config());
  return d;
}

}  // namespace aftc::test
