// Helpers of the configuration tests: temporary files and directories unique to a test process, and the check
// that a loader's ConfigError names the file, the field and the value.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "aftc/config/config_error.hpp"

namespace aftc::test {

inline std::string write_temp(const std::string& name, const std::string& text) {
  // Tests run in parallel processes (ctest -j): every file name is unique to its test.
  const std::string path = testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

/// A directory unique to this test process (tests run in parallel processes), created if missing.
inline std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / (std::to_string(getpid()) + "_" + name);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Expects `load` (a config loader) to throw a ConfigError whose message names the file, the
/// field and the value.
template <class Load>
void expect_load_error(Load load, const std::string& yaml, const std::string& field, const std::string& value) {
  const std::string path = write_temp(std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" + "bad_config.yaml", yaml);
  try {
    load(path);
    FAIL() << "no error for: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
  }
}

}  // namespace aftc::test
