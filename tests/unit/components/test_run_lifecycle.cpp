// The nodes' run lifecycle (components/common/run_lifecycle.hpp): prepare, start, stop and
// refusals of run controls, run ids, stragglers and joining on samples, live run ids.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/run_lifecycle.hpp"

namespace aftc::app {
namespace {

constexpr long long kSecond = 1000000000LL;

RunRequest request(dds::RunAction action, unsigned run_id, double rate_hz = 1000.0) {
  RunRequest r;
  r.run_id = run_id;
  r.action = static_cast<unsigned char>(action);
  r.timing = static_cast<unsigned char>(dds::Timing::Lockstep);
  r.duration_s = 10.0;
  r.rate_hz = rate_hz;
  return r;
}

RunLifecycle lifecycle() { return RunLifecycle(RunLifecycle::Options{1000.0, 1.0}); }

TEST(RunLifecycle, StartsWithoutARun) {
  const RunLifecycle l = lifecycle();
  EXPECT_FALSE(l.holds_run());
  EXPECT_FALSE(l.running());
  EXPECT_EQ(l.run_id(), 0u);
  EXPECT_EQ(l.refused_run_id(), 0u);
  EXPECT_EQ(l.loop_rate_hz(), 1000.0);
}

TEST(RunLifecycle, PrepareOfANewRunPreparesItOnce) {
  RunLifecycle l = lifecycle();
  const RunDecision d = l.on_control(request(dds::RunAction::Prepare, 7));
  EXPECT_TRUE(d.prepare);
  EXPECT_FALSE(d.start || d.stop || d.refused);
  EXPECT_FALSE(l.holds_run()) << "nothing changes until the node reports what it did";
  l.prepared(7, dds::Timing::Lockstep, 5 * kSecond);
  EXPECT_TRUE(l.holds_run());
  EXPECT_EQ(l.run_id(), 7u);
  EXPECT_EQ(l.timing(), dds::Timing::Lockstep);
  const RunDecision again = l.on_control(request(dds::RunAction::Prepare, 7));
  EXPECT_FALSE(again.prepare || again.start || again.stop || again.refused);
}

TEST(RunLifecycle, StartStartsThePreparedRunWithoutPreparingItAgain) {
  RunLifecycle l = lifecycle();
  l.prepared(7, dds::Timing::Lockstep, 0);
  const RunDecision d = l.on_control(request(dds::RunAction::Start, 7));
  EXPECT_TRUE(d.start);
  EXPECT_FALSE(d.prepare);
  l.started();
  EXPECT_TRUE(l.running());
  const RunDecision again = l.on_control(request(dds::RunAction::Start, 7));
  EXPECT_FALSE(again.start || again.prepare) << "a Start of the run in progress changes nothing";
  const RunDecision prepare = l.on_control(request(dds::RunAction::Prepare, 7));
  EXPECT_FALSE(prepare.start || prepare.prepare) << "a Prepare of the run in progress changes nothing";
}

TEST(RunLifecycle, StartOfAnotherRunPreparesAndStartsIt) {
  RunLifecycle l = lifecycle();
  RunDecision d = l.on_control(request(dds::RunAction::Start, 3));
  EXPECT_TRUE(d.prepare && d.start);
  l.prepared(3, dds::Timing::Realtime, 0);
  l.started();
  d = l.on_control(request(dds::RunAction::Start, 4));
  EXPECT_TRUE(d.prepare && d.start);
  d = l.on_control(request(dds::RunAction::Prepare, 5));
  EXPECT_TRUE(d.prepare);
  EXPECT_FALSE(d.start);
}

TEST(RunLifecycle, AFinishedRunStaysHeldAndAStartResumesIt) {
  RunLifecycle l = lifecycle();
  l.prepared(7, dds::Timing::Realtime, 0);
  l.started();
  l.finished();
  EXPECT_TRUE(l.holds_run());
  EXPECT_FALSE(l.running());
  const RunDecision d = l.on_control(request(dds::RunAction::Start, 7));
  EXPECT_TRUE(d.start);
  EXPECT_FALSE(d.prepare);
}

TEST(RunLifecycle, StopIsNeverRefusedAndEndsTheRunOnlyWhenTheNodeSaysSo) {
  RunLifecycle l = lifecycle();
  l.prepared(7, dds::Timing::Realtime, 0);
  l.started();
  RunRequest stop = request(dds::RunAction::Stop, 0, std::numeric_limits<double>::quiet_NaN());
  stop.duration_s = std::numeric_limits<double>::infinity();
  const RunDecision d = l.on_control(stop);
  EXPECT_TRUE(d.stop);
  EXPECT_FALSE(d.refused || d.prepare || d.start);
  EXPECT_TRUE(l.holds_run()) << "observer and controller keep their run on a Stop";
  l.stopped();
  EXPECT_FALSE(l.holds_run());
  EXPECT_FALSE(l.running());
  EXPECT_EQ(l.run_id(), 7u) << "the last run's id stays";
  EXPECT_TRUE(l.on_control(request(dds::RunAction::Prepare, 7)).prepare) << "a stopped run is prepared anew";
}

TEST(RunLifecycle, RunsThisNodeCannotDoAreRefusedWithTheReason) {
  RunLifecycle l = lifecycle();
  l.prepared(7, dds::Timing::Realtime, 0);
  RunDecision d = l.on_control(request(dds::RunAction::Prepare, 8, 500.0));
  EXPECT_TRUE(d.refused);
  EXPECT_FALSE(d.prepare || d.start);
  EXPECT_EQ(d.reason, "the run needs 500 Hz, this component runs at 1000 Hz (--rate, rate_hz)");
  EXPECT_EQ(l.refused_run_id(), 8u);
  EXPECT_EQ(l.refusal_reason(), d.reason);
  EXPECT_EQ(l.run_id(), 7u) << "a refusal leaves the run held alone";

  RunRequest r = request(dds::RunAction::Start, 9);
  r.duration_s = std::numeric_limits<double>::infinity();
  d = l.on_control(r);
  EXPECT_TRUE(d.refused);
  EXPECT_NE(d.reason.find("duration_s inf is not finite or above 3600 s"), std::string::npos) << d.reason;
  r.duration_s = 3600.5;
  EXPECT_TRUE(l.on_control(r).refused);
  r = request(dds::RunAction::Prepare, 9);
  r.action = 3;
  EXPECT_EQ(l.on_control(r).reason, "unknown action 3");
  r = request(dds::RunAction::Prepare, 9);
  r.timing = 2;
  EXPECT_EQ(l.on_control(r).reason, "unknown timing 2");
  EXPECT_EQ(l.refused_run_id(), 9u);

  // The next accepted one clears the refusal, even when it changes nothing.
  d = l.on_control(request(dds::RunAction::Prepare, 7));
  EXPECT_FALSE(d.refused || d.prepare);
  EXPECT_EQ(l.refused_run_id(), 0u);
  EXPECT_EQ(l.refusal_reason(), "");
}

TEST(RunLifecycle, APrepareThatFailsIsRecordedAsARefusalAndTheRunHeldStays) {
  RunLifecycle l = lifecycle();
  l.prepared(7, dds::Timing::Realtime, 0);
  l.started();
  ASSERT_TRUE(l.on_control(request(dds::RunAction::Prepare, 8)).prepare);
  l.refuse(8, "cannot prepare the run: no road");
  EXPECT_EQ(l.refused_run_id(), 8u);
  EXPECT_EQ(l.refusal_reason(), "cannot prepare the run: no road");
  EXPECT_EQ(l.run_id(), 7u);
  EXPECT_TRUE(l.running());
}

TEST(RunLifecycle, SamplesOfAnotherRunAreStragglersForTheGraceTimeAfterAPrepare) {
  RunLifecycle l = lifecycle();
  EXPECT_EQ(l.sample_run(4, 10 * kSecond), SampleRun::Other) << "no run yet: join";
  l.prepared(7, dds::Timing::Lockstep, 10 * kSecond);
  EXPECT_EQ(l.sample_run(7, 10 * kSecond), SampleRun::Current);
  EXPECT_EQ(l.sample_run(6, 10 * kSecond + kSecond / 2), SampleRun::Straggler);
  EXPECT_EQ(l.sample_run(6, 11 * kSecond + 1), SampleRun::Other);
  l.joined(6);
  EXPECT_EQ(l.run_id(), 6u);
  EXPECT_EQ(l.timing(), dds::Timing::Realtime) << "a joined run is realtime";
  EXPECT_EQ(l.sample_run(6, 12 * kSecond), SampleRun::Current);
  EXPECT_EQ(l.sample_run(5, 12 * kSecond), SampleRun::Other) << "joining starts no grace time";
}

TEST(RunLifecycle, JoiningWithoutAPrepareHasNoGraceTime) {
  RunLifecycle l = lifecycle();
  l.joined(4000000001u);
  EXPECT_TRUE(l.holds_run());
  EXPECT_EQ(l.sample_run(4000000001u, 0), SampleRun::Current);
  EXPECT_EQ(l.sample_run(4000000002u, 0), SampleRun::Other);
}

TEST(RunLifecycle, LiveRunIdsAreNewEveryTenthOfASecondAndAboveSupervisorIds) {
  const long long t = 1700000000123LL;  // ms since the epoch
  const unsigned id = RunLifecycle::live_run_id(t);
  EXPECT_EQ(id, 4000000000u + static_cast<unsigned>((t / 100) % 290000000));
  EXPECT_EQ(RunLifecycle::live_run_id(t + 50), id) << "same tenth of a second";
  EXPECT_EQ(RunLifecycle::live_run_id(t + 100), id + 1);
  EXPECT_GE(RunLifecycle::live_run_id(0), 4000000000u);
  EXPECT_LT(RunLifecycle::live_run_id(28999999999LL * 100 + 99), 4290000000u);
}

}  // namespace
}  // namespace aftc::app
