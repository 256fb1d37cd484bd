// Road profiles: exact bump shape, ISO 8608 random road level and slope (Welch PSD estimate),
// seeding, classes, rear-wheel delay, csv layouts and errors, parameter validation.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "aftc/runtime/road.hpp"

using namespace aftc;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// In-place iterative radix-2 FFT (size a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2 * kPi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}

/// Welch estimate of the one-sided PSD of x sampled every dx: Hann window, segments of
/// nseg samples with 50 % overlap, segment mean removed. Returns G[k] at n_k = k / (nseg dx).
std::vector<double> welch_psd(const std::vector<double>& x, double dx, std::size_t nseg) {
  std::vector<double> window(nseg), psd(nseg / 2 + 1, 0.0);
  double window_power = 0;
  for (std::size_t i = 0; i < nseg; ++i) {
    window[i] = 0.5 * (1 - std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(nseg)));
    window_power += window[i] * window[i];
  }
  int segments = 0;
  std::vector<std::complex<double>> buf(nseg);
  for (std::size_t start = 0; start + nseg <= x.size(); start += nseg / 2, ++segments) {
    double mean = 0;
    for (std::size_t i = 0; i < nseg; ++i) mean += x[start + i];
    mean /= static_cast<double>(nseg);
    for (std::size_t i = 0; i < nseg; ++i) buf[i] = window[i] * (x[start + i] - mean);
    fft(buf);
    for (std::size_t k = 0; k < psd.size(); ++k) psd[k] += 2.0 * dx * std::norm(buf[k]) / window_power;
  }
  for (double& g : psd) g /= segments;
  return psd;
}

RoadConfig bump_config() {
  RoadConfig c;
  c.type = "bump";
  c.speed_m_s = 12.5;  // 45 km/h: the bump lasts L / v = 0.4 s
  c.bump_height_m = 0.1;
  c.bump_length_m = 5.0;
  c.bump_start_s = 0.5;
  return c;
}

RoadConfig random_config(std::uint64_t seed) {
  RoadConfig c;
  c.type = "random";
  c.speed_m_s = 20.0 / 3.6;  // the paper's 20 km/h
  c.iso_class = "C";
  c.seed = seed;
  c.grid_step_s = 1e-3;
  return c;
}

/// A file in the test temp dir, removed at the end of the test.
struct TempFile {
  std::string path;
  TempFile(const std::string& name, const std::string& content)
      : path(::testing::TempDir() + "aftc_road_" + name + ".csv") {
    std::ofstream(path) << content;
  }
  ~TempFile() { std::remove(path.c_str()); }
};

RoadConfig csv_config(const std::string& path) {
  RoadConfig c;
  c.type = "csv";
  c.csv_path = path;
  c.speed_m_s = 10.0;
  return c;
}

/// The ConfigError thrown when loading `content` as a csv road.
ConfigError csv_error(const std::string& name, const std::string& content) {
  TempFile f(name, content);
  try {
    RoadProfile road(csv_config(f.path), 10.0);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for " << name;
  return ConfigError("", "", "", "");
}

}  // namespace

static_assert(noexcept(std::declval<const RoadProfile&>().at(0.0)), "at() is used from ODE right-hand sides");

TEST(Road, FlatIsZero) {
  RoadProfile road(RoadConfig{}, 10.0);
  for (double t : {-1.0, 0.0, 3.3, 10.0, 20.0}) {
    EXPECT_EQ(road.at(t).front_m, 0.0);
    EXPECT_EQ(road.at(t).rear_m, 0.0);
  }
  EXPECT_TRUE(road.breakpoints().empty());
}

TEST(Road, BumpShapeIsExact) {
  const RoadConfig c = bump_config();
  RoadProfile road(c, 10.0);
  // zr = Am/2 (1 - cos(2 pi v tau / L)), tau = t - t0 in [0, L/v]
  const double expected[][2] = {{0.0, 0.0},
                                {0.05, 0.05 * (1 - std::cos(2 * kPi * 12.5 * 0.05 / 5.0))},
                                {0.1, 0.05},  // quarter: cos = 0
                                {0.2, 0.1},   // middle: the full height Am
                                {0.3, 0.05},
                                {0.37, 0.05 * (1 - std::cos(2 * kPi * 12.5 * 0.37 / 5.0))},
                                {0.4, 0.0}};
  for (const auto& e : expected) {
    const RoadSample s = road.at(c.bump_start_s + e[0]);
    EXPECT_NEAR(s.front_m, e[1], 1e-15) << "tau = " << e[0];
    EXPECT_EQ(s.rear_m, s.front_m) << "paper: rear = front";
  }
  for (double t : {-0.1, 0.0, 0.49, 0.9001, 1.0, 9.9}) EXPECT_EQ(road.at(t).front_m, 0.0) << "t = " << t;
  ASSERT_EQ(road.breakpoints().size(), 2u);
  EXPECT_DOUBLE_EQ(road.breakpoints()[0], 0.5);
  EXPECT_DOUBLE_EQ(road.breakpoints()[1], 0.9);
}

TEST(Road, BumpRearDelayShiftsExactly) {
  RoadConfig c = bump_config();
  c.rear_delayed = true;
  c.wheelbase_m = 2.7;  // a + b
  const double delay = 2.7 / 12.5;
  RoadProfile road(c, 10.0);
  for (double t = 0.0; t < 2.0; t += 0.0137) {
    EXPECT_NEAR(road.at(t + delay).rear_m, road.at(t).front_m, 1e-14) << "t = " << t;
  }
  EXPECT_NEAR(road.at(0.5 + 0.2 + delay).rear_m, 0.1, 1e-14);
  EXPECT_EQ(road.at(0.7).rear_m, 0.0);  // the rear wheel has not reached the bump yet
  const std::vector<double> expected_breaks = {0.5, 0.5 + delay, 0.9, 0.9 + delay};
  ASSERT_EQ(road.breakpoints().size(), expected_breaks.size());
  for (std::size_t i = 0; i < expected_breaks.size(); ++i) {
    EXPECT_NEAR(road.breakpoints()[i], expected_breaks[i], 1e-15);
  }
}

TEST(Road, Iso8608Classes) {
  EXPECT_DOUBLE_EQ(iso8608_roughness("A"), 16e-6);
  EXPECT_DOUBLE_EQ(iso8608_roughness("C"), 256e-6);
  EXPECT_DOUBLE_EQ(iso8608_roughness("H"), 262144e-6);
  const char* classes[] = {"A", "B", "C", "D", "E", "F", "G", "H"};
  for (int k = 1; k < 8; ++k) {
    EXPECT_DOUBLE_EQ(iso8608_roughness(classes[k]) / iso8608_roughness(classes[k - 1]), 4.0) << classes[k];
  }
  EXPECT_THROW(iso8608_roughness("I"), std::invalid_argument);
  EXPECT_THROW(iso8608_roughness("CC"), std::invalid_argument);
  EXPECT_THROW(iso8608_roughness(""), std::invalid_argument);
}

TEST(Road, RandomClassesScaleTheSameSequence) {
  // Same seed: class D is the class C profile times sqrt(4) = 2, point by point.
  RoadConfig c = random_config(7), d = random_config(7);
  d.iso_class = "D";
  RoadProfile rc(c, 10.0), rd(d, 10.0);
  RoadConfig explicit_gq = random_config(7);
  explicit_gq.iso_class = "not used";
  explicit_gq.roughness_gq_m3 = 1024e-6;
  RoadProfile re(explicit_gq, 10.0);
  double max_abs = 0;
  for (double t = 0.0; t <= 10.0; t += 0.0101) {
    const double zc = rc.at(t).front_m;
    EXPECT_NEAR(rd.at(t).front_m, 2.0 * zc, 1e-12);  // rounding only (|z| ~ 1e-2 m)
    EXPECT_NEAR(re.at(t).front_m, 2.0 * zc, 1e-12);
    max_abs = std::max(max_abs, std::abs(zc));
  }
  EXPECT_GT(max_abs, 1e-3);  // a real profile, not zeros
}

TEST(Road, RandomSeedDeterminesTheProfile) {
  RoadProfile a(random_config(42), 5.0), b(random_config(42), 5.0), c(random_config(43), 5.0);
  int differing = 0;
  for (double t = 0.0; t <= 5.0; t += 0.01) {
    EXPECT_EQ(a.at(t).front_m, b.at(t).front_m);
    if (a.at(t).front_m != c.at(t).front_m) ++differing;
  }
  EXPECT_GT(differing, 490);
  EXPECT_EQ(a.at(0.0).front_m, 0.0);  // starts on the reference level
  EXPECT_TRUE(a.breakpoints().empty());
}

TEST(Road, RandomInterpolatesLinearlyAndHoldsTheEnd) {
  RoadConfig cfg = random_config(3);
  cfg.grid_step_s = 1e-2;
  RoadProfile road(cfg, 1.0);
  const double h = 1e-2;
  for (int k = 10; k < 20; ++k) {
    const double z0 = road.at(k * h).front_m, z1 = road.at((k + 1) * h).front_m;
    EXPECT_NEAR(road.at((k + 0.25) * h).front_m, 0.75 * z0 + 0.25 * z1, 1e-15);
  }
  EXPECT_EQ(road.at(-0.5).front_m, 0.0);
  EXPECT_EQ(road.at(50.0).front_m, road.at(60.0).front_m);  // last grid value held
  EXPECT_EQ(road.at(0.3).rear_m, road.at(0.3).front_m);
}

TEST(Road, RandomRearDelayShiftsExactly) {
  RoadConfig cfg = random_config(11);
  cfg.rear_delayed = true;
  cfg.wheelbase_m = 2.7;
  const double delay = 2.7 / cfg.speed_m_s;
  RoadProfile road(cfg, 10.0);
  for (double t = 0.0; t < 10.0; t += 0.0173) {
    EXPECT_NEAR(road.at(t + delay).rear_m, road.at(t).front_m, 1e-12) << "t = " << t;
  }
  EXPECT_EQ(road.at(0.5 * delay).rear_m, 0.0);
  EXPECT_NE(road.at(10.0 + 0.5 * delay).rear_m, 0.0);
}

TEST(Road, RandomRoadSpectrumMatchesIso8608) {
  // 200 s at 20 km/h (1.1 km) of class C: one-sided spatial PSD Gd(n) = Gq (n0/n)^2,
  // Gq = 256e-6 m^3 at n0 = 0.1 1/m (times n^2/(n^2 + 0.011^2) from the low cutoff).
  const RoadConfig cfg = random_config(2018);
  const double duration = 200.0;
  RoadProfile road(cfg, duration);
  const double sample_dt = 0.01;                  // every 10th grid point
  const double dx = cfg.speed_m_s * sample_dt;    // 0.0556 m: Nyquist 9 1/m
  std::vector<double> z;
  for (int k = 0; k * sample_dt <= duration; ++k) z.push_back(road.at(k * sample_dt).front_m);
  const std::size_t nseg = 2048;  // 114 m per segment, resolution 0.0088 1/m, 18 segments
  const std::vector<double> psd = welch_psd(z, dx, nseg);
  const double dn = 1.0 / (static_cast<double>(nseg) * dx);

  // Average the PSD in 12 log-spaced bands over [0.05, 1] 1/m and fit log G = c + s log n.
  const int bands = 12;
  const double n_lo = 0.05, n_hi = 1.0;
  std::vector<double> log_n, log_g;
  for (int b = 0; b < bands; ++b) {
    const double lo = n_lo * std::pow(n_hi / n_lo, static_cast<double>(b) / bands);
    const double hi = n_lo * std::pow(n_hi / n_lo, static_cast<double>(b + 1) / bands);
    double sum_g = 0, sum_log_n = 0;
    int count = 0;
    for (std::size_t k = 1; k < psd.size(); ++k) {
      const double n = static_cast<double>(k) * dn;
      if (n >= lo && n < hi) {
        sum_g += psd[k];
        sum_log_n += std::log10(n);
        ++count;
      }
    }
    ASSERT_GT(count, 0) << "band " << b;
    log_n.push_back(sum_log_n / count);
    log_g.push_back(std::log10(sum_g / count));
  }
  double mx = 0, my = 0;
  for (int b = 0; b < bands; ++b) {
    mx += log_n[b] / bands;
    my += log_g[b] / bands;
  }
  double sxy = 0, sxx = 0;
  for (int b = 0; b < bands; ++b) {
    sxy += (log_n[b] - mx) * (log_g[b] - my);
    sxx += (log_n[b] - mx) * (log_n[b] - mx);
  }
  const double slope = sxy / sxx;
  const double level_at_n0 = std::pow(10.0, my + slope * (std::log10(0.1) - mx));
  const double gq = 256e-6;
  // Lower-variance level: with the ISO slope imposed, mean of G(n) (n/n0)^2 over every bin in
  // [0.05, 1] 1/m (over 40 seeds: 0.95 .. 1.09 Gq; the fitted level above: 0.82 .. 1.22 Gq).
  double sum_scaled = 0;
  int bins = 0;
  for (std::size_t k = 1; k < psd.size(); ++k) {
    const double n = static_cast<double>(k) * dn;
    if (n >= n_lo && n < n_hi) {
      sum_scaled += psd[k] * (n / 0.1) * (n / 0.1);
      ++bins;
    }
  }
  const double level_iso_slope = sum_scaled / bins;
  RecordProperty("psd_slope", std::to_string(slope));
  RecordProperty("psd_level_at_n0_over_gq", std::to_string(level_at_n0 / gq));
  std::printf("random road C, 200 s at 20 km/h: slope %.3f, Gd(0.1)/Gq = %.3f (fit), %.3f (slope -2)\n", slope,
              level_at_n0 / gq, level_iso_slope / gq);
  EXPECT_NEAR(slope, -2.0, 0.3);
  EXPECT_NEAR(level_at_n0 / gq, 1.0, 0.25);
  EXPECT_NEAR(level_iso_slope / gq, 1.0, 0.15);
}

TEST(Road, CsvTimeBased) {
  TempFile with_header("time_header", "t,zr_front,zr_rear\n0,0,0\n1,0.1,0.05\n2,0,0.1\n");
  TempFile without_header("time_plain", "# recorded\n0, 0, 0\r\n1, 0.1, 0.05\r\n\r\n2, 0, 0.1\r\n");
  for (const TempFile* f : {&with_header, &without_header}) {
    RoadConfig cfg = csv_config(f->path);
    cfg.rear_delayed = true;  // ignored: the file has its own rear column
    RoadProfile road(cfg, 3.0);
    EXPECT_NEAR(road.at(0.5).front_m, 0.05, 1e-15) << f->path;
    EXPECT_NEAR(road.at(0.5).rear_m, 0.025, 1e-15);
    EXPECT_NEAR(road.at(1.5).front_m, 0.05, 1e-15);
    EXPECT_NEAR(road.at(1.5).rear_m, 0.075, 1e-15);
    EXPECT_NEAR(road.at(2.0).rear_m, 0.1, 1e-15);
    EXPECT_EQ(road.at(-0.1).front_m, 0.0);
    EXPECT_EQ(road.at(2.1).rear_m, 0.0);  // after the record
    ASSERT_EQ(road.breakpoints().size(), 2u);
    EXPECT_EQ(road.breakpoints()[0], 0.0);
    EXPECT_EQ(road.breakpoints()[1], 2.0);
  }
}

TEST(Road, CsvDistanceBasedReplayedAtSpeed) {
  TempFile f("distance", "x,zr\n0,0\n10,0.2\n20,0\n");
  RoadConfig cfg = csv_config(f.path);  // 10 m/s: x = 10 m at t = 1 s
  RoadProfile same(cfg, 5.0);
  EXPECT_NEAR(same.at(0.5).front_m, 0.1, 1e-15);
  EXPECT_NEAR(same.at(1.0).front_m, 0.2, 1e-15);
  EXPECT_NEAR(same.at(1.75).front_m, 0.05, 1e-15);
  EXPECT_EQ(same.at(0.5).rear_m, same.at(0.5).front_m);
  EXPECT_EQ(same.at(2.5).front_m, 0.0);

  cfg.rear_delayed = true;
  cfg.wheelbase_m = 2.0;  // 0.2 s at 10 m/s
  RoadProfile delayed(cfg, 5.0);
  EXPECT_NEAR(delayed.at(0.7).rear_m, 0.1, 1e-14);
  EXPECT_NEAR(delayed.at(1.2).rear_m, 0.2, 1e-14);
  EXPECT_EQ(delayed.at(0.1).rear_m, 0.0);
  const std::vector<double> expected_breaks = {0.0, 0.2, 2.0, 2.2};
  ASSERT_EQ(delayed.breakpoints().size(), expected_breaks.size());
  for (std::size_t i = 0; i < expected_breaks.size(); ++i) {
    EXPECT_NEAR(delayed.breakpoints()[i], expected_breaks[i], 1e-15);
  }
}

TEST(Road, CsvMalformedFilesNameTheLine) {
  {
    const ConfigError e = csv_error("bad_number", "t,zr_front,zr_rear\n0,0,0\n1,abc,0\n");
    EXPECT_EQ(e.field(), "line 3");
    EXPECT_EQ(e.value(), "abc");
    EXPECT_NE(std::string(e.what()).find("aftc_road_bad_number.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  {
    const ConfigError e = csv_error("columns", "x,zr\n0,0\n\n1,0.1,7\n");
    EXPECT_EQ(e.field(), "line 4");
    EXPECT_NE(std::string(e.what()).find("columns"), std::string::npos) << e.what();
  }
  {
    const ConfigError e = csv_error("not_increasing", "0,0,0\n1,0,0\n1,0,0\n");
    EXPECT_EQ(e.field(), "line 3");
    EXPECT_NE(std::string(e.what()).find("increase"), std::string::npos) << e.what();
  }
  {
    const ConfigError e = csv_error("header", "time,front,rear\n0,0,0\n1,0,0\n");
    EXPECT_EQ(e.field(), "line 1");
    EXPECT_EQ(e.value(), "time,front,rear");
  }
  {
    const ConfigError e = csv_error("one_column", "0\n1\n");
    EXPECT_EQ(e.field(), "line 1");
  }
  {
    const ConfigError e = csv_error("one_row", "x,zr\n0,0\n");
    EXPECT_NE(std::string(e.what()).find("two data rows"), std::string::npos) << e.what();
  }
  {
    const ConfigError e = csv_error("nan", "x,zr\n0,0\n1,nan\n");
    EXPECT_EQ(e.field(), "line 3");
    EXPECT_EQ(e.value(), "nan");
  }
  EXPECT_THROW(RoadProfile(csv_config(::testing::TempDir() + "aftc_road_missing_file.csv"), 1.0), ConfigError);
}

TEST(Road, BadParametersAreRejectedByName) {
  const auto message = [](const RoadConfig& c) -> std::string {
    try {
      RoadProfile road(c, 10.0);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  RoadConfig c = bump_config();
  c.speed_m_s = 0.0;
  EXPECT_NE(message(c).find("speed_m_s"), std::string::npos) << message(c);
  c.speed_m_s = -3.0;
  EXPECT_NE(message(c).find("-3"), std::string::npos) << message(c);
  c = bump_config();
  c.bump_height_m = -0.1;
  EXPECT_NE(message(c).find("bump_height_m"), std::string::npos) << message(c);
  c = bump_config();
  c.bump_length_m = 0.0;
  EXPECT_NE(message(c).find("bump_length_m"), std::string::npos) << message(c);
  c = bump_config();
  c.type = "gravel";
  EXPECT_NE(message(c).find("gravel"), std::string::npos) << message(c);
  c = random_config(1);
  c.iso_class = "Z";
  EXPECT_NE(message(c).find("iso_class"), std::string::npos) << message(c);
  c = random_config(1);
  c.grid_step_s = 0.0;
  EXPECT_NE(message(c).find("grid_step_s"), std::string::npos) << message(c);
  c = random_config(1);
  c.roughness_gq_m3 = -1e-6;
  EXPECT_NE(message(c).find("roughness_gq_m3"), std::string::npos) << message(c);
  c = random_config(1);
  c.grid_step_s = 1e-12;  // 2e13 samples
  EXPECT_NE(message(c).find("grid_step_s"), std::string::npos) << message(c);
  c = csv_config("");
  EXPECT_NE(message(c).find("csv_path"), std::string::npos) << message(c);
  EXPECT_THROW(RoadProfile(RoadConfig{}, -1.0), std::invalid_argument);
  EXPECT_THROW(RoadProfile(RoadConfig{}, std::nan("")), std::invalid_argument);
}

TEST(Road, RandomRoadSpectrumOfAConfig) {
  RoadConfig c;
  c.type = "random";
  c.iso_class = "D";
  c.speed_m_s = 20.0;
  c.cutoff_per_m = 0.02;
  const RandomRoadSpectrum s = random_road_spectrum(c);
  EXPECT_EQ(s.speed_m_s, 20.0);
  EXPECT_DOUBLE_EQ(s.roughness_gq_m3, 1024e-6);
  EXPECT_EQ(s.cutoff_per_m, 0.02);
  EXPECT_EQ(s.white_noise_intensity, 0.5);  // iso8608: one-sided unit PSD
  EXPECT_EQ(s.rear_delay_s, 0.0);
  c.roughness_gq_m3 = 3e-5;  // explicit roughness wins over the class
  c.white_noise = "unit_intensity";
  c.rear_delayed = true;
  c.wheelbase_m = 2.5;
  const RandomRoadSpectrum e = random_road_spectrum(c);
  EXPECT_EQ(e.roughness_gq_m3, 3e-5);
  EXPECT_EQ(e.white_noise_intensity, 1.0);
  EXPECT_DOUBLE_EQ(e.rear_delay_s, 2.5 / 20.0);
  RoadConfig bump;
  bump.type = "bump";
  EXPECT_THROW(random_road_spectrum(bump), std::invalid_argument);
  c.roughness_gq_m3 = 0;
  c.iso_class = "Z";
  EXPECT_THROW(random_road_spectrum(c), std::invalid_argument);
}
