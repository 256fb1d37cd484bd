// The dashboard's DDS side: what the page shows of a live system and the controls it sends.
//
// Topics in : truth_batch (PlantTruthBatch: every step's truth, 1 kHz, about 10 a message)
//             through a best-effort reader of its own profile (dashboard_truth_batch_reader: the
//             plant's writer never waits or resends for it), decimated at once into plot buckets;
//             health (as every supervisor reads it)
// Topics out: fault_command, mode_command (the supervisor's writers)
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "../supervisor.hpp"
#include "decimator.hpp"
#include "requests.hpp"

namespace aftc::supervisor::dashboard {

/// A reply to the page: HTTP status and JSON body.
struct Reply {
  int status = 200;
  nlohmann::json body;
};

/// The plot windows the page offers [s] and their bucket widths.
struct Window {
  double seconds;
  double bucket_s;
};
inline constexpr Window kWindows[] = {{10.0, 0.01}, {60.0, 0.05}};

class LiveSystem {
 public:
  LiveSystem(dds::Participant& p, unsigned vehicle_id, double fault_unit_n, double ack_timeout_s);
  ~LiveSystem();

  /// Buckets of window `w` (index into kWindows) after `after` of generation `generation`; a
  /// client of another generation gets the whole window again ("reset": true).
  nlohmann::json buckets(std::size_t w, unsigned& generation, long long& after) const;
  /// The health table (status --json) with components dead after `alive_s`.
  nlohmann::json health(double alive_s) const;
  unsigned long long truth_received() const;

  Reply inject(const std::string& body, bool clear);
  Reply mode(const std::string& body);

 private:
  void on_truth(const aftc_msgs::PlantTruth& t);
  Reply send_fault(FaultEvent e);

  unsigned vehicle_id_;
  double fault_unit_n_, ack_timeout_s_;
  SupervisorLink link_;
  mutable std::mutex mutex_;  // decimators and run id
  Decimator fine_, coarse_;
  unsigned run_id_ = 0;
  unsigned long long received_ = 0;
  // The previous truth sample (its seq and sample stamp [ns]), for the round trip of a command
  // that reached the plant after its budget (the next sample carries its arrival).
  unsigned long long previous_seq_ = 0;
  long long previous_sample_stamp_ns_ = 0;
  std::mutex command_mutex_;  // one control request at a time: each waits for its own acknowledgement
  std::unique_ptr<dds::Reader<aftc_msgs::PlantTruthBatch, aftc_msgs::PlantTruthBatchPubSubType>> truth_reader_;
};

}  // namespace aftc::supervisor::dashboard
