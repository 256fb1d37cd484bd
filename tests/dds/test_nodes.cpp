// Tier 2: each of the three nodes in process on its own participant, driven over DDS by the
// test (own domain and topic prefix): the plant answers run control in its health and steps in
// lockstep with the commands it gets; the controller answers samples with the commands of the
// pure core, bit for bit; the observer joins a run it sees on the samples without a prepare;
// nodes built while a live plant streams act only in their runner; a lockstep command that came
// before its step may run is stepped when it may.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>
#include <vector>

#include "aftc/design/design.hpp"
#include "aftc/dds/convert.hpp"
#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"
#include "controller_node.hpp"
#include "observer_node.hpp"
#include "plant_node.hpp"
#include "runner.hpp"

using namespace std::chrono_literals;

namespace aftc {
namespace {

dds::ParticipantOptions options(const std::string& test, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = 199 + getpid() % 4;
  o.qos_file = std::string(AFTC_SOURCE_DIR) + "/deploy/qos/aftc_qos.xml";
  o.topic_prefix = test + std::to_string(getpid());
  o.name = name;
  return o;
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout = 10000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

/// Keeps the latest message of a topic (and every one by seq), thread-safe.
template <class T>
class Inbox {
 public:
  void put(const T& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = m;
    by_seq_[seq_of(m)] = m;
  }
  std::optional<T> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  std::optional<T> at(unsigned long long seq) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = by_seq_.find(seq);
    return it == by_seq_.end() ? std::nullopt : std::optional<T>(it->second);
  }

 private:
  template <class M>
  static unsigned long long seq_of(const M& m) {
    return m.seq();
  }
  mutable std::mutex mutex_;
  std::optional<T> latest_;
  std::map<unsigned long long, T> by_seq_;
};

aftc_msgs::RunControl run_control(unsigned run_id, dds::RunAction action, dds::Timing timing, double rate_hz,
                                  double duration_s = 0) {
  aftc_msgs::RunControl rc;
  rc.vehicle_id(1);
  rc.run_id(run_id);
  rc.action(static_cast<unsigned char>(action));
  rc.timing(static_cast<unsigned char>(timing));
  rc.duration_s(duration_s);
  rc.rate_hz(rate_hz);
  rc.case_name("node_test");
  rc.controller_type(dds::to_wire(ControllerType::II));
  rc.compensation_mode(dds::to_wire(CompensationMode::Auto));
  return rc;
}

/// Writes `rc` (again, until the node's health says `answered`, or 10 s).
template <class Writer, class Pred>
bool send_until(Writer& w, aftc_msgs::RunControl rc, Pred answered) {
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (!answered()) {
    if (std::chrono::steady_clock::now() > end) return false;
    w.write(rc);
    std::this_thread::sleep_for(50ms);
  }
  return true;
}

using HealthReader = dds::Reader<aftc_msgs::ComponentHealth, aftc_msgs::ComponentHealthPubSubType>;
using ControlWriter = dds::Writer<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>;

plant::PlantNodeConfig bump_plant() {
  plant::PlantNodeConfig config;
  config.scenario.road.type = "bump";
  return config;
}

/// A plant node on the paper bump in its own runner thread, and the test's side of its topics:
/// samples, truth and health kept, run controls and commands to write.
struct PlantRig {
  explicit PlantRig(const std::string& test)
      : node_participant(options(test, "plant")),
        node(bump_plant(), node_participant),
        runner([this] { node.run(stop); }),
        feeder(options(test, "feeder")),
        sample_reader(feeder, dds::topic::kSensor, "periodic_reader", [this](const aftc_msgs::SensorSample& s) { samples.put(s); }),
        // The truth comes in batches (in lockstep at the latest 20 ms after its step).
        truth_reader(feeder, dds::topic::kTruthBatch, "truth_batch_reader", [this](const aftc_msgs::PlantTruthBatch& b) {
          for (const auto& t : b.truths()) truth.put(t);
        }),
        health_reader(feeder, dds::topic::kHealth, "health_reader", [this](const aftc_msgs::ComponentHealth& h) { health.put(h); }),
        control(feeder, dds::topic::kRunControl, "state_command_writer", 0, 1),
        commands(feeder, dds::topic::kCommand, "periodic_writer", 1000, 1) {}
  ~PlantRig() { stop_node(); }
  bool matched() {
    return wait_for([&] { return commands.matched() > 0 && sample_reader.matched() > 0 && truth_reader.matched() > 0; });
  }
  void stop_node() {
    stop = true;
    if (runner.joinable()) runner.join();
  }

  dds::Participant node_participant;
  plant::PlantNode node;
  std::atomic<bool> stop{false};
  std::thread runner;
  dds::Participant feeder;
  Inbox<aftc_msgs::SensorSample> samples;
  Inbox<aftc_msgs::PlantTruth> truth;
  Inbox<aftc_msgs::ComponentHealth> health;
  dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> sample_reader;
  dds::Reader<aftc_msgs::PlantTruthBatch, aftc_msgs::PlantTruthBatchPubSubType> truth_reader;
  HealthReader health_reader;
  ControlWriter control;
  dds::Writer<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType> commands;
};

TEST(NodesInProcess, PlantAnswersRunControlAndStepsInLockstepWithTheCommands) {
  PlantRig rig("plantnode");
  auto [samples, truth, health, control, commands] = std::tie(rig.samples, rig.truth, rig.health, rig.control, rig.commands);
  ASSERT_TRUE(rig.matched());

  // A run at another rate is refused, with the reason in the health.
  ASSERT_TRUE(send_until(control, run_control(20, dds::RunAction::Prepare, dds::Timing::Lockstep, 500.0), [&] {
    const auto h = health.latest();
    return h && h->refused_run_id() == 20;
  })) << "the plant did not refuse a run at 500 Hz";
  const auto refused = *health.latest();
  EXPECT_NE(std::string(refused.refusal_reason()).find("needs 500 Hz"), std::string::npos) << refused.refusal_reason();
  EXPECT_EQ(std::string(refused.component_name()), "plant");
  EXPECT_EQ(refused.pid(), static_cast<int32_t>(getpid()));
  EXPECT_EQ(std::string(refused.host()), dds::host_name());
  EXPECT_EQ(refused.state(), static_cast<unsigned char>(dds::HealthState::Ready));

  // Prepare 5 samples in lockstep: ready for run 21, the refusal cleared.
  constexpr unsigned long long kSamples = 5;
  ASSERT_TRUE(send_until(control, run_control(21, dds::RunAction::Prepare, dds::Timing::Lockstep, 1000.0, kSamples * 1e-3), [&] {
    const auto h = health.latest();
    return h && h->run_id() == 21;
  })) << "the plant did not prepare run 21";
  EXPECT_EQ(health.latest()->refused_run_id(), 0u);
  EXPECT_EQ(health.latest()->state(), static_cast<unsigned char>(dds::HealthState::Ready));
  EXPECT_FALSE(samples.latest().has_value()) << "a prepared run does not step before its start";

  aftc_msgs::RunControl start = run_control(21, dds::RunAction::Start, dds::Timing::Lockstep, 1000.0, kSamples * 1e-3);
  control.write(start);
  for (unsigned long long k = 0; k < kSamples; ++k) {
    ASSERT_TRUE(wait_for([&] { return samples.at(k).has_value(); })) << "no sample " << k;
    const aftc_msgs::SensorSample s = *samples.at(k);
    EXPECT_EQ(s.run_id(), 21u);
    EXPECT_DOUBLE_EQ(s.t_s(), k * 1e-3);
    aftc_msgs::ForceCommand c;
    c.vehicle_id(1);
    c.run_id(21);
    c.seq(k);
    c.u() = {10.0 * k, -5.0 * k};
    c.uN() = {10.0 * k, -5.0 * k};
    c.estimate_seq(k);
    c.estimate_valid(true);
    c.sample_stamp_ns(s.stamp_ns());
    c.stamp_ns(s.stamp_ns() + 1000);
    commands.write(c);
    ASSERT_TRUE(wait_for([&] { return truth.at(k).has_value(); })) << "no truth " << k;
    const aftc_msgs::PlantTruth t = *truth.at(k);
    EXPECT_EQ(t.run_id(), 21u);
    EXPECT_EQ(t.y(), s.y()) << "truth " << k << " carries the measurement published";
    EXPECT_EQ(t.u_cmd(), c.u()) << "truth " << k << " applies the command";
    EXPECT_EQ(t.force(), c.u()) << "no fault: the actuators apply the command";
    EXPECT_EQ(t.uN(), c.uN());
    EXPECT_EQ(t.estimate_seq(), k);
    EXPECT_EQ(t.command_latency_ns(), 1000);
    EXPECT_FALSE(t.command_late());
    EXPECT_FALSE(t.command_missing());
  }
  // The run ends after its duration: no sample 5, ready again.
  ASSERT_TRUE(wait_for([&] {
    const auto h = health.latest();
    return h && h->seq() == kSamples && h->state() == static_cast<unsigned char>(dds::HealthState::Ready);
  })) << "the plant did not finish run 21";
  EXPECT_FALSE(samples.at(kSamples).has_value());
  EXPECT_NE(truth.at(kSamples - 1)->x(), (std::array<double, 8>{})) << "the bump moved the car";
  rig.stop_node();
  EXPECT_TRUE(wait_for([&] { return health.latest()->state() == static_cast<unsigned char>(dds::HealthState::Stopping); }))
      << "no health 'stopping' at the end";
}

// The lockstep plant steps from the commands it holds at every poll: a command that is there is
// stepped as soon as its step may run, whatever the order it came in. (A plant that stepped only
// inside the listener of the command arriving would keep command 1, come before command 0, and
// never step it: sample 1 answered, never stepped.)
TEST(NodesInProcess, ALockstepCommandThatCameEarlyIsSteppedWhenItsStepMayRun) {
  PlantRig rig("earlycmd");
  auto [samples, truth, health, control, commands] = std::tie(rig.samples, rig.truth, rig.health, rig.control, rig.commands);
  ASSERT_TRUE(rig.matched());
  ASSERT_TRUE(send_until(control, run_control(31, dds::RunAction::Prepare, dds::Timing::Lockstep, 1000.0, 3e-3), [&] {
    const auto h = health.latest();
    return h && h->run_id() == 31;
  })) << "the plant did not prepare run 31";
  aftc_msgs::RunControl start = run_control(31, dds::RunAction::Start, dds::Timing::Lockstep, 1000.0, 3e-3);
  control.write(start);
  ASSERT_TRUE(wait_for([&] { return samples.at(0).has_value(); })) << "no sample 0";
  auto command = [](unsigned long long k, double u) {
    aftc_msgs::ForceCommand c;
    c.vehicle_id(1);
    c.run_id(31);
    c.seq(k);
    c.u() = {u, -u};
    c.uN() = {u, -u};
    return c;
  };
  aftc_msgs::ForceCommand early = command(1, 20.0), first = command(0, 10.0);
  commands.write(early);  // before command 0: its step cannot run yet
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(samples.at(1).has_value()) << "the plant stepped without command 0";
  commands.write(first);
  ASSERT_TRUE(wait_for([&] { return samples.at(2).has_value(); })) << "command 1, there before its step, was not stepped";
  ASSERT_TRUE(wait_for([&] { return truth.at(1).has_value(); }));
  EXPECT_EQ(truth.at(0)->u_cmd(), (std::array<double, 2>{10.0, -10.0}));
  EXPECT_EQ(truth.at(1)->u_cmd(), (std::array<double, 2>{20.0, -20.0})) << "step 1 applies the command that came early";
  rig.stop_node();
}

// A plant that receives a Start for a run it never prepared (a restarted plant gets the last
// Start of the run in progress as a late joiner) refuses it and stays at rest: that run began
// with another plant process, and re-running it from its start under the same id would splice a
// second vehicle onto the recording. A run it prepares itself then runs.
TEST(NodesInProcess, APlantRefusesToStartARunItNeverPrepared) {
  PlantRig rig("unprepared");
  auto [samples, truth, health, control, commands] = std::tie(rig.samples, rig.truth, rig.health, rig.control, rig.commands);
  ASSERT_TRUE(rig.matched());
  ASSERT_TRUE(send_until(control, run_control(41, dds::RunAction::Start, dds::Timing::Realtime, 1000.0, 0.5), [&] {
    const auto h = health.latest();
    return h && h->refused_run_id() == 41;
  })) << "the plant did not refuse a Start of a run it never prepared";
  EXPECT_NE(std::string(health.latest()->refusal_reason()).find("started with another plant process"), std::string::npos)
      << health.latest()->refusal_reason();
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(samples.latest().has_value()) << "the plant stepped a run it never prepared";
  ASSERT_TRUE(send_until(control, run_control(42, dds::RunAction::Prepare, dds::Timing::Lockstep, 1000.0, 1e-3), [&] {
    const auto h = health.latest();
    return h && h->run_id() == 42;
  })) << "the plant did not prepare run 42";
  EXPECT_EQ(health.latest()->refused_run_id(), 0u);
  aftc_msgs::RunControl start = run_control(42, dds::RunAction::Start, dds::Timing::Lockstep, 1000.0, 1e-3);
  control.write(start);
  ASSERT_TRUE(wait_for([&] { return samples.at(0).has_value(); })) << "the run it prepared did not start";
  EXPECT_EQ(samples.at(0)->run_id(), 42u);
  rig.stop_node();
}

TEST(NodesInProcess, ControllerAnswersEachSampleWithThePureCoresCommand) {
  const DesignResult d = design(VehicleConfig{});
  dds::Participant node_participant(options("ctlnode", "controller"));
  controller::ControllerNodeConfig config;
  controller::ControllerNode node(config, d, node_participant);
  std::atomic<bool> stop{false};
  std::thread runner([&] { node.run(stop); });

  dds::Participant feeder(options("ctlnode", "feeder"));
  Inbox<aftc_msgs::ForceCommand> commands;
  Inbox<aftc_msgs::ComponentHealth> health;
  dds::Reader<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType> command_reader(
      feeder, dds::topic::kCommand, "periodic_reader", [&](const aftc_msgs::ForceCommand& c) { commands.put(c); });
  HealthReader health_reader(feeder, dds::topic::kHealth, "health_reader",
                             [&](const aftc_msgs::ComponentHealth& h) { health.put(h); });
  ControlWriter control(feeder, dds::topic::kRunControl, "state_command_writer", 0, 1);
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> samples(feeder, dds::topic::kSensor,
                                                                                 "periodic_writer", 1000, 1);
  dds::Writer<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType> estimates(feeder, dds::topic::kEstimate,
                                                                                     "periodic_writer", 1000, 1);
  ASSERT_TRUE(wait_for([&] { return samples.matched() > 0 && estimates.matched() > 0 && command_reader.matched() > 0; }));
  ASSERT_TRUE(send_until(control, run_control(31, dds::RunAction::Prepare, dds::Timing::Lockstep, 1000.0, 1.0), [&] {
    const auto h = health.latest();
    return h && h->run_id() == 31;
  })) << "the controller did not prepare run 31";

  // Lockstep: command k answers sample k with estimate k (f_hat_0 = 0). A constant estimate
  // above the diagnosis threshold switches the compensation on after a few samples.
  constexpr unsigned long long kSamples = 20;
  auto y_of = [](unsigned long long k) {
    const double t = k * 1e-3;
    return std::array<double, 4>{0.02 * std::sin(9 * t), -0.003 * std::cos(4 * t), 0.002 * t, -0.001 * t};
  };
  const std::array<double, 2> f_hat{0.6, -0.4};
  ControllerCore core(d, 1000.0, config.diagnosis, config.type, config.mode);
  for (unsigned long long k = 0; k < kSamples; ++k) {
    if (k > 0) {
      aftc_msgs::FaultEstimate e;
      e.vehicle_id(1);
      e.run_id(31);
      e.seq(k);
      e.f_hat() = f_hat;
      e.residual_norm(0.5);
      estimates.write(e);
    }
    aftc_msgs::SensorSample s;
    s.vehicle_id(1);
    s.run_id(31);
    s.seq(k);
    s.t_s(k * 1e-3);
    s.stamp_ns(dds::monotonic_ns());
    s.y() = y_of(k);
    samples.write(s);
    ASSERT_TRUE(wait_for([&] { return commands.at(k).has_value(); })) << "no command for sample " << k;

    ControllerInput in;
    in.y = y_of(k);
    if (k > 0) {
      in.f_hat = f_hat;
      in.residual_norm = 0.5;
    }
    ControllerOutput out;
    ASSERT_TRUE(core.step(in, k * 1e-3, out));
    const aftc_msgs::ForceCommand c = *commands.at(k);
    EXPECT_EQ(c.run_id(), 31u);
    EXPECT_EQ(c.u()[0], out.u[0]) << "command " << k;
    EXPECT_EQ(c.u()[1], out.u[1]) << "command " << k;
    EXPECT_EQ(c.uC()[0], out.uC[0]) << "command " << k;
    EXPECT_EQ(c.compensation_on(), out.compensation_on) << "command " << k;
    EXPECT_EQ(c.f_hat_used()[0], in.f_hat[0]);
    EXPECT_EQ(c.estimate_seq(), k);
    EXPECT_TRUE(c.estimate_valid());
  }
  EXPECT_TRUE(commands.at(kSamples - 1)->compensation_on()) << "the estimate should have switched compensation on";
  ASSERT_TRUE(wait_for([&] {
    const auto h = health.latest();
    return h && h->seq() == kSamples - 1 && h->state() == static_cast<unsigned char>(dds::HealthState::Running);
  })) << "the controller's health does not show the run";
  stop = true;
  runner.join();
}

/// A live run's samples at about 1 kHz from a thread of its own, while it exists.
class LivePlant {
 public:
  explicit LivePlant(dds::Participant& p) : samples_(p, dds::topic::kSensor, "periodic_writer", 1000, 1) {
    thread_ = std::thread([this] {
      for (unsigned long long k = 0; streaming_; ++k) {
        aftc_msgs::SensorSample s;
        s.vehicle_id(1);
        s.run_id(4000000777u);
        s.seq(k);
        s.t_s(k * 1e-3);
        s.stamp_ns(dds::monotonic_ns());
        samples_.write(s);
        std::this_thread::sleep_for(1ms);
      }
    });
  }
  ~LivePlant() {
    streaming_ = false;
    thread_.join();
  }

 private:
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> samples_;
  std::atomic<bool> streaming_{true};
  std::thread thread_;
};

/// A node's run() on a thread of its own, while it exists (declare it after the node).
class NodeLoop {
 public:
  template <class Node>
  explicit NodeLoop(Node& node) : thread_([this, &node] { node.run(stop_); }) {}
  ~NodeLoop() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(NodesInProcess, NodesBuiltWhileALivePlantStreamsActOnlyInTheirRunner) {
  // A live plant streams at once, so samples reach a node's readers while it is being built and
  // before its runner runs. A node acts only in its runner (no listener logic): nothing may be
  // answered before the runner starts, and once it runs every answer carries the node's vehicle id.
  const DesignResult d = design(VehicleConfig{});
  dds::Participant node_participant(options("livebuild", "nodes"));
  dds::Participant feeder(options("livebuild", "feeder"));
  std::atomic<int> foreign{0};
  Inbox<aftc_msgs::ForceCommand> commands;
  Inbox<aftc_msgs::FaultEstimate> estimates;
  dds::Reader<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType> command_reader(
      feeder, dds::topic::kCommand, "periodic_reader", [&](const aftc_msgs::ForceCommand& c) {
        commands.put(c);
        if (c.vehicle_id() != 1) ++foreign;
      });
  dds::Reader<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType> estimate_reader(
      feeder, dds::topic::kEstimate, "periodic_reader", [&](const aftc_msgs::FaultEstimate& e) {
        estimates.put(e);
        if (e.vehicle_id() != 1) ++foreign;
      });
  const LivePlant plant(feeder);
  controller::ControllerNode controller(controller::ControllerNodeConfig{}, d, node_participant);
  observer::ObserverNode observer(observer::ObserverNodeConfig{}, d, node_participant);
  ASSERT_TRUE(wait_for([&] { return command_reader.matched() > 0 && estimate_reader.matched() > 0; }));
  std::this_thread::sleep_for(100ms);  // about 100 samples reach the readers of nodes not running
  EXPECT_FALSE(commands.latest().has_value()) << "the controller answered before its runner ran";
  EXPECT_FALSE(estimates.latest().has_value()) << "the observer answered before its runner ran";
  const long long started_ns = dds::monotonic_ns();
  const NodeLoop controller_loop(controller);
  const NodeLoop observer_loop(observer);
  ASSERT_TRUE(wait_for([&] { const auto c = commands.latest(); return c && c->stamp_ns() > started_ns; }))
      << "the controller never answered once running";
  ASSERT_TRUE(wait_for([&] { const auto e = estimates.latest(); return e && e->stamp_ns() > started_ns; }))
      << "the observer never answered once running";
  EXPECT_EQ(foreign.load(), 0) << "answers without the node's vehicle id";
}

TEST(NodesInProcess, ARealTimePlantSleepsBetweenItsTicks) {
  // A live real-time plant without a controller: its runner wakes for each tick and each budget's
  // end (and its health), a few polls a period; a runner that polled while waiting for the next
  // tick would make hundreds of thousands a second.
  dds::Participant p(options("rtplant", "plant"));
  plant::PlantNodeConfig config;
  config.scenario.road.type = "bump";
  config.autostart = true;
  config.autostart_wait_s = 0;  // no controller and observer to wait for
  plant::PlantNode node(config, p);
  std::atomic<bool> stop{false};
  app::Runner runner(stop);
  node.attach(runner);
  const long long started = dds::monotonic_ns();
  std::thread loop([&] { runner.run(); });
  std::this_thread::sleep_for(500ms);
  const unsigned long long polls = runner.polls();
  const double elapsed_ms = (dds::monotonic_ns() - started) * 1e-6;
  stop = true;
  runner.wake();
  loop.join();
  EXPECT_GT(polls, elapsed_ms) << "the plant was not polled every period";
  EXPECT_LT(polls, 10 * elapsed_ms) << polls << " polls in " << elapsed_ms << " ms: the runner spins";
}

TEST(NodesInProcess, ObserverJoinsARunSeenOnItsSamplesWithoutAPrepare) {
  const DesignResult d = design(VehicleConfig{});
  dds::Participant node_participant(options("obsjoin", "observer"));
  observer::ObserverNodeConfig config;
  observer::ObserverNode node(config, d, node_participant);
  std::atomic<bool> stop{false};
  std::thread runner([&] { node.run(stop); });

  dds::Participant feeder(options("obsjoin", "feeder"));
  Inbox<aftc_msgs::FaultEstimate> estimates;
  Inbox<aftc_msgs::ComponentHealth> health;
  dds::Reader<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType> estimate_reader(
      feeder, dds::topic::kEstimate, "periodic_reader", [&](const aftc_msgs::FaultEstimate& e) { estimates.put(e); });
  HealthReader health_reader(feeder, dds::topic::kHealth, "health_reader",
                             [&](const aftc_msgs::ComponentHealth& h) { health.put(h); });
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> samples(feeder, dds::topic::kSensor,
                                                                                 "periodic_writer", 1000, 1);
  dds::Writer<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType> commands(feeder, dds::topic::kCommand,
                                                                                  "periodic_writer", 1000, 1);
  ASSERT_TRUE(wait_for([&] { return samples.matched() > 0 && commands.matched() > 0 && estimate_reader.matched() > 0; }));
  ASSERT_TRUE(wait_for([&] { return health.latest().has_value(); }));
  EXPECT_EQ(std::string(health.latest()->detail()), "waiting for samples");

  // A live run (no run control): the observer joins at the next sample after it noticed the
  // run, from state zero there, and estimates every later sample.
  constexpr unsigned live_run = 4000000123u;
  unsigned long long k = 0;
  auto send = [&] {
    aftc_msgs::SensorSample s;
    s.vehicle_id(1);
    s.run_id(live_run);
    s.seq(k);
    s.t_s(k * 1e-3);
    s.stamp_ns(dds::monotonic_ns());
    s.y() = {0.001 * k, 0, 0, 0};
    samples.write(s);
    aftc_msgs::ForceCommand c;
    c.vehicle_id(1);
    c.run_id(live_run);
    c.seq(k);
    commands.write(c);
    ++k;
  };
  const bool estimated = wait_for([&] {
    send();
    std::this_thread::sleep_for(1ms);
    const auto e = estimates.latest();
    return e && e->run_id() == live_run;
  });
  ASSERT_TRUE(estimated) << "the observer did not join the live run";
  const unsigned long long first = estimates.latest()->seq();
  for (int i = 0; i < 10; ++i) send();
  ASSERT_TRUE(wait_for([&] { return estimates.at(k).has_value(); })) << "no estimate " << k;
  for (unsigned long long seq = first; seq <= k; ++seq) EXPECT_TRUE(estimates.at(seq).has_value()) << "estimate " << seq;
  // While the live plant streams (a pause of 5 periods is a silent plant), its health shows the run.
  ASSERT_TRUE(wait_for([&] {
    send();
    std::this_thread::sleep_for(1ms);
    const auto h = health.latest();
    return h && h->run_id() == live_run && h->state() == static_cast<unsigned char>(dds::HealthState::Running);
  })) << "the observer's health does not show the joined run";
  stop = true;
  runner.join();
}

}  // namespace
}  // namespace aftc
