// Reconfiguration of Controller II on the isolated fault kinds: additive and loss leave Controller
// II bit for bit, stuck switches the compensation of that actuator off at once and holds its
// stuck force (with the probe), the healthy one fades out, and the return after a release is
// bumpless (fade, settle, then the compensation fades in).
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
    r.update(kind(k), kind(k), {0, 0}, {0, 0});
    double u[2], used[2];
    r.apply(uN, uC, u, used);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(u[i], uN[i] + uC[i]);
      EXPECT_EQ(used[i], uC[i]);
    }
  }
}

TEST(Reconfiguration, StuckHoldsItsForceWithTheProbeAndReturnsBumplessly) {
  IsolationConfig c;
  Reconfiguration r(c, kRate);
  const double uN[2] = {20, 30}, uC[2] = {-500, 40};
  const std::array<double, 2> uN_prev{20, 30};
  const double held = kind(IsolatedKind::Stuck).stuck_force_n;
  double u[2], used[2];
  r.update(kind(IsolatedKind::None), kind(IsolatedKind::Stuck), uN_prev, {0, 0});
  r.apply(uN, uC, u, used);
  // The stuck actuator: its stuck force (Controller I's part has no fast part here), the probe,
  // no compensation; the healthy one's compensation fades out.
  EXPECT_NEAR(u[1], held + r.probe(1), 1e-12);
  EXPECT_NEAR(used[1], u[1] - uN[1], 1e-12);
  EXPECT_LT(std::abs(u[0] - uN[0]), std::abs(uC[0]));
  EXPECT_EQ(r.probe(0), 0.0);
  // The probe: a sine of stuck_probe_n at stuck_probe_hz.
  double peak = 0;
  for (int k = 0; k < std::lround(kRate / c.stuck_probe_hz); ++k) {
    r.update(kind(IsolatedKind::None), kind(IsolatedKind::Stuck), uN_prev, {0, 0});
    r.apply(uN, uC, u, used);
    EXPECT_NEAR(u[1], held + r.probe(1), 1e-12) << k;
    peak = std::max(peak, std::abs(r.probe(1)));
  }
  EXPECT_NEAR(peak, c.stuck_probe_n, 1e-3 * c.stuck_probe_n);
  // Controller I's fast part passes: uN steps by 10 N, the command at once by 10 N, then the
  // step decays with stuck_hold_s (the low-pass catches up).
  const double uN_up[2] = {20, 40};
  r.update(kind(IsolatedKind::None), kind(IsolatedKind::Stuck), {20, 40}, {0, 0});
  r.apply(uN_up, uC, u, used);
  EXPECT_NEAR(u[1] - r.probe(1), held + 10 * (1 - 1 / (c.stuck_hold_s * kRate + 1)), 1e-9);
  for (int k = 0; k < 1000; ++k) r.update(kind(IsolatedKind::None), kind(IsolatedKind::Stuck), uN_prev, {0, 0});
  r.apply(uN, uC, u, used);
  EXPECT_EQ(u[0], uN[0]);
  EXPECT_NEAR(u[1] - r.probe(1), held, 1e-9);
  // Released: the command fades from the held force to Controller I's part over return_fade_s,
  // never a larger step than that fade's and the probe's per sample; no compensation on the
  // rear for settle_s, then it fades in.
  double last = u[1];
  const long fade = std::lround(c.return_fade_s * kRate), settle = std::lround(c.settle_s * kRate);
  const double max_step = (std::abs(held - uN[1]) + c.stuck_probe_n) / fade +
                          2 * M_PI * c.stuck_probe_n * c.stuck_probe_hz / kRate + 1e-9;
  for (long k = 0; k < settle + fade + 5; ++k) {
    r.update(kind(IsolatedKind::None), kind(IsolatedKind::None), uN_prev, {0, 0});
    r.apply(uN, uC, u, used);
    EXPECT_LE(std::abs(u[1] - last), max_step) << k;
    if (k >= fade && k < settle - 1) {
      EXPECT_NEAR(u[1], uN[1], 1e-12) << k;
      EXPECT_EQ(r.probe(1), 0.0) << k;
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
  r.update(kind(IsolatedKind::Loss), low, {0, 0}, {0, 0});
  const double uN[2] = {10, 10}, uC[2] = {5, 5};
  double u[2], used[2];
  r.apply(uN, uC, u, used);
  EXPECT_DOUBLE_EQ(u[0], 20.0);  // 10 / 0.5
  EXPECT_DOUBLE_EQ(u[1], 50.0);  // 10 / 0.2
}

TEST(Reconfiguration, TheOtherActuatorSettlesAfterOneIsIsolatedStuck) {
  // The rear shows a fault (the transient of the front's stuck gap in its estimate) when the
  // front is isolated stuck: no compensation on the rear for settle_s (faded out and back in
  // over return_fade_s), then its own isolation decides again.
  IsolationConfig c;
  Reconfiguration r(c, kRate);
  const double uN[2] = {20, 30}, uC[2] = {-500, 40};
  double u[2], used[2];
  r.update(kind(IsolatedKind::Additive), kind(IsolatedKind::Additive), {20, 30}, {0, 0});
  r.apply(uN, uC, u, used);
  EXPECT_EQ(u[1], uN[1] + uC[1]);  // compensated before
  const long settle = std::lround(c.settle_s * kRate), fade = std::lround(c.return_fade_s * kRate);
  for (long k = 0; k < settle + fade + 2; ++k) {
    r.update(kind(IsolatedKind::Stuck), kind(IsolatedKind::Additive), {20, 30}, {0, 0});
    r.apply(uN, uC, u, used);
    if (k >= fade && k < settle) {
      EXPECT_EQ(u[1], uN[1]) << k;
      EXPECT_EQ(used[1], 0.0) << k;
    }
  }
  EXPECT_EQ(u[1], uN[1] + uC[1]) << "compensated again: its own isolation still shows a fault";
  // Without a fault of its own the rear stays uncompensated while the front is stuck.
  Reconfiguration quiet(c, kRate);
  for (long k = 0; k < 2 * settle; ++k) {
    quiet.update(kind(IsolatedKind::Stuck), kind(IsolatedKind::None), {20, 30}, {0, 0});
    quiet.apply(uN, uC, u, used);
  }
  EXPECT_EQ(u[1], uN[1]);
}

TEST(Reconfiguration, TheOtherActuatorsCompensationFadesOutFromItsValueAtTheStuckIsolation) {
  // The sample the front is isolated stuck the rear's compensation is 40 N; from then on its
  // estimate carries the stuck gap's transient (here +-300 N every sample). The rear's fade-out
  // runs from the 40 N and never passes the transient on.
  IsolationConfig c;
  Reconfiguration r(c, kRate);
  const double uN[2] = {20, 30};
  double u[2], used[2];
  const double before[2] = {-500, 40};
  r.update(kind(IsolatedKind::Additive), kind(IsolatedKind::Additive), {20, 30}, {-500, 40});
  r.apply(uN, before, u, used);
  EXPECT_EQ(used[1], 40.0);
  const long fade = std::lround(c.return_fade_s * kRate);
  double last = 40.0;
  for (long k = 0; k <= fade + 5; ++k) {
    const double live = k == 0 ? 40.0 : 40.0 + (k % 2 ? 300.0 : -300.0);
    r.update(kind(IsolatedKind::Stuck), kind(IsolatedKind::Additive), {20, 30}, {-500, live});
    const double now[2] = {-500, live};
    r.apply(uN, now, u, used);
    EXPECT_GE(used[1], 0.0) << k;
    EXPECT_LE(used[1], last + 1e-12) << k;
    EXPECT_NEAR(used[1], 40.0 * std::max(0.0, 1.0 - (k + 1.0) / fade), 1e-9) << k;
    last = used[1];
  }
  EXPECT_EQ(used[1], 0.0);
  EXPECT_EQ(u[1], uN[1]);
}

TEST(Reconfiguration, AFadeBackInAfterAShortSettleUsesTheLiveCompensation) {
  // settle_s shorter than return_fade_s: the rear's fade-out (from the frozen 40 N) is cut short
  // and it fades back in, on the live compensation (here 100 N), not on the frozen value.
  IsolationConfig c;
  c.settle_s = 0.05;
  c.return_fade_s = 0.2;
  Reconfiguration r(c, kRate);
  const double uN[2] = {20, 30}, live[2] = {-500, 100};
  double u[2], used[2];
  r.update(kind(IsolatedKind::Additive), kind(IsolatedKind::Additive), {20, 30}, {-500, 40});
  const long settle = std::lround(c.settle_s * kRate), fade = std::lround(c.return_fade_s * kRate);
  r.update(kind(IsolatedKind::Stuck), kind(IsolatedKind::Additive), {20, 30}, {-500, 40});
  for (long k = 1; k < settle + 5; ++k) {
    r.update(kind(IsolatedKind::Stuck), kind(IsolatedKind::Additive), {20, 30}, {-500, 100});
  }
  r.apply(uN, live, u, used);
  const double gate = 1.0 - static_cast<double>(settle) / fade + 5.0 / fade;  // down settle samples, up 5
  EXPECT_NEAR(used[1], gate * 100.0, 1e-9);
}
