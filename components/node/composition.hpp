// Which nodes one aftc-node process runs (--components LIST), and the names that follow from the
// list: the process's log and participant name and its DDS Security identity. Pure, no DDS.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace aftc::node {

/// The nodes of one process, each at most once, in the order they are created: observer and
/// controller before the plant, so that the plant's first sample finds their readers.
struct Composition {
  bool plant = false, observer = false, controller = false;
  /// "plant", "observer+controller", "plant+observer+controller" (creation order).
  std::string name() const;
  /// The security identity a process of these nodes uses unless --security-identity says
  /// otherwise: the component's own for one node, "ecu" for observer and controller, "single"
  /// for all three (deploy/security/make_security.sh makes all five). Empty for the other pairs.
  std::string default_identity() const;
};

/// Parses the list given to --vehicles: ids and ranges, comma-separated ("1-8", "1,3,5-6"), each
/// id once, at most 256 vehicles (the loop readers keep 256 instances); throws ConfigError naming
/// --vehicles and the value otherwise. Ascending.
std::vector<unsigned> parse_vehicles(const std::string& list);

/// How many runner threads a process of `vehicles` vehicles uses: `requested` (--runner-threads)
/// if given (> 0), else one per vehicle up to `cores`, or up to `cores` - 1 when the runners run
/// at SCHED_FIFO (`fifo`): a core is left to Fast DDS's threads and the rest of the system, which
/// FIFO threads busy on every core would starve (an overloaded real-time fleet then lost whole
/// recordings). Never more threads than vehicles, at least one. A vehicle's nodes always share
/// one thread (their hand-over needs it); vehicle i of the list runs on thread i % threads.
/// Throws ConfigError naming --runner-threads for more than 64.
unsigned runner_threads(unsigned requested, std::size_t vehicles, unsigned cores, bool fifo);

/// Parses the list given to --components (names plant, observer, controller); throws ConfigError
/// naming --components and the value for an unknown or repeated name or an empty list.
Composition parse_composition(const std::vector<std::string>& names);

}  // namespace aftc::node
