#include "replay.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "aftc/config/config_error.hpp"

namespace aftc::supervisor::dashboard {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

struct Columns {
  std::array<int, kChannelCount> channel{};
  int t = -1, late = -1, missing = -1;
};

// The index of column `name` of `header`, -1 if it has none; with `not_a` (what the file would
// not be without it), a missing column throws naming it.
int column(const std::vector<std::string>& header, const std::string& path, const std::string& name,
           const char* not_a = nullptr) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  if (not_a) throw ConfigError(path, "header", "", "no column '" + name + "' (not " + not_a + ")");
  return -1;
}

Columns find_columns(const std::vector<std::string>& header, const std::string& path) {
  const char* recording = "a recording of aftc-sim or supervisor run";
  Columns c;
  c.t = column(header, path, "t", recording);
  const auto& names = channel_names();
  for (std::size_t k = 0; k < kChannelCount; ++k) {
    c.channel[k] = column(header, path, names[k], k == kRoundTripUs ? nullptr : recording);
  }
  c.late = column(header, path, "command_late");
  c.missing = column(header, path, "command_missing");
  return c;
}

double number(const std::vector<std::string>& cells, int col, const std::string& path, std::size_t line,
              const std::vector<std::string>& header) {
  const std::string& s = cells[static_cast<std::size_t>(col)];
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    throw ConfigError(path, "line " + std::to_string(line) + ", column " + header[static_cast<std::size_t>(col)], "'" + s + "'",
                      "not a number");
  }
  return v;
}

// The next data row of a CSV into `cells` (blank lines skipped). False at the end, and at a last
// line cut short (a killed recorder), which is dropped; a short line elsewhere throws.
bool next_row(std::istream& in, const std::vector<std::string>& header, const std::string& path, std::size_t& line_no,
              std::vector<std::string>& cells) {
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    cells = split(line);
    if (cells.size() == header.size()) return true;
    if (in.peek() == EOF) return false;
    throw ConfigError(path, "line " + std::to_string(line_no), std::to_string(cells.size()) + " columns",
                      "the header has " + std::to_string(header.size()));
  }
  return false;
}

bool is_fault_channel(std::size_t k) { return k == kFaultF || k == kFhatF || k == kFaultR || k == kFhatR; }

}  // namespace

RecordedCase read_case_csv(const std::string& path, const std::string& name, double fault_unit_n) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "cases[" + name + "].csv", "", "the file cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path, "header", "", "the file is empty");
  const std::vector<std::string> header = split(line);
  const Columns cols = find_columns(header, path);
  RecordedCase rc;
  rc.name = name;
  std::size_t line_no = 1;
  std::vector<std::string> cells;
  while (next_row(in, header, path, line_no, cells)) {
    rc.t.push_back(number(cells, cols.t, path, line_no, header));
    Sample s{};
    for (std::size_t k = 0; k < kChannelCount; ++k) {
      s[k] = cols.channel[k] < 0 ? std::nan("") : number(cells, cols.channel[k], path, line_no, header);
      if (is_fault_channel(k)) s[k] *= fault_unit_n;
    }
    rc.samples.push_back(s);
    const bool late = (cols.late >= 0 && number(cells, cols.late, path, line_no, header) != 0) ||
                      (cols.missing >= 0 && number(cells, cols.missing, path, line_no, header) != 0);
    rc.late.push_back(late ? 1 : 0);
  }
  return rc;
}

void read_round_trip_csv(const std::string& path, double rate_hz, RecordedCase& c) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "(file)", "", "the file cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path, "header", "", "the file is empty");
  const std::vector<std::string> header = split(line);
  const char* stamps = "the stamps of supervisor run";
  const int seq_col = column(header, path, "seq", stamps), stamp_col = column(header, path, "sample_stamp_ns", stamps),
            received_col = column(header, path, "command_received_ns", stamps),
            late_col = column(header, path, "late_command_received_ns", stamps);
  std::vector<double> trip_us;  // by seq
  long long previous_stamp_ns = 0;
  unsigned long long previous_seq = 0;
  std::size_t line_no = 1;
  std::vector<std::string> cells;
  while (next_row(in, header, path, line_no, cells)) {
    const double seq_d = number(cells, seq_col, path, line_no, header);
    if (!(seq_d >= 0 && seq_d < 1e9)) throw ConfigError(path, "line " + std::to_string(line_no) + ", column seq", cells[seq_col], "out of range");
    const auto seq = static_cast<unsigned long long>(seq_d);
    const auto stamp = static_cast<long long>(number(cells, stamp_col, path, line_no, header));
    const auto received = static_cast<long long>(number(cells, received_col, path, line_no, header));
    const auto late = static_cast<long long>(number(cells, late_col, path, line_no, header));
    if (trip_us.size() <= seq) trip_us.resize(seq + 1, std::nan(""));
    if (received > 0 && stamp > 0) trip_us[seq] = (received - stamp) * 1e-3;
    if (late > 0 && previous_stamp_ns > 0 && previous_seq + 1 == seq) {
      const double late_us = (late - previous_stamp_ns) * 1e-3;
      if (!(trip_us[seq] >= late_us)) trip_us[seq] = late_us;  // the longer of the two shows
    }
    previous_seq = seq;
    previous_stamp_ns = stamp;
  }
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    const double k = std::round(c.t[i] * rate_hz);
    if (k >= 0 && k < static_cast<double>(trip_us.size())) c.samples[i][kRoundTripUs] = trip_us[static_cast<std::size_t>(k)];
  }
  c.has_round_trip = true;
}

RecordedRun::RecordedRun(const std::string& dir) : dir_(dir) {
  const std::string path = dir + "/report.json";
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "--run", dir, "no report.json here: --run names a run directory of aftc-sim or supervisor run");
  try {
    report_ = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path, "(file)", "", std::string("not valid JSON: ") + e.what());
  }
  if (!report_.contains("cases") || !report_["cases"].is_array() || report_["cases"].empty()) {
    throw ConfigError(path, "cases", "", "missing or empty");
  }
  const auto unit = report_.find("fault_unit_n");
  if (unit == report_.end() || !unit->is_number() || !(unit->get<double>() > 0)) {
    throw ConfigError(path, "fault_unit_n", "", "missing or not a positive number");
  }
  for (const auto& c : report_["cases"]) {
    if (!c.contains("name") || !c["name"].is_string() || !c.contains("csv") || !c["csv"].is_string()) {
      throw ConfigError(path, "cases[]", "", "a case without name or csv");
    }
    const std::string name = c["name"].get<std::string>();
    cases_[name] = read_case_csv(dir + "/" + c["csv"].get<std::string>(), name, unit->get<double>());
    // A run over DDS has its stage stamps: the round trip of every sample (aftc-sim's has none).
    const std::string stamps = dir + "/stamps/" + name + ".csv";
    if (std::ifstream(stamps).good()) {
      const auto rate = report_.find("rate_hz");
      if (rate == report_.end() || !rate->is_number() || !(rate->get<double>() > 0)) {
        throw ConfigError(path, "rate_hz", "", "missing or not a positive number (needed for " + stamps + ")");
      }
      read_round_trip_csv(stamps, rate->get<double>(), cases_[name]);
    }
  }
}

bool RecordedRun::decimate(const std::string& name, double t0, double t1, std::size_t points, nlohmann::json& out) const {
  const auto it = cases_.find(name);
  if (it == cases_.end()) return false;
  const RecordedCase& c = it->second;
  const double first = c.t.empty() ? 0.0 : c.t.front(), last = c.t.empty() ? 0.0 : c.t.back();
  if (!(t1 > t0)) {
    t0 = first;
    t1 = last;
  }
  t0 = std::max(t0, first);
  t1 = std::min(t1, last);
  points = std::max<std::size_t>(points, 10);
  // Buckets no shorter than one sample: zoomed in far, every sample is its own bucket.
  const double period = c.t.size() > 1 ? (last - first) / static_cast<double>(c.t.size() - 1) : 1e-3;
  const double width = std::max((t1 - t0) / static_cast<double>(points), period);
  Decimator d(width, points + 2);
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    if (c.t[i] < t0 - width || c.t[i] > t1 + width) continue;
    d.add(c.t[i], c.samples[i], c.late[i] != 0);
  }
  d.flush();
  out = {{"case", name}, {"t0", t0}, {"t1", t1}, {"width_s", width},
         {"rows", to_rows(d.since(std::numeric_limits<long long>::min(), points + 2))}};
  return true;
}

}  // namespace aftc::supervisor::dashboard
