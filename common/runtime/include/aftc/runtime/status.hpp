// The one result type of aftc's real-time path (core steps, input rules): no exceptions, no
// allocation. A Status is ok or says what failed with a static reason string; a failure of the
// integrator also carries the solver's own flag (CVODE's negative return code). [[nodiscard]]:
// a step's result must be read. Load and design time use exceptions instead
// (aftc/config/config_error.hpp).
#pragma once

#include <cstdint>

namespace aftc {

enum class StatusCode : std::uint8_t {
  kOk = 0,
  kInvalidInput,       ///< an input is not finite or out of its documented range
  kInvalidInterval,    ///< a step over an empty or reversed interval, or the wrong mode
  kIntegrationFailed,  ///< the integrator gave up (solver_flag holds its code)
};

struct [[nodiscard]] Status {
  StatusCode code = StatusCode::kOk;
  const char* reason = "";  ///< static string; "" when ok
  int solver_flag = 0;      ///< kIntegrationFailed: the solver's (negative) return code

  constexpr bool ok() const noexcept { return code == StatusCode::kOk; }
  explicit constexpr operator bool() const noexcept { return ok(); }

  static constexpr Status Ok() noexcept { return Status{}; }
  static constexpr Status InvalidInput(const char* why) noexcept { return Status{StatusCode::kInvalidInput, why, 0}; }
  static constexpr Status InvalidInterval(const char* why) noexcept {
    return Status{StatusCode::kInvalidInterval, why, 0};
  }
  static constexpr Status IntegrationFailed(int flag, const char* why) noexcept {
    return Status{StatusCode::kIntegrationFailed, why, flag};
  }
};

/// The integer a run report records for a case's end: 0 ok, the solver's flag for a failed
/// integration, -100 for an invalid step, -200 for an invalid input.
constexpr int report_code(const Status& s) noexcept {
  switch (s.code) {
    case StatusCode::kOk: return 0;
    case StatusCode::kIntegrationFailed: return s.solver_flag;
    case StatusCode::kInvalidInterval: return -100;
    case StatusCode::kInvalidInput: return -200;
  }
  return -1;
}

}  // namespace aftc
