// Controller II's isolation pipeline (controller_core.hpp): one implementation for the sampled
// core and the continuous reference loop.
#include "aftc/runtime/controller_core.hpp"

namespace aftc {

bool takes_over(const IsolationConfig& isolation, const LoopGains& design) noexcept {
  if (!isolation.enabled) return false;
  switch (isolation.stuck_response) {
    case StuckResponse::Takeover: return true;
    case StuckResponse::ControllerI: return false;
    case StuckResponse::Auto: break;
  }
  return design.single_actuator_comfort && design.has_single_actuator(0) && design.has_single_actuator(1) &&
         design.config.design.controller.method != ControllerMethod::PaperHinf &&
         design.config.design.controller.method != ControllerMethod::User;
}

IsolationPipeline::IsolationPipeline(const LoopGains& design, const IsolationConfig& config, double rate_hz)
    : M_(design.M), isolator_(config, rate_hz), reconfiguration_(config, rate_hz),
      command_response_{ObserverCore(design, rate_hz), ObserverCore(design, rate_hz)},
      nominal_response_(design, rate_hz) {}

void IsolationPipeline::reset() noexcept {
  isolator_.reset();
  reconfiguration_.reset();
  for (ObserverCore& response : command_response_) response.reset();
  nominal_response_.reset();
  sample_ = FaultIsolator::Sample{};
  command_seen_ = {0, 0};
  uN_prev_ = {0, 0};
}

void IsolationPipeline::advance(const std::array<double, kInputs>& u_prev,
                                const std::array<double, kInputs>& uN_prev) noexcept {
  ObserverOutput response;  // inputs finite: checked by the caller (the command it computed)
  for (int j = 0; j < kInputs; ++j) {
    std::array<double, kInputs> alone{0, 0};
    alone[j] = u_prev[j];
    (void)command_response_[j].step({0, 0, 0, 0}, alone, response);
  }
  // The instrument: Controller I's part, with the probe a held actuator was given.
  const std::array<double, kInputs> instrument{uN_prev[0] + reconfiguration_.probe(0), uN_prev[1] + reconfiguration_.probe(1)};
  (void)nominal_response_.step({0, 0, 0, 0}, instrument, response);
  uN_prev_ = uN_prev;
}

void IsolationPipeline::isolate(const std::array<double, kFaults>& f_hat, bool estimate_valid, double t_s,
                                bool reconfigures, const std::array<double, kInputs>& uC_now) noexcept {
  if (estimate_valid) {
    // Seen[j](i) = T_ij u_j: actuator j's command as actuator i's fault estimate sees it.
    auto seen = [this](const std::array<ObserverCore, kInputs>& responses, int j) -> Eigen::Vector2d {
      const std::array<double, kFaults> f = responses[j].f_hat();
      return -(M_ * Eigen::Vector2d(f[0], f[1]));
    };
    const Eigen::Vector2d g = M_ * Eigen::Vector2d(f_hat[0], f_hat[1]);
    const Eigen::Vector2d u_seen[2] = {seen(command_response_, 0), seen(command_response_, 1)};
    const std::array<double, kFaults> fn = nominal_response_.f_hat();
    const Eigen::Vector2d x_seen = -(M_ * Eigen::Vector2d(fn[0], fn[1]));
    for (int i = 0; i < kInputs; ++i) {
      const int j = 1 - i;
      sample_.x[i] = x_seen(i);
      sample_.c[i] = u_seen[i](i);
      sample_.c_cross[i] = u_seen[j](i);
      sample_.g[i] = g(i);
      command_seen_[i] = u_seen[i](i) + u_seen[j](i);
    }
    isolator_.step(sample_, t_s);
  }
  // The reconfigured law only for Controller II with reconfiguration on.
  if (reconfigures) reconfiguration_.update(isolator_.state(0), isolator_.state(1), uN_prev_, uC_now);
}

std::array<double, kInputs> IsolationPipeline::stuck_forces() const noexcept {
  return {isolated_stuck_force(isolator_.state(0)), isolated_stuck_force(isolator_.state(1))};
}

}  // namespace aftc
