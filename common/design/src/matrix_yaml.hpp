// Internal to common/design.
// Matrices in aftc's YAML/JSON files (gains files, controller and observer files): a matrix is a
// list of rows, each a list of numbers. Reading checks the dimensions and that every entry is a
// finite number, and names file, field (e.g. "controller.Ac[3][7]") and value otherwise.
#pragma once

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <string>

#include "aftc/config/yaml_fields.hpp"
#include "aftc/model/state_space.hpp"

namespace aftc {

/// Reads `key` of `parent` as a rows x cols matrix. Throws ConfigError (missing, not a list of
/// rows, a row of the wrong length, an entry not a number or not finite).
Matrix read_matrix(const YamlMap& parent, const std::string& key, Eigen::Index rows, Eigen::Index cols);

/// The number of rows of `key` of `parent` (a list; [] has none). Throws ConfigError if it is
/// missing or not a list.
Eigen::Index matrix_rows(const YamlMap& parent, const std::string& key);

/// The matrix as a JSON list of rows.
nlohmann::ordered_json matrix_json(const Matrix& m);

/// Emits the matrix as a YAML list of rows (each row in flow style), 17 significant digits as
/// the emitter is set.
void emit_matrix(YAML::Emitter& out, const Matrix& m);

}  // namespace aftc
