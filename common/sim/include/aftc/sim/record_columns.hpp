// The columns of a case's recording, in order: name (the CSV header), unit and how the value is
// read from a SimRecord. The CSV writer takes its header from here and the MAT writer its
// columns and units, so that both recordings always have the same columns.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "aftc/sim/simulation.hpp"

namespace aftc {

/// How a column is stored in a MAT file: double, logical (0/1) or int64.
enum class ColumnKind { Real, Flag, Integer };

struct RecordColumn {
  std::string_view name;  ///< CSV header and MAT field name (a valid MATLAB identifier)
  std::string_view unit;  ///< SI unit, "fault units" (of M), "samples", "ns", "code" or "1"
  ColumnKind kind;
  /// The value of a real column (nullptr for flags and integers).
  double (*real)(const SimRecord&);
  /// The exact value of a flag (0/1) or integer column (nullptr for real columns).
  long long (*integer)(const SimRecord&);
};

constexpr std::size_t kRecordColumnCount = 57;
/// Every recorded column, in CSV order (docs/operations.md, "Recordings").
extern const std::array<RecordColumn, kRecordColumnCount> kRecordColumns;

}  // namespace aftc
