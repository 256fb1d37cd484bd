// The whole design (design.hpp): re-verification of stored gains and the sampled loops.
#include <gtest/gtest.h>

#include <stdexcept>

#include "aftc/config/config_error.hpp"
#include "aftc/design/design.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;

TEST(Verification, TamperedGainsAreRejected) {
  DesignResult d = paper_design();
  d.L *= 0.0;  // observer without correction: marginal fault modes
  EXPECT_THROW(verify_design(d), DesignError);
  DesignResult k = paper_design();
  k.K.Cc *= -5.0;
  EXPECT_THROW(verify_design(k), DesignError);
}

TEST(Verification, SampledLoopsStableAt1kHz) {
  const SampledFigures f = sampled_figures(paper_design(), 1000.0);
  EXPECT_LT(f.controller_loop_spectral_radius, 1.0);
  EXPECT_LT(f.observer_spectral_radius, 1.0);
  EXPECT_THROW(sampled_figures(paper_design(), 0.0), std::invalid_argument);
}
