// Road profiles: flat, the paper's bump, ISO 8608 random roads (filtered white noise) and
// recorded CSV profiles. Everything is computed in the constructor; at() only reads.
#include "aftc/runtime/road.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "aftc/config/config_error.hpp"

namespace aftc {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kIsoN0PerM = 0.1;                 // ISO 8608 reference spatial frequency n0 [1/m]
constexpr std::size_t kMaxGridSamples = 50'000'000;  // 400 MB per track: refuse beyond that

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

[[noreturn]] void bad_parameter(const std::string& field, const std::string& value,
                                const std::string& reason) {
  throw std::invalid_argument("road config: " + field + " = " + value + ": " + reason);
}

void require(bool ok, const char* field, double value, const char* reason) {
  if (!ok) bad_parameter(field, num(value), reason);
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string::size_type start = 0;
  while (true) {
    const std::string::size_type comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

/// Parses a whole field as a finite double.
bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

/// Linear interpolation on strictly increasing abscissae t (size >= 2); 0 outside [t.front(), t.back()].
double interpolate_or_zero(const std::vector<double>& t, const std::vector<double>& y, double x) noexcept {
  if (t.empty() || !(x >= t.front()) || !(x <= t.back())) return 0.0;
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  if (it == t.end()) return y.back();  // x == t.back()
  const std::size_t k = static_cast<std::size_t>(it - t.begin());  // t[k-1] <= x < t[k]
  const double w = (x - t[k - 1]) / (t[k] - t[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

enum class CsvLayout { Time, Distance };

struct CsvTrack {
  CsvLayout layout = CsvLayout::Time;
  std::vector<double> col0, col1, col2;  // t|x, zr_front|zr, zr_rear
};

CsvTrack read_csv_track(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "road.csv_path", path, "cannot open the road profile file");
  CsvTrack track;
  bool layout_known = false;
  std::size_t columns = 0;
  std::string raw;
  std::size_t line_no = 0, last_line = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);  // also drops a trailing '\r'
    if (line.empty() || line[0] == '#') continue;
    last_line = line_no;
    const std::string where = "line " + std::to_string(line_no);
    const std::vector<std::string> fields = split_csv_line(line);
    double first = 0;
    if (!layout_known) {
      layout_known = true;
      if (!parse_number(fields[0], first)) {  // a header line
        std::string header;
        for (std::size_t i = 0; i < fields.size(); ++i) header += (i ? "," : "") + lower(fields[i]);
        if (header == "t,zr_front,zr_rear") {
          track.layout = CsvLayout::Time;
        } else if (header == "x,zr") {
          track.layout = CsvLayout::Distance;
        } else {
          throw ConfigError(path, where, line, "unknown header, expected 't,zr_front,zr_rear' or 'x,zr'");
        }
        columns = track.layout == CsvLayout::Time ? 3 : 2;
        continue;
      }
      if (fields.size() == 3) {
        track.layout = CsvLayout::Time;
      } else if (fields.size() == 2) {
        track.layout = CsvLayout::Distance;
      } else {
        throw ConfigError(path, where, line,
                          "expected 3 columns (t, zr_front, zr_rear) or 2 columns (x, zr)");
      }
      columns = fields.size();
    }
    if (fields.size() != columns) {
      throw ConfigError(path, where, line,
                        "expected " + std::to_string(columns) + " columns, found " + std::to_string(fields.size()));
    }
    double v[3] = {0, 0, 0};
    for (std::size_t i = 0; i < columns; ++i) {
      if (!parse_number(fields[i], v[i])) throw ConfigError(path, where, fields[i], "not a finite number");
    }
    if (!track.col0.empty() && !(v[0] > track.col0.back())) {
      throw ConfigError(path, where, fields[0],
                        std::string(track.layout == CsvLayout::Time ? "t" : "x") +
                            " must increase strictly (previous row: " + num(track.col0.back()) + ")");
    }
    track.col0.push_back(v[0]);
    track.col1.push_back(v[1]);
    if (columns == 3) track.col2.push_back(v[2]);
  }
  if (in.bad()) throw ConfigError(path, "road.csv_path", path, "read error");
  if (track.col0.size() < 2) {
    throw ConfigError(path, "line " + std::to_string(std::max<std::size_t>(last_line, 1)), "",
                      "at least two data rows are needed");
  }
  return track;
}

}  // namespace

double iso8608_roughness(const std::string& iso_class) {
  const std::string c = trim(iso_class);
  if (c.size() == 1) {
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c[0])));
    if (u >= 'A' && u <= 'H') return 16e-6 * std::pow(4.0, u - 'A');
  }
  bad_parameter("iso_class", "'" + iso_class + "'", "unknown ISO 8608 class (expected A..H)");
}

RandomRoadSpectrum random_road_spectrum(const RoadConfig& config) {
  if (config.type != "random") throw std::invalid_argument("random_road_spectrum: road type is '" + config.type + "', not random");
  RandomRoadSpectrum s;
  s.speed_m_s = config.speed_m_s;
  s.roughness_gq_m3 = config.roughness_gq_m3 > 0 ? config.roughness_gq_m3 : iso8608_roughness(config.iso_class);
  s.cutoff_per_m = config.cutoff_per_m;
  s.white_noise_intensity = config.white_noise == "unit_intensity" ? 1.0 : 0.5;
  s.rear_delay_s = config.rear_delayed && config.speed_m_s > 0 ? config.wheelbase_m / config.speed_m_s : 0.0;
  return s;
}

RoadProfile::RoadProfile(const RoadConfig& config, double duration_s) : config_(config) {
  require(std::isfinite(duration_s) && duration_s >= 0, "duration_s", duration_s, "must be finite and >= 0");
  duration_s_ = duration_s;
  const double v = config_.speed_m_s;
  require(std::isfinite(v) && v > 0, "speed_m_s", v, "must be finite and > 0 [m/s]");
  if (config_.rear_delayed) {
    require(std::isfinite(config_.wheelbase_m) && config_.wheelbase_m >= 0, "wheelbase_m", config_.wheelbase_m,
            "must be finite and >= 0 [m]");
    rear_delay_s_ = config_.wheelbase_m / v;
  }
  // Breakpoints of the front track; the rear copies are added by set_breakpoints.
  std::vector<double> front_breaks;
  const std::string& type = config_.type;
  if (type == "flat") {
    // nothing to precompute
  } else if (type == "bump") {
    front_breaks = build_bump();
  } else if (type == "random") {
    build_random();
  } else if (type == "csv") {
    front_breaks = build_csv();
  } else {
    bad_parameter("type", "'" + type + "'", "unknown road type (expected flat, bump, random or csv)");
  }
  set_breakpoints(front_breaks);
}

std::vector<double> RoadProfile::build_bump() {
  const double v = config_.speed_m_s;
  require(std::isfinite(config_.bump_height_m) && config_.bump_height_m >= 0, "bump_height_m",
          config_.bump_height_m, "must be finite and >= 0 [m]");
  require(std::isfinite(config_.bump_length_m) && config_.bump_length_m > 0, "bump_length_m",
          config_.bump_length_m, "must be finite and > 0 [m]");
  require(std::isfinite(config_.bump_start_s) && config_.bump_start_s >= 0, "bump_start_s", config_.bump_start_s,
          "must be finite and >= 0 [s]");
  return {config_.bump_start_s, config_.bump_start_s + config_.bump_length_m / v};
}

void RoadProfile::build_random() {
  const double v = config_.speed_m_s;
  const double h = config_.grid_step_s;
  require(std::isfinite(h) && h > 0, "grid_step_s", h, "must be finite and > 0 [s]");
  require(std::isfinite(config_.cutoff_per_m) && config_.cutoff_per_m >= 0, "cutoff_per_m", config_.cutoff_per_m,
          "must be finite and >= 0 [1/m]");
  require(std::isfinite(config_.roughness_gq_m3) && config_.roughness_gq_m3 >= 0, "roughness_gq_m3",
          config_.roughness_gq_m3, "must be finite and >= 0 [m^3] (0: from iso_class)");
  const double gq = config_.roughness_gq_m3 > 0 ? config_.roughness_gq_m3 : iso8608_roughness(config_.iso_class);

  // Grid over [0, duration + rear delay] plus two steps of margin for solver overshoot.
  const double span_s = duration_s_ + rear_delay_s_;
  const double steps = std::ceil(span_s / h) + 2.0;
  if (!(steps < static_cast<double>(kMaxGridSamples))) {
    bad_parameter("grid_step_s", num(h), "too small for a duration of " + num(span_s) + " s (more than " +
                                             std::to_string(kMaxGridSamples) + " samples)");
  }
  const std::size_t n = static_cast<std::size_t>(steps) + 1;

  // q' = -a q + beta w(t), a = 2 pi f0 = 2 pi cutoff v [1/s], beta = 2 pi n0 sqrt(Gq v).
  // The road spectrum must be ISO 8608's one-sided Gd(n) = Gq (n0/n)^2 (n >> cutoff):
  // one-sided spatial PSD = v * one-sided temporal PSD = v beta^2 |1/(a + i 2 pi n v)|^2 G_w
  // -> Gq n0^2 / n^2 * G_w, so w must have a one-sided PSD G_w = 1, i.e. the autocorrelation
  // E[w(t) w(t')] = delta(t - t') / 2 and an intensity S = beta^2 / 2 = 2 pi^2 n0^2 Gq v [m^2/s].
  // (With unit two-sided white noise the road would be twice as rough as its class.)
  // Exact discretization of the Ornstein-Uhlenbeck process on the grid:
  //   q[k+1] = e^{-a h} q[k] + sqrt(S (1 - e^{-2 a h}) / (2 a)) N(0, 1),   q[0] = 0,
  // stationary variance S / (2 a) = pi n0^2 Gq / (2 cutoff) [m^2] (class C: sigma = 19 mm).
  const double a = 2.0 * kPi * config_.cutoff_per_m * v;
  double intensity = 2.0 * kPi * kPi * kIsoN0PerM * kIsoN0PerM * gq * v;
  if (config_.white_noise == "unit_intensity") {
    intensity *= 2.0;
  } else if (config_.white_noise != "iso8608") {
    bad_parameter("white_noise", config_.white_noise, "must be iso8608 or unit_intensity");
  }
  const double decay = std::exp(-a * h);
  const double step_variance = a > 0 ? intensity * (-std::expm1(-2.0 * a * h)) / (2.0 * a) : intensity * h;
  const double noise_std = std::sqrt(step_variance);

  std::mt19937_64 rng(config_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  grid_dt_ = h;
  grid_front_.resize(n);
  grid_front_[0] = 0.0;  // the run starts on the reference level (no initial step for the plant)
  for (std::size_t k = 1; k < n; ++k) grid_front_[k] = decay * grid_front_[k - 1] + noise_std * normal(rng);
}

std::vector<double> RoadProfile::build_csv() {
  const double v = config_.speed_m_s;
  if (config_.csv_path.empty()) bad_parameter("csv_path", "''", "a csv road needs a file");
  CsvTrack track = read_csv_track(config_.csv_path);
  if (track.layout == CsvLayout::Time) {
    grid_t_ = std::move(track.col0);
    grid_front_ = std::move(track.col1);
    grid_rear_ = std::move(track.col2);
    separate_rear_ = true;  // the recorded rear column is what the rear wheel sees
  } else {
    // Distance-based: the front wheel is at x = v t (x = 0 at t = 0).
    grid_t_ = std::move(track.col0);
    for (double& x : grid_t_) x /= v;
    grid_front_ = std::move(track.col1);
  }
  return {grid_t_.front(), grid_t_.back()};
}

void RoadProfile::set_breakpoints(const std::vector<double>& front_breaks) {
  for (double b : front_breaks) {
    breakpoints_.push_back(b);
    if (rear_delay_s_ > 0 && !separate_rear_) breakpoints_.push_back(b + rear_delay_s_);
  }
  breakpoints_.erase(std::remove_if(breakpoints_.begin(), breakpoints_.end(),
                                    [&](double b) { return !(b >= 0 && b <= duration_s_); }),
                     breakpoints_.end());
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
}

double RoadProfile::front_at(double t) const noexcept {
  if (grid_dt_ > 0) {  // random: uniform grid from t = 0, last value held beyond its end
    if (!(t > 0)) return 0.0;  // also NaN
    const double s = t / grid_dt_;
    const std::size_t last = grid_front_.size() - 1;
    if (!(s < static_cast<double>(last))) return grid_front_[last];
    const std::size_t k = static_cast<std::size_t>(s);
    const double w = s - static_cast<double>(k);
    return grid_front_[k] + w * (grid_front_[k + 1] - grid_front_[k]);
  }
  if (!grid_t_.empty()) return interpolate_or_zero(grid_t_, grid_front_, t);  // csv
  if (config_.type == "bump") {
    const double tau = t - config_.bump_start_s;
    const double passage_s = config_.bump_length_m / config_.speed_m_s;
    if (!(tau >= 0 && tau <= passage_s)) return 0.0;
    return 0.5 * config_.bump_height_m * (1.0 - std::cos(2.0 * kPi * config_.speed_m_s * tau / config_.bump_length_m));
  }
  return 0.0;  // flat
}

double RoadProfile::front_kink_after(double t, double tol) const noexcept {
  constexpr double none = std::numeric_limits<double>::infinity();
  if (grid_dt_ > 0) {  // random: the grid points, up to the last one (held beyond it)
    if (t + tol < 0) return 0.0;
    const double k = std::floor((t + tol) / grid_dt_) + 1;
    double at = k * grid_dt_;
    if (at <= t + tol) at = (k + 1) * grid_dt_;
    return at <= static_cast<double>(grid_front_.size() - 1) * grid_dt_ ? at : none;
  }
  if (!grid_t_.empty()) {  // csv: every row
    const auto it = std::upper_bound(grid_t_.begin(), grid_t_.end(), t + tol);
    return it == grid_t_.end() ? none : *it;
  }
  return none;  // flat, bump: smooth between the breakpoints
}

double RoadProfile::next_kink_after(double t, double tol) const noexcept {
  double base = 0;
  if (config_.repeat && duration_s_ > 0 && t >= duration_s_) base = duration_s_ * std::floor(t / duration_s_);
  const double local = t - base;
  double next = front_kink_after(local, tol);
  if (rear_delay_s_ > 0 && !separate_rear_) {
    next = std::min(next, rear_delay_s_ + front_kink_after(local - rear_delay_s_, tol));
  }
  if (config_.repeat && duration_s_ > 0) next = std::min(next, duration_s_);  // the wrap is a jump
  return base + next;
}

RoadSample RoadProfile::at(double t) const noexcept {
  if (config_.repeat && duration_s_ > 0 && t >= duration_s_) t = std::fmod(t, duration_s_);
  RoadSample s;
  s.front_m = front_at(t);
  if (separate_rear_) {
    s.rear_m = interpolate_or_zero(grid_t_, grid_rear_, t);
  } else if (rear_delay_s_ > 0) {
    s.rear_m = t < rear_delay_s_ ? 0.0 : front_at(t - rear_delay_s_);
  } else {
    s.rear_m = s.front_m;
  }
  return s;
}

}  // namespace aftc
