// The --components list of aftc-node (components/node/composition.hpp).
#include <gtest/gtest.h>

#include "aftc/config/config_error.hpp"
#include "node/composition.hpp"

namespace aftc::node {
namespace {

TEST(Composition, NamesFollowTheCreationOrderWhateverTheListOrder) {
  const Composition c = parse_composition({"controller", "plant", "observer"});
  EXPECT_TRUE(c.plant && c.observer && c.controller);
  EXPECT_EQ(c.name(), "plant+observer+controller");
  EXPECT_EQ(c.default_identity(), "single");
  const Composition ecu = parse_composition({"controller", "observer"});
  EXPECT_FALSE(ecu.plant);
  EXPECT_EQ(ecu.name(), "observer+controller");
  EXPECT_EQ(ecu.default_identity(), "ecu");
  EXPECT_EQ(parse_composition({"plant"}).default_identity(), "plant");
  // Pairs with the plant have no identity of their own: the process must be given one.
  EXPECT_EQ(parse_composition({"plant", "controller"}).default_identity(), "");
}

TEST(Composition, RefusesUnknownRepeatedAndEmptyListsNamingTheValue) {
  try {
    parse_composition({"observer", "gearbox"});
    FAIL() << "an unknown name was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "--components");
    EXPECT_EQ(e.value(), "observer,gearbox");
    EXPECT_NE(std::string(e.what()).find("'gearbox' is not one of"), std::string::npos);
  }
  EXPECT_THROW(parse_composition({"plant", "plant"}), ConfigError);
  EXPECT_THROW(parse_composition({}), ConfigError);
}

TEST(Composition, VehiclesAreIdsAndRangesEachOnce) {
  EXPECT_EQ(parse_vehicles("3"), (std::vector<unsigned>{3}));
  EXPECT_EQ(parse_vehicles("1-4"), (std::vector<unsigned>{1, 2, 3, 4}));
  EXPECT_EQ(parse_vehicles("7,1-2,5"), (std::vector<unsigned>{1, 2, 5, 7}));
  EXPECT_EQ(parse_vehicles("1-256").size(), 256u);
  for (const char* bad : {"", "x", "1-", "4-2", "1,1", "1-3,2", "1-257", "1-2-3", "2 3"}) {
    try {
      parse_vehicles(bad);
      FAIL() << "'" << bad << "' was accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "--vehicles") << bad;
      EXPECT_EQ(e.value(), bad);
    }
  }
}

TEST(Composition, RunnerThreadsAreOnePerVehicleUpToTheCoresUnlessGiven) {
  EXPECT_EQ(runner_threads(0, 1, 2, false), 1u);    // one vehicle: one thread, whatever the cores
  EXPECT_EQ(runner_threads(0, 8, 2, false), 2u);    // a fleet: the cores
  EXPECT_EQ(runner_threads(0, 3, 16, false), 3u);   // never more threads than vehicles
  EXPECT_EQ(runner_threads(0, 4, 0, false), 1u);    // cores unknown: one
  EXPECT_EQ(runner_threads(0, 8, 2, true), 1u);     // SCHED_FIFO: a core left to the rest
  EXPECT_EQ(runner_threads(0, 8, 4, true), 3u);
  EXPECT_EQ(runner_threads(0, 8, 1, true), 1u);
  EXPECT_EQ(runner_threads(1, 8, 2, false), 1u);    // given: as given
  EXPECT_EQ(runner_threads(4, 8, 2, false), 4u);
  EXPECT_EQ(runner_threads(2, 8, 2, true), 2u);
  EXPECT_EQ(runner_threads(6, 2, 2, false), 2u);
  try {
    runner_threads(65, 100, 2, false);
    FAIL() << "65 runner threads were accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "--runner-threads");
    EXPECT_EQ(e.value(), "65");
  }
}

}  // namespace
}  // namespace aftc::node
