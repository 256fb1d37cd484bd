// The handling of received samples: arbitrary doubles (NaN, Inf, huge) through the input rules
// and, when accepted, the controller and observer cores (which must never misbehave).
#include <cstring>

#include "aftc/runtime/controller_core.hpp"
#include "aftc/design/design.hpp"
#include "aftc/runtime/input_checks.hpp"
#include "aftc/runtime/observer_core.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const aftc::DesignResult design = aftc::design(aftc::VehicleConfig{});
  static aftc::ObserverCore observer(design, 1000.0);
  static aftc::ControllerCore controller(design, 1000.0, aftc::DiagnosisConfig{});
  constexpr size_t kRecord = 6 * sizeof(double);
  for (size_t off = 0; off + kRecord <= size; off += kRecord) {
    double v[6];
    std::memcpy(v, data + off, kRecord);
    const std::array<double, 4> y{v[0], v[1], v[2], v[3]};
    std::array<double, 2> u{v[4], v[5]};
    aftc::InputLimits limits;
    if (aftc::check_measurement(y, limits)) {
      aftc::ControllerInput in;
      in.y = y;
      in.f_hat = observer.f_hat();
      aftc::ControllerOutput out;
      // An accepted measurement is finite: the cores must take it.
      if (!controller.step(in, 0.0, out)) __builtin_trap();
      aftc::ObserverOutput o;
      if (std::isfinite(u[0]) && std::isfinite(u[1])) {
        (void)aftc::clamp_command(u, limits);
        if (!observer.step(y, u, o)) __builtin_trap();
      }
    }
  }
  return 0;
}
