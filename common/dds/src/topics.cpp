#include "aftc/dds/topics.hpp"

#include <type_traits>
#include <utility>

namespace aftc::dds {

namespace {
// The text limits (topics.hpp) come from the IDL constants; these keep the constants equal to
// the bounds of the generated fields.
template <class Field>
constexpr std::size_t bound_of() {
  return std::decay_t<Field>::max_size;
}
using Health = aftc_msgs::ComponentHealth;
static_assert(bound_of<decltype(std::declval<Health&>().detail())>() == aftc_msgs::DETAIL_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().last_fault_command_reason())>() == aftc_msgs::FAULT_REASON_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().refusal_reason())>() == aftc_msgs::REFUSAL_REASON_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().security_subject())>() == aftc_msgs::SECURITY_SUBJECT_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().last_fault_command_id())>() == aftc_msgs::ID_MAX_LEN);
static_assert(bound_of<decltype(std::declval<aftc_msgs::FaultCommand&>().id())>() == aftc_msgs::ID_MAX_LEN);
}  // namespace

const char* to_string(HealthState s) {
  switch (s) {
    case HealthState::Starting: return "starting";
    case HealthState::Ready: return "ready";
    case HealthState::Running: return "running";
    case HealthState::Degraded: return "degraded";
    case HealthState::Stopping: return "stopping";
    case HealthState::Failed: return "failed";
  }
  return "?";
}

Refusal run_control_refusal(const aftc_msgs::RunControl& c, double loop_rate_hz) {
  return run_control_refusal(c.action(), c.timing(), c.duration_s(), c.rate_hz(), loop_rate_hz);
}

}  // namespace aftc::dds
