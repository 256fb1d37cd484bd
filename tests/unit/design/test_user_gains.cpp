// A user's own Controller I and observer gain: the files, their checks, the verified design, the
// gains file, and the controller core running any order (aftc/design/user_gains.hpp).
#include "aftc/design/user_gains.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "aftc/config/config_error.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/model/sampled_gains.hpp"
#include "aftc/runtime/controller_core.hpp"
#include "../config_fixture.hpp"
#include "../design_fixture.hpp"

namespace aftc {
namespace {

using test::paper_design;

std::string temp_path(const std::string& name) {
  return (test::temp_dir("aftc_user_gains") / name).string();
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

/// Skyhook damping, 1500 N s/m at each body corner: a static (order 0) output feedback.
const char* kSkyhook =
    "time: continuous\nAc: []\nBc: []\nCc: []\nDc:\n  - [-1500, 1800, 0, 0]\n  - [-1500, -2250, 0, 0]\n";

DesignResult user(const std::string& k_path, const std::string& l_path = "", double rate_hz = 1000.0) {
  std::optional<Matrix> L;
  if (!l_path.empty()) L = read_observer_file(l_path);
  return user_design(VehicleConfig{}, read_controller_file(k_path), L, {k_path, l_path}, rate_hz);
}

/// The file, field and value of the ConfigError that `f` throws.
template <class F>
void expect_refused(F f, const std::string& file, const std::string& field, const std::string& value_part) {
  try {
    f();
    ADD_FAILURE() << "not refused: " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.value().find(value_part), std::string::npos) << e.what();
  }
}

TEST(UserGains, TheBuiltInDesignWrittenOutAndReadBackIsTheSameBitForBit) {
  const DesignResult& b = paper_design();
  const std::string k = temp_path("builtin_K.yaml"), l = temp_path("builtin_L.yaml");
  write_controller_file(b, k);
  write_observer_file(b.L, l);
  const DesignResult u = user(k, l);
  EXPECT_EQ(u.config.design.controller.method, ControllerMethod::User);
  EXPECT_EQ(u.config.design.observer.method, ObserverMethod::User);
  EXPECT_EQ(u.K.Ac, b.K.Ac);
  EXPECT_EQ(u.K.Bc, b.K.Bc);
  EXPECT_EQ(u.K.Cc, b.K.Cc);
  EXPECT_EQ(u.K.Dc, b.K.Dc);
  EXPECT_EQ(u.L, b.L);
  EXPECT_EQ(u.M, b.M);
  // Figures beside the built-in's: the same controller has the same norm; an H2 cost is reported.
  EXPECT_EQ(u.hinf_norm_verified, b.hinf_norm_verified);
  EXPECT_EQ(u.observer_norm_verified, b.observer_norm_verified);
  EXPECT_GT(u.h2_cost, 0);
  EXPECT_EQ(u.gamma, 0);
  // The gains file records method user and is read back with the same gains.
  const std::string g = temp_path("builtin_user_gains.yaml");
  write_gains_file(u, g);
  const DesignResult r = load_gains_for(g, VehicleConfig{});
  EXPECT_EQ(r.config.design.controller.method, ControllerMethod::User);
  EXPECT_EQ(r.K.Ac, b.K.Ac);
  EXPECT_EQ(r.L, b.L);
}

TEST(UserGains, AStaticControllerRunsInTheCoreAndTheGainsFile) {
  const std::string k = write("skyhook.yaml", kSkyhook);
  const DesignResult u = user(k);
  EXPECT_EQ(u.K.Ac.rows(), 0);
  EXPECT_TRUE(u.closed_loop_stable);
  EXPECT_EQ(u.observer_method, ObserverMethod::Riccati);  // no observer file: the built-in observer
  EXPECT_EQ(u.L, paper_design().L);
  EXPECT_TRUE(std::isinf(u.h2_cost));  // Dc != 0 with sensor noise: a direct feedthrough
  EXPECT_LT(u.h2_cost_road, u.passive_h2_cost);  // skyhook damping is better than passive
  const std::string g = temp_path("skyhook_gains.json");
  write_gains_file(u, g);
  const DesignResult r = load_gains_for(g, VehicleConfig{});
  EXPECT_EQ(r.K.Dc, u.K.Dc);
  ControllerCore core(r, 1000.0, DiagnosisConfig{}, ControllerType::I);
  ControllerInput in;
  in.y = {0.1, 0.02, 0.0, 0.0};
  ControllerOutput out;
  ASSERT_TRUE(core.step(in, 0.0, out).ok());
  EXPECT_DOUBLE_EQ(out.u[0], -1500 * 0.1 + 1800 * 0.02);
  EXPECT_DOUBLE_EQ(out.u[1], -1500 * 0.1 - 2250 * 0.02);
}

TEST(UserGains, ADiscreteControllerRunsItsOwnMatricesAtItsRateOnly) {
  const DiscreteStateSpace z = sampled_controller(paper_design().K, 1000.0);
  DesignResult as_discrete = paper_design();
  as_discrete.K_discrete = DiscreteController{1000.0, z.Ad, z.Bd, z.C, z.D};
  const std::string k = temp_path("discrete_K.yaml");
  write_controller_file(as_discrete, k);
  const DesignResult u = user(k);
  ASSERT_TRUE(u.K_discrete.given());
  const DiscreteStateSpace run = sampled_controller(u, 1000.0);
  EXPECT_EQ(run.Ad, z.Ad);
  EXPECT_EQ(run.Bd, z.Bd);
  // Its continuous equivalent (inverse ZOH) is the built-in controller to rounding.
  EXPECT_LT((u.K.Ac - paper_design().K.Ac).cwiseAbs().maxCoeff(), 1e-6 * paper_design().K.Ac.cwiseAbs().maxCoeff());
  const std::string g = temp_path("discrete_gains.yaml");
  write_gains_file(u, g, 1000.0);
  const DesignResult r = load_gains_for(g, VehicleConfig{});
  ASSERT_TRUE(r.K_discrete.given());
  EXPECT_EQ(r.K_discrete.Ad, z.Ad);
  EXPECT_THROW(sampled_controller(r, 500.0), std::invalid_argument);
  // At another loop rate it is refused, naming the file, the field and the value.
  expect_refused([&] { user(k, "", 500.0); }, k, "rate_hz", "1000");
}

TEST(UserGains, BadFilesAreRefusedNamingFileFieldAndValue) {
  const std::string unstable = write("unstable.yaml",  // positive velocity feedback: negative damping
                                     "time: continuous\nAc: []\nBc: []\nCc: []\nDc:\n  - [20000, 0, 0, 0]\n  - [20000, 0, 0, 0]\n");
  expect_refused([&] { user(unstable); }, unstable, "Ac, Bc, Cc, Dc", "max Re(eig) = ");
  const std::string wide = write("wide.yaml", "time: continuous\nAc: [[-1]]\nBc: [[1, 0, 0]]\nCc: [[0], [0]]\n"
                                              "Dc: [[0, 0, 0, 0], [0, 0, 0, 0]]\n");
  expect_refused([&] { user(wide); }, wide, "Bc[0]", "1, 0, 0");
  const std::string nan = write("nan.yaml", "time: continuous\nAc: []\nBc: []\nCc: []\nDc: [[0, 0, 0, 0], [0, 0, .nan, 0]]\n");
  expect_refused([&] { user(nan); }, nan, "Dc[1][2]", ".nan");
  const std::string no_time = write("no_time.yaml", "Ac: []\nBc: []\nCc: []\nDc: [[0, 0, 0, 0], [0, 0, 0, 0]]\n");
  expect_refused([&] { user(no_time); }, no_time, "time", "");
  const std::string rate = write("rate.yaml", "time: discrete\nrate_hz: 500\nAc: []\nBc: []\nCc: []\nDc: [[0, 0, 0, 0], [0, 0, 0, 0]]\n");
  expect_refused([&] { user(rate); }, rate, "rate_hz", "500");
  const std::string k = write("passive.yaml", "time: continuous\nAc: []\nBc: []\nCc: []\nDc: [[0, 0, 0, 0], [0, 0, 0, 0]]\n");
  const std::string short_l = write("short_L.yaml", "L: [[1, 2, 3, 4]]\n");
  expect_refused([&] { user(k, short_l); }, short_l, "L", "1 rows");
  // L = 0 leaves the fault states as integrators: the error system is not stable.
  std::string zeros = "L:\n";
  for (int i = 0; i < kAugmentedStates; ++i) zeros += "  - [0, 0, 0, 0]\n";
  const std::string zero_l = write("zero_L.yaml", zeros);
  expect_refused([&] { user(k, zero_l); }, zero_l, "L", "max Re(eig) = ");
}

}  // namespace
}  // namespace aftc
