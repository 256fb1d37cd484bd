// Recording formats of a run directory: one CSV per case (csv), one MAT file per run that MATLAB
// and Octave load (mat), or both. The MAT file (MATLAB 5, zlib-compressed, written with matio)
// holds one struct per case, named by the case as a valid MATLAB identifier:
//   <case>.name       the case's name as the scenario gives it
//   <case>.<column>   every recorded column (kRecordColumns, the CSV's columns) as a column vector:
//                     double, logical for the 0/1 flags, int64 for counts, codes and stamp_ns
//   <case>.columns    the column names in CSV order (cell of strings)
//   <case>.units      a struct: the unit of each column (string)
//   <case>.report     the case's entry of report.json (rms, peak, comfort, fault_estimation, ...),
//                     and for a run over DDS its transport figures as report.transport
// and a struct aftc_run: report.json without its cases, plus cases (the variable names) and
// case_names (the names as given).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "aftc/sim/simulation.hpp"

namespace aftc {

enum class RecordingFormat { Csv, Mat, Both };

/// The --format values, in order: csv, mat, both.
extern const std::vector<std::string> kRecordingFormatNames;
/// "csv" | "mat" | "both". @throws std::invalid_argument naming the value otherwise.
RecordingFormat parse_recording_format(const std::string& text);
inline bool writes_csv(RecordingFormat f) { return f != RecordingFormat::Mat; }
inline bool writes_mat(RecordingFormat f) { return f != RecordingFormat::Csv; }

/// The MAT file of a run directory.
constexpr const char* kMatFileName = "run.mat";
/// The name of the run's own struct in the MAT file (no case takes it).
constexpr const char* kMatRunVariable = "aftc_run";

/// `text` as a valid MATLAB identifier: characters other than ASCII letters, digits and '_'
/// become '_' (one for each UTF-8 character); a name not starting with a letter gets the prefix "x"; a MATLAB keyword gets the prefix
/// "x" and its first letter capitalized ("end" -> "xEnd"); at most 63 characters.
std::string matlab_identifier(std::string_view text);

/// The MAT variable of each case, in order: matlab_identifier of its name, made unique with the
/// suffix _2, _3, ... (and never kMatRunVariable).
std::vector<std::string> mat_case_variables(const std::vector<CaseResult>& cases);

/// Says in report.json where the recordings are: each case's "csv" only when CSVs are written;
/// with a MAT file, "mat" (the file name) and each case's "mat_variable".
void annotate_recordings(nlohmann::ordered_json& report, RecordingFormat format,
                         const std::vector<CaseResult>& cases);

struct MatWriteOptions {
  /// A case larger than this (its columns' bytes) makes the file MATLAB 7.3 (HDF5) instead of
  /// MATLAB 5, whose variables are limited to 2^31 bytes.
  std::size_t mat5_limit_bytes = (std::size_t{1} << 31) - (std::size_t{1} << 26);
};

struct MatWriteResult {
  bool mat73 = false;        ///< written as MATLAB 7.3 (HDF5): a case exceeded the MATLAB 5 limit
  std::size_t column_bytes = 0;  ///< the largest case's columns [bytes]
};

/// Writes the MAT file at `path` from make_report's JSON (`report`, whose cases[i] is cases[i])
/// and the cases' records: to path + ".tmp", then renamed, so that `path` is either the previous
/// file or the complete new one. @throws std::runtime_error naming the file on any failure
/// (the temporary file is removed).
MatWriteResult write_run_mat(const std::string& path, const nlohmann::ordered_json& report,
                             const std::vector<CaseResult>& cases, const MatWriteOptions& options = {});

}  // namespace aftc
