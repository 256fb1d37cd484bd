// Reconfiguration of Controller II on the isolated fault kinds: additive and loss leave Controller
// II bit for bit, stuck switches the compensation of that actuator off at once, the healthy one
// fades out, and the return after a release is bumpless (settle, then fade).
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/runtime/controller_core.hpp"

using namespace aftc;

namespace {

constexpr double kRate = 1000.0;

IsolationState kind(IsolatedKind k) {
  IsolationState s;
  s.kind = k;
  if (k == IsolatedKind::Loss) s.effectiveness = 0.5;
  if (k == IsolatedKind::Stuck) s.stuck_force_n = 88;
  return s;
}

}  // namespace

TEST(Reconfiguration, AdditiveAndLossLeaveControllerIIBitForBit) {
  Reconfiguration r(IsolationConfig{}, kRate);
  const double uN[2] = {0.1 + 0.2, -7.3}, uC[2] = {3.3, 1e-17};
  for (IsolatedKind k : {IsolatedKind::None, IsolatedKind::Additive, IsolatedKind::Loss}) {
    r.update(kind(k), kind(k));
    double u[2], used[2];
    r.apply(uN, uC, u, used);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(u[i], uN[i] + uC[i]);
      EXPECT_EQ(used[i], uC[i]);
    }
  }
}

TEST(Reconfiguration, StuckStopsItsCompensationAtOnceAndReturnsBumplessly) {
  IsolationConfig c;
  Reconfiguration r(c, kRate);
  const double uN[2] = {20, 30}, uC[2] = {-500, 40};
  double u[2], used[2];
  r.update(kind(IsolatedKind::None), kind(IsolatedKind::Stuck));
  r.apply(uN, uC, u, used);
  EXPECT_EQ(u[1], uN[1]);  // the stuck actuator: Controller I's command, no compensation
  EXPECT_EQ(used[1], 0.0);
  EXPECT_LT(std::abs(u[0] - uN[0]), std::abs(uC[0]));  // the healthy one fades out
  for (int k = 0; k < 1000; ++k) r.update(kind(IsolatedKind::None), kind(IsolatedKind::Stuck));
  r.apply(uN, uC, u, used);
  EXPECT_EQ(u[0], uN[0]);
  // Released: no compensation on the rear for settle_s, then it fades in; never a step larger
  // than uC / (return_fade_s * rate) per sample.
  double last = uN[1];
  const double max_step = std::abs(uC[1]) / (c.return_fade_s * kRate) + 1e-9;
  for (int k = 0; k < std::lround((c.settle_s + c.return_fade_s) * kRate) + 5; ++k) {
    r.update(kind(IsolatedKind::None), kind(IsolatedKind::None));
    r.apply(uN, uC, u, used);
    EXPECT_LE(std::abs(u[1] - last), max_step) << k;
    if (k < std::lround(c.settle_s * kRate) - 1) {
      EXPECT_NEAR(u[1], uN[1], 1e-12) << k;
    }
    last = u[1];
  }
  EXPECT_EQ(u[1], uN[1] + uC[1]);  // back to Controller II
  EXPECT_EQ(u[0], uN[0] + uC[0]);
}

TEST(Reconfiguration, RescaleDividesByTheBoundedFactor) {
  IsolationConfig c;
  c.loss_response = LossResponse::Rescale;
  Reconfiguration r(c, kRate);
  IsolationState low = kind(IsolatedKind::Loss);
  low.effectiveness = 0.05;  // below min_effectiveness = 0.2
  r.update(kind(IsolatedKind::Loss), low);
  const double uN[2] = {10, 10}, uC[2] = {5, 5};
  double u[2], used[2];
  r.apply(uN, uC, u, used);
  EXPECT_DOUBLE_EQ(u[0], 20.0);  // 10 / 0.5
  EXPECT_DOUBLE_EQ(u[1], 50.0);  // 10 / 0.2
}
