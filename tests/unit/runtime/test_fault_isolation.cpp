// Fault isolation on synthetic signals: additive (ramp, offset), loss of effectiveness, stuck,
// recovery, the isolation delay, the config rules, and no allocation in step().
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <utility>

#include "aftc/runtime/fault_isolation.hpp"
#include "../alloc_counter.hpp"

using namespace aftc;

namespace {

constexpr double kRate = 1000.0;

/// A command like the controller's on a rough road: a few incommensurate sines, ~70 N rms (so
/// that a loss to 0.7 gives an equivalent fault above active_threshold_n).
double command(double t) {
  return 80 * std::sin(2 * M_PI * 1.3 * t) + 50 * std::sin(2 * M_PI * 4.7 * t + 1) + 30 * std::sin(2 * M_PI * 11.1 * t);
}

/// Runs until_s: healthy until 1 s, then applied(u, t) on the rear with Controller I's law
/// (u = uN, no compensation; the signals taken as already seen through the estimation filter).
/// after_step(iso, t), when given, sees the isolator after each sample.
FaultIsolator run(const std::function<double(double, double)>& applied, double until_s = 4.0,
                  const IsolationConfig& c = IsolationConfig{},
                  const std::function<void(const FaultIsolator&, double)>& after_step = nullptr) {
  FaultIsolator iso(c, kRate);
  for (long k = 0; k < std::lround(until_s * kRate); ++k) {
    const double t = k / kRate, u = command(t);
    const double a = t < 1.0 ? u : applied(u, t);
    FaultIsolator::Sample in;
    in.x = {u, u};
    in.c = {u, u};
    in.g = {0.0, a - u};
    iso.step(in, t);
    if (after_step) after_step(iso, t);
  }
  return iso;
}

}  // namespace

TEST(FaultIsolation, HealthyIsNone) {
  const FaultIsolator iso = run([](double u, double) { return u; });
  EXPECT_EQ(iso.state(0).kind, IsolatedKind::None);
  EXPECT_EQ(iso.state(1).kind, IsolatedKind::None);
}

TEST(FaultIsolation, RampAndOffsetAreAdditive) {
  const FaultIsolator ramp = run([](double u, double t) { return u + 250 * (t - 1.0); });
  EXPECT_EQ(ramp.state(1).kind, IsolatedKind::Additive);
  EXPECT_EQ(ramp.state(0).kind, IsolatedKind::None);
  const FaultIsolator offset = run([](double u, double) { return u + 100; });
  EXPECT_EQ(offset.state(1).kind, IsolatedKind::Additive);
}

TEST(FaultIsolation, LossEstimatesTheEffectiveness) {
  for (double eff : {0.3, 0.5, 0.7}) {
    const FaultIsolator iso = run([eff](double u, double) { return eff * u; });
    EXPECT_EQ(iso.state(1).kind, IsolatedKind::Loss) << eff;
    EXPECT_NEAR(iso.state(1).effectiveness, eff, 0.02) << eff;
  }
}

namespace {

/// Two actuators whose estimates see a share `cross` of the other's command (T is not diagonal),
/// with correlated commands like Controller I's on a road. applied(i, u_i, t) is actuator i's
/// force; runs until_s under Controller I (u = uN).
FaultIsolator run_coupled(const std::function<double(int, double, double)>& applied, double cross,
                          double until_s = 4.0) {
  FaultIsolator iso(IsolationConfig{}, kRate);
  for (long k = 0; k < std::lround(until_s * kRate); ++k) {
    const double t = k / kRate;
    const std::array<double, 2> u{command(t), 0.6 * command(t) + 60 * std::sin(2 * M_PI * 2.3 * t + 2)};
    const std::array<double, 2> v{applied(0, u[0], t), applied(1, u[1], t)};
    FaultIsolator::Sample in;
    for (int i = 0; i < 2; ++i) {
      const int j = 1 - i;
      in.x[i] = u[i] + cross * u[j];
      in.c[i] = u[i];
      in.c_cross[i] = cross * u[j];
      in.g[i] = v[i] + cross * v[j] - u[i] - cross * u[j];  // the applied forces as estimate i sees them
    }
    iso.step(in, t);
  }
  return iso;
}

}  // namespace

TEST(FaultIsolation, TheOtherActuatorsShareIsTakenOutOfAOneSidedLoss) {
  // Rear at 30 % from 1 s, the front healthy, each estimate seeing 10 % of the other's command.
  // Judged against its own and the other's share together (a on c + co), the rear reads
  // (0.3 <x, c> + <x, co>) / (<x, c> + <x, co>); taken apart, 0.3.
  const double eff = 0.3, cross = 0.1;
  const FaultIsolator iso = run_coupled([&](int i, double u, double t) { return i == 1 && t >= 1.0 ? eff * u : u; }, cross);
  ASSERT_EQ(iso.state(1).kind, IsolatedKind::Loss);
  EXPECT_NEAR(iso.state(1).effectiveness, eff, 0.005);
  EXPECT_EQ(iso.state(0).kind, IsolatedKind::None);
  // The same share judged together would be off by more than the goal's 0.05.
  double xc = 0, xco = 0;
  for (long k = 0; k < 4000; ++k) {
    const double t = k / kRate, uf = command(t), ur = 0.6 * command(t) + 60 * std::sin(2 * M_PI * 2.3 * t + 2);
    xc += (ur + cross * uf) * ur;
    xco += (ur + cross * uf) * cross * uf;
  }
  EXPECT_GT((eff * xc + xco) / (xc + xco) - eff, 0.05);
}

TEST(FaultIsolation, BothStuckAtOnceAreStuckOnBoth) {
  // Both stuck from 1 s (88 N front, -60 N rear): neither is isolated when the other is first
  // judged, so each must be judged against the other's window, not against a healthy other.
  const std::array<double, 2> held{88.0, -60.0};
  const double cross = 0.1;
  const FaultIsolator iso = run_coupled([&](int i, double u, double t) { return t >= 1.0 ? held[i] : u; }, cross);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(iso.state(i).kind, IsolatedKind::Stuck) << i;
    // As estimate i sees it: with the other's held force through the cross share (which the
    // observer's T, of DC gain I, does not have).
    EXPECT_NEAR(iso.state(i).stuck_force_n, held[i] + cross * held[1 - i], 1.0) << i;
    EXPECT_LE(iso.state(i).since_s - 1.0, IsolationConfig{}.window_s + IsolationConfig{}.confirm_s + 1e-9) << i;
  }
}

TEST(FaultIsolation, CompensatedLossIsFoundWhateverTheLaw) {
  // u = uN - M f_hat (the compensation): a loss eff gives u = uN / eff, M f_hat = (eff - 1) / eff uN
  // and an applied force equal to uN; the isolator is not told the law.
  const double eff = 0.5;
  FaultIsolator iso(IsolationConfig{}, kRate);
  for (long k = 0; k < 3000; ++k) {
    const double t = k / kRate, uN = command(t);
    FaultIsolator::Sample in;
    in.x = {uN, uN};
    in.c = {uN, uN / eff};
    in.g = {0.0, (eff - 1) / eff * uN};
    iso.step(in, t);
  }
  EXPECT_EQ(iso.state(1).kind, IsolatedKind::Loss);
  EXPECT_NEAR(iso.state(1).effectiveness, eff, 1e-6);
}

TEST(FaultIsolation, StuckEstimatesTheForceWithinTheDocumentedDelay) {
  const IsolationConfig c;
  const FaultIsolator iso = run([](double, double) { return 88.0; }, 2.0, c);
  ASSERT_EQ(iso.state(1).kind, IsolatedKind::Stuck);
  EXPECT_NEAR(iso.state(1).stuck_force_n, 88.0, 1e-6);
  EXPECT_GT(iso.state(1).since_s, 1.0);
  EXPECT_LE(iso.state(1).since_s - 1.0, c.window_s + c.confirm_s + 1e-9);
}

TEST(FaultIsolation, AForceThatDoesNotMoveIsStuckWhateverItsLevel) {
  // A total loss (0 N) and a force held just under the active threshold (10 N) leave nothing
  // for the intercept to tell from a command the estimate follows; the flat force still says
  // stuck. Compensating either as a loss would wind the command up.
  for (const double held : {0.0, 10.0}) {
    const FaultIsolator iso = run([held](double, double) { return held; });
    ASSERT_EQ(iso.state(1).kind, IsolatedKind::Stuck) << held;
    EXPECT_NEAR(iso.state(1).stuck_force_n, held, 0.5) << held;
  }
  // Without the flat rule the same 10 N reads as a loss at 0.
  IsolationConfig c;
  c.stuck_flat_ratio = 0;
  EXPECT_EQ(run([](double, double) { return 10.0; }, 4.0, c).state(1).kind, IsolatedKind::Loss);
}

TEST(FaultIsolation, StuckThenFreedReturnsToNone) {
  // Freed at 2 s: stuck is left once the window follows the command again (about window_s),
  // then none after release_s.
  const auto freed = [](double u, double t) { return t < 2.0 ? 88.0 : u; };
  EXPECT_NE(run(freed, 2.0 + IsolationConfig{}.window_s + 0.1).state(1).kind, IsolatedKind::Stuck);
  const FaultIsolator iso = run(freed, 3.5);
  EXPECT_EQ(iso.state(1).kind, IsolatedKind::None);
  EXPECT_GT(iso.state(1).since_s, 2.0);
}

TEST(FaultIsolation, AFreedActuatorIsLetGoAfterRecoverConfirmSAndStuckStillAfterConfirmS) {
  // Stuck at 88 N from 1 s, freed at 2 s. The stuck isolation waits confirm_s, whatever
  // recover_confirm_s; the return waits recover_confirm_s, whatever confirm_s.
  const auto freed = [](double u, double t) { return t < 2.0 ? 88.0 : u; };
  auto times = [&](const IsolationConfig& c) {
    double stuck_at = -1, left_at = -1;
    run(freed, 3.0, c, [&](const FaultIsolator& iso, double t) {
      const bool stuck = iso.state(1).kind == IsolatedKind::Stuck;
      if (stuck && stuck_at < 0) stuck_at = t;
      if (!stuck && stuck_at >= 0 && left_at < 0) left_at = t;
    });
    return std::make_pair(stuck_at, left_at);
  };
  IsolationConfig slow_return;
  slow_return.recover_confirm_s = 0.15;
  IsolationConfig slow_entry;
  slow_entry.confirm_s = 0.25;
  const auto base = times(IsolationConfig{});
  const auto a = times(slow_return);
  const auto b = times(slow_entry);
  ASSERT_GT(base.first, 1.0);
  ASSERT_GT(base.second, 2.0);
  EXPECT_NEAR(a.first, base.first, 1e-9);
  EXPECT_NEAR(a.second - base.second, 0.15 - IsolationConfig{}.recover_confirm_s, 1.5e-3);
  EXPECT_NEAR(b.first - base.first, 0.25 - IsolationConfig{}.confirm_s, 1.5e-3);
  EXPECT_NEAR(b.second, base.second, 1e-9);
}

TEST(FaultIsolation, HeldStuckStaysStuckUntilItFollowsTheCommandAgain) {
  // Stuck at 88 N from 1 s; once isolated (1.8 s) the command holds 88 N plus a probe (the
  // reconfiguration's stuck hold), so the fault estimate shows almost nothing (|g| <= 10 N, under
  // active_threshold_n). Stuck holds; freed at 4 s the actuator follows the probe and the isolator
  // lets it go.
  IsolationConfig c;
  c.stuck_probe_n = 10;
  for (const double freed_at : {4.0, 99.0}) {
    FaultIsolator iso(c, kRate);
    for (long k = 0; k < 6000; ++k) {
      const double t = k / kRate, uN = command(t);
      const bool held = t >= 1.8;
      const double probe = c.stuck_probe_n * std::sin(2 * M_PI * c.stuck_probe_hz * t);
      const double u = held ? 88.0 + probe : uN;
      const double a = t < 1.0 || t >= freed_at ? u : 88.0;
      FaultIsolator::Sample in;
      in.x = {uN, held ? uN + probe : uN};  // the instrument: Controller I's part and the probe
      in.c = {uN, u};
      in.g = {0.0, a - u};
      iso.step(in, t);
      if (t >= 1.8 && t < freed_at) {
        ASSERT_EQ(iso.state(1).kind, IsolatedKind::Stuck) << "t = " << t;
      }
    }
    EXPECT_EQ(iso.state(1).kind, freed_at < 6.0 ? IsolatedKind::None : IsolatedKind::Stuck) << freed_at;
    EXPECT_EQ(iso.state(0).kind, IsolatedKind::None);
  }
}

TEST(FaultIsolation, RejectsBadSettings) {
  IsolationConfig c;
  c.window_s = 0;
  EXPECT_THROW(FaultIsolator(c, kRate), InvalidSetting);
  c = IsolationConfig{};
  c.stuck_ratio = 1.5;
  EXPECT_THROW(validate_isolation_config(c), InvalidSetting);
  c = IsolationConfig{};
  c.min_effectiveness = 0;
  EXPECT_THROW(validate_isolation_config(c), InvalidSetting);
  c = IsolationConfig{};
  c.min_instrument_correlation = 1.0;
  EXPECT_THROW(validate_isolation_config(c), InvalidSetting);
  c = IsolationConfig{};
  c.recover_confirm_s = -0.1;
  try {
    validate_isolation_config(c);
    ADD_FAILURE() << "recover_confirm_s < 0 accepted";
  } catch (const InvalidSetting& e) {
    EXPECT_EQ(e.field(), "recover_confirm_s");
  }
  EXPECT_THROW(FaultIsolator(IsolationConfig{}, 0.0), std::invalid_argument);
}

TEST(FaultIsolation, StepDoesNotAllocate) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  FaultIsolator iso(IsolationConfig{}, kRate);
  const aftc::test::AllocationCounter counter;
  FaultIsolator::Sample in;
  for (int k = 0; k < 1000; ++k) {
    in.x = {command(k / kRate), command(k / kRate)};
    in.c = in.x;
    in.g = {88.0 - in.x[0], 88.0 - in.x[1]};
    iso.step(in, k / kRate);
  }
  EXPECT_EQ(counter.count(), 0);
}
