// The data directory of the aftc executables: where their default files are found (today the
// QoS profiles, qos/aftc_qos.xml). It is laid out like deploy/ of the sources: qos/, config/,
// scenarios/, systemd/, security/. The one place that decides where it is:
//
//   1. $AFTC_DATA_DIR, when set and not empty: that directory only (a wrong value is an error,
//      never a silent fallback);
//   2. an installation: <directory of the executable>/../share/aftc (the executable from
//      /proc/self/exe; the relative path is the one from CMAKE_INSTALL_BINDIR to
//      CMAKE_INSTALL_DATADIR/aftc of GNUInstallDirs), when that directory exists;
//   3. the build tree: deploy/ of the source tree the executable was built from, when it exists.
//
// Only defaults come from here: a file named on the command line (--qos, --config, --scenario,
// ...) is used as given.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace aftc::app {

/// A default file that is not in the data directory (or no data directory at all). The message
/// names every path tried; run_guarded maps it to exit code 2 (kExitUsage).
class DataFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DataDirCandidate {
  std::string path;    ///< the directory
  std::string origin;  ///< "AFTC_DATA_DIR", "installation" or "source tree"
};

/// The directories looked at, in order: only $AFTC_DATA_DIR when it is set, else the
/// installation's share/aftc next to the executable, then the source tree's deploy/.
std::vector<DataDirCandidate> data_dir_candidates();

/// The data directory used: the first candidate that is a directory (path empty: none is).
DataDirCandidate data_dir();

/// The path of `relative` (e.g. "qos/aftc_qos.xml") in the data directory; throws DataFileError
/// naming the path(s) tried when there is no data directory or the file is not in it. `what`
/// names the file in the message (e.g. "default QoS profiles"), `option` the command-line
/// option that names another file instead (e.g. "--qos").
std::string data_file(const std::string& relative, const std::string& what, const std::string& option);

/// One line for --help: the data directory used and how it was found, or where none was found.
std::string data_dir_description();

}  // namespace aftc::app
