// The configuration error (aftc/config/config_error.hpp): one message naming file, field and value.
#include <gtest/gtest.h>

#include <stdexcept>

#include "aftc/config/config_error.hpp"

using namespace aftc;

TEST(ConfigError, MessageNamesFileFieldAndValue) {
  const ConfigError e("deploy/config/vehicle.yaml", "vehicle.ms", "-600", "must be > 0");
  EXPECT_STREQ(e.what(), "deploy/config/vehicle.yaml: field 'vehicle.ms' = -600: must be > 0");
  EXPECT_EQ(e.file(), "deploy/config/vehicle.yaml");
  EXPECT_EQ(e.field(), "vehicle.ms");
  EXPECT_EQ(e.value(), "-600");
  // Without a value (an unknown or missing field) the message has no "= ...".
  const ConfigError none("s.yaml", "speed", "", "unknown field");
  EXPECT_STREQ(none.what(), "s.yaml: field 'speed': unknown field");
  EXPECT_EQ(none.value(), "");
  // Both are runtime errors (caught as such by the executables).
  const std::runtime_error& base = e;
  EXPECT_STREQ(base.what(), e.what());
  const DesignError d("SB10FD failed");
  EXPECT_STREQ(static_cast<const std::runtime_error&>(d).what(), "SB10FD failed");
}
