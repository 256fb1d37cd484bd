// A run directory: report.json (per case: controller, fault, rms, peak, comfort,
// fault_estimation, detection) and one CSV time series per case, plus the readable tables.
// Shared by aftc-sim and the supervisor so that both write the same thing.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "aftc/sim/simulation.hpp"

namespace aftc {

/// The CSV header (one line, comma separated) of the per-case time series: the names of
/// kRecordColumns (record_columns.hpp).
std::string csv_header();
/// One CSV line for a record (no newline).
std::string csv_line(const SimRecord& r);

/// Writes DIR/<case>.csv for each case. Written through a temporary file and renamed.
void write_case_csv(const std::string& path, const std::vector<SimRecord>& records);

/// report.json content for a run.
nlohmann::ordered_json make_report(const Scenario& scenario, const DesignResult& design,
                                   const std::vector<CaseResult>& cases, double elapsed_s);

/// Writes text atomically (temp file + rename). Throws std::runtime_error on I/O failure.
void write_file_atomically(const std::string& path, const std::string& text);

/// Table of RMS indicators per case; with the paper's numbers and relative differences when the
/// scenario carries a paper_reference.
void print_tables(std::ostream& out, const Scenario& scenario, const std::vector<CaseResult>& cases);

}  // namespace aftc
