// Designs of the paper's vehicle shared by the unit tests of a binary (each computed once).
#pragma once

#include "aftc/design/design.hpp"

namespace aftc::test {

inline const DesignResult& paper_design() {
  static const DesignResult d = design(VehicleConfig{});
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

}  // namespace aftc::test
