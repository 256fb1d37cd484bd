#include "aftc/design/gains_file.hpp"
#include "fuzz_common.hpp"
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fuzz_file(data, size, ".yaml", [](const std::string& p) { aftc::read_gains_file(p); });
}
