// The design report of aftc-design: text (stdout) or JSON (--json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "aftc/design/design.hpp"

/// The figures of a verified design and of its sampled loops, as JSON.
nlohmann::ordered_json report_json(const aftc::DesignResult& d, const aftc::SampledFigures& s, double elapsed_s);

/// The report as text: Controller I, the observer, the sampled loops (source: where the
/// configuration came from).
void print_report(const aftc::DesignResult& d, const aftc::SampledFigures& s, const std::string& source,
                  double elapsed_s);
