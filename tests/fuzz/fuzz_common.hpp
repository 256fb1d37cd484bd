// Writes the fuzzer's bytes to a per-process file and hands its path to a loader: the parsers
// must either accept the input or throw ConfigError — never crash, hang or throw anything else.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "aftc/config/config_error.hpp"

template <class Load>
int fuzz_file(const uint8_t* data, size_t size, const char* ext, Load load) {
  static const std::string path = "/tmp/aftc_fuzz_" + std::to_string(getpid()) + ext;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    load(path);
  } catch (const aftc::ConfigError&) {
  }
  return 0;
}
