// The wheelbase preview's design (aftc/design/wheelbase_preview.hpp): it extends the comfort
// Controller I, its estimator follows the front road, its loops are verified, its gains survive a
// gains file and a changed one fails verification.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "aftc/config/config_error.hpp"
#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/model/sampled_gains.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::preview_config;
using aftc::test::preview_design;

TEST(WheelbasePreviewDesign, ExtendsTheComfortControllerWithAStableEstimatorAndLoops) {
  const DesignResult& d = preview_design();
  ASSERT_TRUE(d.preview.given());
  const PreviewGains& p = d.preview;
  EXPECT_DOUBLE_EQ(p.wheelbase_m, d.config.vehicle.a + d.config.vehicle.b);
  EXPECT_LT(spectral_abscissa(p.estimator_A), 0.0);
  // The estimate is the front road about 12 ms late at about unit gain (fitted over 0.5-10 Hz).
  EXPECT_GT(p.estimator_delay_s, 0.002);
  EXPECT_LT(p.estimator_delay_s, 0.03);
  EXPECT_NEAR(p.estimator_gain, 1.0, 0.1);
  // Perfect preview lowers the design's H2 cost, but not below the part the rear road causes.
  EXPECT_GT(d.preview_h2_cost, 0.8 * d.h2_cost);
  EXPECT_LT(d.preview_h2_cost, 0.99 * d.h2_cost);
  ASSERT_EQ(d.preview_loops.size(), 3u);
  for (const PreviewLoopCheck& c : d.preview_loops) {
    EXPECT_LT(c.spectral_radius, 1.0) << c.speed_m_s;
    EXPECT_GT(c.delay_samples, 100) << c.speed_m_s;
  }
  // The comfort design without preview has the same Controller I (the preview only adds to it).
  EXPECT_EQ((d.K.Ac - aftc::test::comfort_design().K.Ac).norm(), 0.0);
}

TEST(WheelbasePreviewDesign, NeedsTheComfortDesign) {
  VehicleConfig c = preview_config();
  c.design.controller.method = ControllerMethod::PaperHinf;
  try {
    validate(c, "vehicle.yaml");
    FAIL() << "a paper design with a preview was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "design.preview.enabled");
  }
  // Controller I must be the ISO plant's observer-based H2 controller (its Cc the LQ gain).
  Controller K = preview_design().K;
  K.Cc *= 1.01;
  const HalfCarModel model = build_halfcar_model(preview_design().config);
  EXPECT_THROW(design_wheelbase_preview(model, preview_design().config, K), DesignError);
}

TEST(WheelbasePreviewDesign, AnUnstableLoopIsRefused) {
  LoopGains g = preview_design();
  g.preview.kernel_out *= 200.0;  // a preview far stronger than designed
  EXPECT_THROW(verify_preview_loop(g, 1000.0, {20.0}), DesignError);
  EXPECT_THROW(verify_preview_loop(g, 1000.0, {0.0}), std::invalid_argument);
}

TEST(WheelbasePreviewDesign, SurvivesAGainsFileAndAChangedOneFailsVerification) {
  const std::string path = ::testing::TempDir() + "/aftc_preview_gains.yaml";
  write_gains_file(preview_design(), path);
  const DesignResult r = load_gains_for(path, preview_config());
  ASSERT_TRUE(r.preview.given());
  EXPECT_EQ((r.preview.kernel_in - preview_design().preview.kernel_in).norm(), 0.0);
  EXPECT_EQ(r.preview.estimator_delay_s, preview_design().preview.estimator_delay_s);
  EXPECT_DOUBLE_EQ(r.preview_h2_cost, preview_design().preview_h2_cost);
  // A changed horizon no longer matches its design.
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string key = "  horizon_s: 0.59999999999999998";
  ASSERT_NE(s.find(key), std::string::npos);
  s.replace(s.find(key), key.size(), "  horizon_s: 0.5");
  std::ofstream(path) << s;
  try {
    load_gains_for(path, preview_config());
    FAIL() << "a changed preview passed verification";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wheelbase preview"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}
