#include "matrix_yaml.hpp"

#include <cmath>

#include "aftc/config/config_error.hpp"

namespace aftc {

nlohmann::ordered_json matrix_json(const Matrix& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}


Matrix read_matrix(const YamlMap& parent, const std::string& key, Eigen::Index rows, Eigen::Index cols) {
  if (!parent.has(key)) parent.fail(key, "", "missing matrix");
  const YAML::Node n = parent.node()[key];
  auto dims = std::to_string(rows) + "x" + std::to_string(cols);
  if (!n.IsSequence() || static_cast<Eigen::Index>(n.size()) != rows) {
    parent.fail(key, std::to_string(n.IsSequence() ? n.size() : 0) + " rows", "must be a " + dims + " matrix (list of rows)");
  }
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const YAML::Node row = n[i];
    if (!row.IsSequence() || static_cast<Eigen::Index>(row.size()) != cols) {
      parent.fail(key + "[" + std::to_string(i) + "]", yaml_text(row).substr(0, 60),
                  "must be a row of " + std::to_string(cols) + " numbers (" + dims + " matrix)");
    }
    for (Eigen::Index k = 0; k < cols; ++k) {
      const std::string f = key + "[" + std::to_string(i) + "][" + std::to_string(k) + "]";
      double v = 0;
      try {
        v = row[k].as<double>();
      } catch (const YAML::Exception&) {
        parent.fail(f, yaml_text(row[k]), "must be a number");
      }
      if (!std::isfinite(v)) parent.fail(f, yaml_text(row[k]), "must be finite");
      m(i, k) = v;
    }
  }
  return m;
}

Eigen::Index matrix_rows(const YamlMap& parent, const std::string& key) {
  if (!parent.has(key)) parent.fail(key, "", "missing matrix");
  const YAML::Node n = parent.node()[key];
  if (!n.IsSequence()) parent.fail(key, yaml_text(n).substr(0, 60), "must be a matrix (list of rows)");
  return static_cast<Eigen::Index>(n.size());
}

void emit_matrix(YAML::Emitter& out, const Matrix& m) {
  out << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << m(i, j);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

}  // namespace aftc
