#include "gains_preview.hpp"

#include "matrix_yaml.hpp"

namespace aftc {

nlohmann::ordered_json preview_config_json(const PreviewDesignConfig& p) {
  return {{"enabled", p.enabled}, {"road_corner_hz", p.road_corner_hz}, {"horizon_s", p.horizon_s}};
}

nlohmann::ordered_json preview_json(const DesignResult& d) {
  const PreviewGains& p = d.preview;
  if (!p.given()) return nullptr;
  nlohmann::ordered_json loops = nlohmann::ordered_json::array();
  for (const PreviewLoopCheck& c : d.preview_loops) {
    loops.push_back({{"speed_m_s", c.speed_m_s}, {"delay_samples", c.delay_samples}, {"spectral_radius", c.spectral_radius}});
  }
  return {{"wheelbase_m", p.wheelbase_m},
          {"horizon_s", p.horizon_s},
          {"estimator_delay_s", p.estimator_delay_s},
          {"estimator_gain", p.estimator_gain},
          {"estimator", {{"A", matrix_json(p.estimator_A)}, {"B", matrix_json(p.estimator_B)},
                         {"C", matrix_json(p.estimator_C)}, {"road_output", matrix_json(p.road_output)}}},
          {"kernel", {{"A", matrix_json(p.kernel_A)}, {"in", matrix_json(p.kernel_in)}, {"out", matrix_json(p.kernel_out)},
                      {"known_input", matrix_json(p.known_input)}}},
          {"verified", {{"perfect_preview_h2_cost", d.preview_h2_cost}, {"rate_hz", kPreviewCheckRateHz}, {"loops", loops}}}};
}

void read_preview(const YamlMap& root, DesignResult& d) {
  const bool enabled = d.config.design.preview.enabled;
  if (!root.has("preview")) {
    if (enabled) root.fail("preview", "", "missing: design.preview.enabled is true");
    return;
  }
  const YamlMap s = root.map("preview");
  if (!enabled) root.fail("preview", "", "present while design.preview.enabled is false");
  PreviewGains& p = d.preview;
  s.read("wheelbase_m", p.wheelbase_m, [](double v) { return v > 0; }, "must be > 0");
  s.read("horizon_s", p.horizon_s, [](double v) { return v > 0 && v <= 5; }, "must be in (0, 5] s");
  s.read("estimator_delay_s", p.estimator_delay_s, [](double v) { return v >= 0 && v < 0.1; }, "must be in [0, 0.1) s");
  s.read("estimator_gain", p.estimator_gain, [](double v) { return v > 0.5 && v < 2; }, "must be in (0.5, 2)");
  const Eigen::Index n = d.K.Ac.rows(), ne = kStates + 2 + (d.config.actuator.ideal() ? 0 : kInputs);
  const YamlMap e = s.map("estimator");
  p.estimator_A = read_matrix(e, "A", ne, ne);
  p.estimator_B = read_matrix(e, "B", ne, kInputs + kMeasurements);
  p.estimator_C = read_matrix(e, "C", kMeasurements, ne);
  p.road_output = read_matrix(e, "road_output", 2, ne);
  const YamlMap k = s.map("kernel");
  p.kernel_A = read_matrix(k, "A", n, n);
  p.kernel_in = read_matrix(k, "in", n, 1);
  p.kernel_out = read_matrix(k, "out", kInputs, n);
  p.known_input = read_matrix(k, "known_input", n, kInputs + 1);
}

}  // namespace aftc
