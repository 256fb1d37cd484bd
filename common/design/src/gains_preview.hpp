// Internal to common/design: the gains file's `preview` section (the wheelbase preview,
// LoopGains::preview) and design.preview's settings.
#pragma once

#include <nlohmann/json.hpp>

#include "aftc/config/yaml_fields.hpp"
#include "aftc/design/design.hpp"

namespace aftc {

/// design.preview's settings as written in a gains file.
nlohmann::ordered_json preview_config_json(const PreviewDesignConfig& p);

/// The `preview` section (matrices and the sampled loops' verified spectral radii); null if the
/// gains have no preview.
nlohmann::ordered_json preview_json(const DesignResult& d);

/// Reads the optional `preview` section into d.preview (dimensions checked against Controller I's
/// order and the actuator). Throws ConfigError naming file, field and value; a file whose
/// design.preview.enabled disagrees with the section's presence is an error too.
void read_preview(const YamlMap& root, DesignResult& d);

}  // namespace aftc
