#include "live.hpp"

#include <limits>

#include "../commands.hpp"
#include "aftc/dds/convert.hpp"
#include "aftc/runtime/controller_core.hpp"

namespace aftc::supervisor::dashboard {

namespace {

std::size_t keep_for(const Window& w) { return static_cast<std::size_t>(w.seconds / w.bucket_s) + 10; }

Sample to_sample(const aftc_msgs::PlantTruth& t, double fault_unit_n) {
  Sample s{};
  s[kFaultF] = t.fault_n()[0];
  s[kFaultR] = t.fault_n()[1];
  s[kFhatF] = t.f_hat_used()[0] * fault_unit_n;
  s[kFhatR] = t.f_hat_used()[1] * fault_unit_n;
  s[kDeflF] = t.defl()[0];
  s[kDeflR] = t.defl()[1];
  s[kZsDdot] = t.zs_ddot();
  s[kPhiDdot] = t.phi_ddot();
  s[kUF] = t.u_cmd()[0];
  s[kUR] = t.u_cmd()[1];
  s[kUNF] = t.uN()[0];
  s[kUNR] = t.uN()[1];
  s[kUCF] = t.uC()[0];
  s[kUCR] = t.uC()[1];
  // The loop's round trip: sample k published -> command k at the plant (both the plant's
  // clock, so it holds across hosts). None while in the safe state or when the command missed its
  // budget (its arrival comes with the next sample: see on_truth).
  s[kRoundTripUs] = t.command_missing() || t.command_received_ns() <= 0 || t.sample_stamp_ns() <= 0
                        ? std::numeric_limits<double>::quiet_NaN()
                        : (t.command_received_ns() - t.sample_stamp_ns()) * 1e-3;
  return s;
}

}  // namespace

LiveSystem::LiveSystem(dds::Participant& p, unsigned vehicle_id, double fault_unit_n, double ack_timeout_s)
    : vehicle_id_(vehicle_id),
      fault_unit_n_(fault_unit_n),
      ack_timeout_s_(ack_timeout_s),
      link_(p, vehicle_id),
      fine_(kWindows[0].bucket_s, keep_for(kWindows[0])),
      coarse_(kWindows[1].bucket_s, keep_for(kWindows[1])) {
  truth_reader_ = std::make_unique<dds::Reader<aftc_msgs::PlantTruthBatch, aftc_msgs::PlantTruthBatchPubSubType>>(
      p, dds::topic::kTruthBatch, "dashboard_truth_batch_reader", [this](const aftc_msgs::PlantTruthBatch& b) {
        for (const auto& t : b.truths()) on_truth(t);
      },
      0, vehicle_id);
}

LiveSystem::~LiveSystem() { truth_reader_.reset(); }

void LiveSystem::on_truth(const aftc_msgs::PlantTruth& t) {
  if (t.vehicle_id() != vehicle_id_) return;
  Sample s = to_sample(t, fault_unit_n_);
  const bool late = t.command_late() || t.command_missing();
  std::lock_guard<std::mutex> lock(mutex_);
  ++received_;
  if (t.run_id() != run_id_) {
    run_id_ = t.run_id();
    fine_.reset();
    coarse_.reset();
    previous_sample_stamp_ns_ = 0;
  }
  // The previous command arrived after its budget: its round trip (the longer of the two shows).
  if (t.late_command_received_ns() > 0 && previous_sample_stamp_ns_ > 0 && previous_seq_ + 1 == t.seq()) {
    const double late_us = (t.late_command_received_ns() - previous_sample_stamp_ns_) * 1e-3;
    if (!(s[kRoundTripUs] >= late_us)) s[kRoundTripUs] = late_us;  // also when this one has none (NaN)
  }
  previous_seq_ = t.seq();
  previous_sample_stamp_ns_ = t.sample_stamp_ns();
  fine_.add(t.t_s(), s, late);
  coarse_.add(t.t_s(), s, late);
}

nlohmann::json LiveSystem::buckets(std::size_t w, unsigned& generation, long long& after) const {
  std::vector<Bucket> b;
  bool reset = false;
  unsigned run_id = 0;
  {
    // Only the copy under the lock: the truth listener waits for nothing longer.
    std::lock_guard<std::mutex> lock(mutex_);
    const Decimator& d = w == 0 ? fine_ : coarse_;
    reset = generation != d.generation();
    if (reset) {
      generation = d.generation();
      after = std::numeric_limits<long long>::min();
    }
    b = d.since(after, keep_for(kWindows[w]));
    run_id = run_id_;
  }
  if (!b.empty()) after = b.back().index;
  return {{"reset", reset}, {"run_id", run_id}, {"window_s", kWindows[w].seconds},
          {"bucket_s", kWindows[w].bucket_s}, {"rows", to_rows(b)}};
}

unsigned long long LiveSystem::truth_received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

nlohmann::json LiveSystem::health(double alive_s) const {
  nlohmann::json j = status_json(link_, alive_s);
  j["truth_received"] = truth_received();
  return j;
}

Reply LiveSystem::inject(const std::string& body, bool clear) {
  RequestError error;
  const std::optional<FaultRequest> r = parse_fault_body(body, clear, error);
  if (!r) return {400, {{"error", error.reason}}};
  std::string reason;
  std::optional<FaultEvent> e = make_fault_event(*r, fault_unit_n_, reason);
  if (!e) return {400, {{"error", "invalid fault: " + reason}}};
  if (e->id.empty()) e->id = make_id(clear ? "clear" : "fault");
  return send_fault(*e);
}

Reply LiveSystem::send_fault(FaultEvent e) {
  std::lock_guard<std::mutex> lock(command_mutex_);
  if (!link_.alive("plant")) return {503, {{"error", "the plant is not alive: no fault command sent"}}};
  aftc_msgs::FaultCommand c = dds::to_fault_command(e, vehicle_id_, 0);
  link_.send(c);
  const bool acked = link_.wait_health("plant", [&](const aftc_msgs::ComponentHealth& h) {
    return std::string(h.last_fault_command_id()) == e.id;
  }, ack_timeout_s_);
  if (!acked) return {504, {{"error", "the plant did not acknowledge fault command '" + e.id + "' within " +
                                          std::to_string(ack_timeout_s_) + " s"}}};
  const auto h = link_.health().at("plant").msg;
  if (!h.last_fault_command_accepted()) {
    return {409, {{"accepted", false}, {"id", e.id},
                  {"error", "fault command '" + e.id + "' REJECTED by the plant: " + std::string(h.last_fault_command_reason())}}};
  }
  return {200, {{"accepted", true}, {"id", e.id},
                {"message", "fault command '" + e.id + "' accepted by the plant: " + describe(e)}}};
}

Reply LiveSystem::mode(const std::string& body) {
  RequestError error;
  const std::optional<ModeRequest> m = parse_mode_body(body, error);
  if (!m) return {400, {{"error", error.reason}}};
  std::lock_guard<std::mutex> lock(command_mutex_);
  if (!link_.alive("controller")) return {503, {{"error", "the controller is not alive: no mode command sent"}}};
  const PreviewRequest preview{m->speed_kmh / 3.6, m->preview == "on" ? 1 : m->preview == "off" ? 2 : 0};
  const ModeOutcome taken =
      send_mode(link_, vehicle_id_, m->controller, m->compensation, make_id("mode"), ack_timeout_s_, preview);
  if (!taken.taken) return {504, {{"error", "the controller did not take the mode within " + std::to_string(ack_timeout_s_) + " s"}}};
  std::string message = std::string("controller now: ") + to_string(taken.controller) + ", compensation " +
                        to_string(taken.compensation);
  if (m->speed_kmh > 0) message += ", the preview believes " + std::to_string(m->speed_kmh).substr(0, 5) + " km/h";
  if (!m->preview.empty()) message += ", preview " + m->preview;
  return {200, {{"accepted", true}, {"message", message}}};
}

}  // namespace aftc::supervisor::dashboard
