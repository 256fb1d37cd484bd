// A seam for tests of a node's constructor, empty (and never called) in aftc. A reader's listener
// can run before the constructor has finished: a live plant streams at once, and a reader of a
// participant that knows the writer already matches while it is being created. The node must drop
// what arrives until it is complete. A test forces that race every run: `incomplete` holds the
// constructor once the sensor reader exists and the rest of the node does not, until
// `sample_while_incomplete` (called by the sensor listener for each sample it gets then) has
// seen the live stream arrive.
#pragma once

#include <atomic>
#include <functional>

namespace aftc::app {

struct ConstructionSeam {
  std::function<void()> incomplete;               ///< in the constructor, right after the sensor reader
  /// in the sensor listener, for each sample (its seq) dropped because the node is not complete
  std::function<void(unsigned long long seq)> sample_while_incomplete;
};

/// In the sensor listener: true once the node is complete (`constructed` set at the end of its
/// constructor); false before, after telling the seam.
inline bool node_complete(const std::atomic<bool>& constructed, const ConstructionSeam& seam, unsigned long long seq) {
  if (constructed.load(std::memory_order_acquire)) return true;
  if (seam.sample_while_incomplete) seam.sample_while_incomplete(seq);
  return false;
}

}  // namespace aftc::app
