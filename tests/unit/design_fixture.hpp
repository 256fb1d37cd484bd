// One design of the paper's vehicle shared by the unit tests of a binary (computed once).
#pragma once

#include "aftc/design/design.hpp"

namespace aftc::test {

inline const DesignResult& paper_design() {
  static const DesignResult d = design(VehicleConfig{});
  return d;
}

}  // namespace aftc::test
