#include "data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

// Both set by components/common/CMakeLists.txt; the fallbacks keep a stray build compiling.
#ifndef AFTC_SOURCE_DATA_DIR
#define AFTC_SOURCE_DATA_DIR "deploy"
#endif
#ifndef AFTC_INSTALL_DATA_REL
#define AFTC_INSTALL_DATA_REL "../share/aftc"
#endif

namespace aftc::app {

namespace fs = std::filesystem;

namespace {
bool is_dir(const std::string& p) {
  std::error_code ec;  // non-throwing: an unreadable or odd path is just "not there"
  return fs::is_directory(p, ec);
}
bool is_file(const std::string& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}
}  // namespace

std::vector<DataDirCandidate> data_dir_candidates() {
  if (const char* env = std::getenv("AFTC_DATA_DIR"); env != nullptr && *env != '\0') return {{env, "AFTC_DATA_DIR"}};
  std::vector<DataDirCandidate> c;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // symlinks to the executable resolved
  if (!ec && !exe.empty()) c.push_back({(exe.parent_path() / AFTC_INSTALL_DATA_REL).lexically_normal().string(), "installation"});
  c.push_back({AFTC_SOURCE_DATA_DIR, "source tree"});
  return c;
}

DataDirCandidate data_dir() {
  for (const auto& c : data_dir_candidates()) {
    if (is_dir(c.path)) return c;
  }
  return {};
}

std::string data_file(const std::string& relative, const std::string& what, const std::string& option) {
  std::string tried;
  for (const auto& c : data_dir_candidates()) {
    const std::string file = (fs::path(c.path) / relative).string();
    const bool dir = is_dir(c.path);
    if (dir && is_file(file)) return file;
    tried += (tried.empty() ? "" : ", ") + file + " (" + c.origin + (dir ? ": no such file" : ": no such directory") + ")";
    if (dir) break;  // the data directory found decides: a broken one is not mixed with another
  }
  throw DataFileError(what + " not found: looked for " + tried + "; give " + option +
                      " FILE, or set AFTC_DATA_DIR to a directory laid out like deploy/ (with " + relative + ")");
}

std::string data_dir_description() {
  const DataDirCandidate d = data_dir();
  if (!d.path.empty()) return "Data directory (default files): " + d.path + " (" + d.origin + ")";
  std::string tried;
  for (const auto& c : data_dir_candidates()) tried += (tried.empty() ? "" : ", ") + c.path + " (" + c.origin + ")";
  return "Data directory (default files): none found, looked for " + tried;
}

}  // namespace aftc::app
