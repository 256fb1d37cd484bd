#include "aftc/model/iso2631.hpp"

namespace aftc {

std::complex<double> iso2631_wk_response(double frequency_hz) {
  const std::complex<double> s(0.0, 2 * iso2631_detail::kPi * frequency_hz);
  std::complex<double> h(1.0, 0.0);
  for (const Iso2631Section& q : iso2631_wk_sections()) {
    h *= (q.b2 * s * s + q.b1 * s + q.b0) / (q.a2 * s * s + q.a1 * s + q.a0);
  }
  return h;
}

std::array<Iso2631Section, 4> iso2631_wk_sections() {
  return iso2631_wk_sections_warped([](double w) { return w; });
}

}  // namespace aftc
