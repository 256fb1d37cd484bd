// The conversions between the cores' types and the DDS messages (aftc/dds/convert.hpp) and the
// text limits of the string fields (topics.hpp): values are copied unchanged, bit for bit; no
// network needed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aftc/dds/convert.hpp"
#include "aftc/dds/topics.hpp"

namespace aftc {
namespace {

PlantTruth sample_truth() {
  PlantTruth s;
  s.t = 1.234;
  for (int i = 0; i < 8; ++i) s.x[i] = std::ldexp(1.0 + i, -i) / 3.0;
  s.zs_ddot = -0.1 / 7;
  s.phi_ddot = 0.2 / 3;
  s.defl_f = 1e-3 / 3;
  s.defl_r = -2e-3 / 7;
  s.tire_load_f = 123.456;
  s.tire_load_r = -654.321;
  s.road_f = 0.05;
  s.road_r = 0.025;
  s.u_cmd = {100.0 / 3, -200.0 / 7};
  s.force = {90.0 / 3, -210.0 / 7};
  s.fault_n = {s.force[0] - s.u_cmd[0], s.force[1] - s.u_cmd[1]};
  return s;
}

TEST(Convert, PlantTruthToTheMessageAndBackIsExact) {
  const PlantTruth s = sample_truth();
  aftc_msgs::PlantTruth m;
  m.t_s(s.t);
  dds::to_message(s, m);
  const PlantTruth back = dds::to_core(m);
  EXPECT_EQ(back.t, s.t);
  EXPECT_EQ(back.x, s.x);
  EXPECT_EQ(back.zs_ddot, s.zs_ddot);
  EXPECT_EQ(back.phi_ddot, s.phi_ddot);
  EXPECT_EQ(back.defl_f, s.defl_f);
  EXPECT_EQ(back.defl_r, s.defl_r);
  EXPECT_EQ(back.tire_load_f, s.tire_load_f);
  EXPECT_EQ(back.tire_load_r, s.tire_load_r);
  EXPECT_EQ(back.road_f, s.road_f);
  EXPECT_EQ(back.road_r, s.road_r);
  EXPECT_EQ(back.u_cmd, s.u_cmd);
  EXPECT_EQ(back.force, s.force);
  EXPECT_EQ(back.fault_n, s.fault_n);
  EXPECT_FALSE(back.wheel_lifted_f || back.wheel_lifted_r) << "not carried";
  EXPECT_EQ(m.defl()[0], s.defl_f);
  EXPECT_EQ(m.tire_load()[1], s.tire_load_r);
}

TEST(Convert, TheTruthCarriesTheCommandItApplied) {
  aftc_msgs::ForceCommand c;
  c.uN() = {1.5, -2.5};
  c.uC() = {0.25, 0.125};
  c.f_hat_used() = {0.3, -0.7};
  c.fault_detected(true);
  c.compensation_on(true);
  c.estimate_valid(false);
  c.estimate_seq(41);
  c.sample_stamp_ns(1000);
  c.stamp_ns(1750);
  aftc_msgs::PlantTruth m;
  dds::copy_command(c, m);
  EXPECT_EQ(m.uN(), c.uN());
  EXPECT_EQ(m.uC(), c.uC());
  EXPECT_EQ(m.f_hat_used(), c.f_hat_used());
  EXPECT_TRUE(m.fault_detected());
  EXPECT_TRUE(m.compensation_on());
  EXPECT_FALSE(m.estimate_valid());
  EXPECT_EQ(m.estimate_seq(), 41u);
  EXPECT_EQ(m.command_latency_ns(), 750);
  dds::clear_controller_part(m);
  EXPECT_EQ(m.uN(), (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(m.uC(), (std::array<double, 2>{0.0, 0.0}));
  EXPECT_FALSE(m.compensation_on());
  EXPECT_EQ(m.f_hat_used(), c.f_hat_used()) << "the safe state clears only the controller part";
}

TEST(Convert, ControllerStepIntoItsCommand) {
  ControllerInput in;
  in.f_hat = {0.1 / 3, -0.2 / 3};
  in.estimate_valid = false;
  ControllerOutput out;
  out.u = {10.0 / 3, -20.0 / 7};
  out.uN = {11.0 / 3, -21.0 / 7};
  out.uC = {-1.0 / 3, 1.0 / 7};
  out.compensation_on = true;
  out.fault_detected = true;
  out.compensation_weight = 0.75;
  aftc_msgs::ForceCommand m;
  dds::to_message(in, out, m);
  EXPECT_EQ(m.u(), out.u);
  EXPECT_EQ(m.uN(), out.uN);
  EXPECT_EQ(m.uC(), out.uC);
  EXPECT_EQ(m.f_hat_used(), in.f_hat);
  EXPECT_TRUE(m.compensation_on());
  EXPECT_TRUE(m.fault_detected());
  EXPECT_FALSE(m.estimate_valid());
  EXPECT_EQ(m.compensation_weight(), 0.75);
}

TEST(Convert, ControllerInputFromASampleAndAnEstimate) {
  aftc_msgs::SensorSample s;
  s.y() = {0.1 / 3, -0.2 / 7, 0.3 / 11, -0.4 / 13};
  aftc_msgs::FaultEstimate e;
  e.f_hat() = {0.6 / 7, -0.5 / 3};
  e.residual_norm(2.0 / 3);
  ControllerInput in;
  dds::set_measurement(s, in);
  dds::set_estimate(e, in);
  EXPECT_EQ(in.y, s.y());
  EXPECT_EQ(in.f_hat, e.f_hat());
  EXPECT_EQ(in.residual_norm, e.residual_norm());
}

TEST(Convert, ObserverStepIntoItsEstimate) {
  ObserverOutput out;
  out.f_hat = {0.5 / 3, -0.25 / 7};
  out.residual = {1e-3 / 3, -2e-3 / 7, 3e-3 / 11, -4e-3 / 13};
  out.residual_norm = 0.123;
  aftc_msgs::FaultEstimate m;
  dds::to_message(out, m);
  EXPECT_EQ(m.f_hat(), out.f_hat);
  EXPECT_EQ(m.residual(), out.residual);
  EXPECT_EQ(m.residual_norm(), 0.123);
}

TEST(Convert, WireEnums) {
  for (auto t : {ControllerType::Passive, ControllerType::I, ControllerType::II}) {
    ControllerType back = ControllerType::II;
    ASSERT_TRUE(dds::from_wire(dds::to_wire(t), back));
    EXPECT_EQ(back, t);
  }
  for (auto m : {CompensationMode::Auto, CompensationMode::On, CompensationMode::Off}) {
    CompensationMode back = CompensationMode::Auto;
    ASSERT_TRUE(dds::from_wire(dds::to_wire(m), back));
    EXPECT_EQ(back, m);
  }
  ControllerType t = ControllerType::I;
  EXPECT_FALSE(dds::from_wire(3, t));
  EXPECT_EQ(t, ControllerType::I) << "unchanged on a bad value";
  EXPECT_EQ(dds::timing_of(1), dds::Timing::Lockstep);
  EXPECT_EQ(dds::timing_of(0), dds::Timing::Realtime);
}

TEST(Convert, TextLimitsFollowTheIdlBounds) {
  EXPECT_EQ(dds::text::kId, 32u);
  EXPECT_EQ(dds::text::kSecuritySubject, 128u);
  EXPECT_EQ(dds::text::kHealthDetail, 95u);
  EXPECT_EQ(dds::text::kFaultReason, 95u);
  EXPECT_EQ(dds::text::kRefusalReason, 255u);
  EXPECT_EQ(dds::clip(std::string(300, 'x'), dds::text::kRefusalReason).size(), 255u);
  EXPECT_EQ(dds::clip("short", dds::text::kHealthDetail), "short");
  FaultEvent e;
  e.id = std::string(40, 'a');
  const aftc_msgs::FaultCommand c = dds::to_fault_command(e, 1, 2);
  EXPECT_EQ(std::string(c.id()), std::string(32, 'a'));
  aftc_msgs::ComponentHealth h;
  h.detail(dds::clip(std::string(200, 'd'), dds::text::kHealthDetail));
  EXPECT_EQ(std::string(h.detail()).size(), 95u);
}

}  // namespace
}  // namespace aftc
