// The gains file's `sampled` section: the controller and observer exactly as the cores run them
// at the loop rate (a component of another language needs no matrix exponential), and its
// refusal when a sampled matrix, its size, its values or its rate are not those of the
// continuous gains.
#include <gtest/gtest.h>

#include <functional>

#include <nlohmann/json.hpp>

#include "aftc/config/config_error.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/observer_core.hpp"
#include "../config_fixture.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;
using aftc::test::write_temp;

namespace {

Matrix matrix_of(const nlohmann::json& rows) {
  Matrix m(rows.size(), rows.at(0).size());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index k = 0; k < m.cols(); ++k) m(i, k) = rows.at(i).at(k).get<double>();
  }
  return m;
}

nlohmann::json written(double rate_hz) { return nlohmann::json::parse(gains_to_string(paper_design(), "json", rate_hz)); }

/// Expects reading `text` to fail on `field`, the message naming the file and `value`.
void expect_refused(const std::string& text, const std::string& field, const std::string& value) {
  aftc::test::expect_load_error([](const std::string& path) { read_gains_file(path); }, text, field, value);
}

std::string edited(const std::function<void(nlohmann::ordered_json&)>& change) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(gains_to_string(paper_design(), "json"));
  change(j);
  return j.dump(2);
}

}  // namespace

TEST(SampledGains, FileHoldsTheCoresZohMatricesAndRate) {
  for (const double rate : {1000.0, 500.0}) {
    const nlohmann::json s = written(rate)["sampled"];
    EXPECT_EQ(s["rate_hz"].get<double>(), rate);
    const DiscreteStateSpace k = sampled_controller(paper_design().K, rate);
    const DiscreteStateSpace o = sampled_observer(paper_design(), rate);
    EXPECT_EQ(matrix_of(s["controller"]["Ad"]), k.Ad);
    EXPECT_EQ(matrix_of(s["controller"]["Bd"]), k.Bd);
    EXPECT_EQ(matrix_of(s["controller"]["Cd"]), paper_design().K.Cc);
    EXPECT_EQ(matrix_of(s["controller"]["Dd"]), paper_design().K.Dc);
    EXPECT_EQ(matrix_of(s["observer"]["Ad"]), o.Ad);
    EXPECT_EQ(matrix_of(s["observer"]["Bd"]).cols(), kInputs + kMeasurements);
    EXPECT_EQ(matrix_of(s["observer"]["Bd"]), o.Bd);
    EXPECT_EQ(matrix_of(s["observer"]["Ce"]).rows(), kMeasurements);
    // Sampled at another rate, the matrices differ: the section is not rate-independent.
    if (rate != 1000.0) {
      EXPECT_NE(matrix_of(s["controller"]["Ad"]), sampled_controller(paper_design().K, 1000.0).Ad);
    }
    const std::string path = write_temp("sampled_rate.yaml", gains_to_string(paper_design(), "yaml", rate));
    EXPECT_EQ(read_gains_file(path).sampled_rate_hz, rate);
  }
}

// What a foreign component computes from the file alone gives the cores' commands and estimates
// bit for bit.
TEST(SampledGains, FileMatricesReproduceTheCores) {
  const nlohmann::json s = written(1000.0)["sampled"];
  const Matrix Ak = matrix_of(s["controller"]["Ad"]), Bk = matrix_of(s["controller"]["Bd"]);
  const Matrix Ck = matrix_of(s["controller"]["Cd"]), Dk = matrix_of(s["controller"]["Dd"]);
  const Matrix Ao = matrix_of(s["observer"]["Ad"]), Bo = matrix_of(s["observer"]["Bd"]);
  ControllerCore controller(paper_design(), 1000.0, DiagnosisConfig{}, ControllerType::I);
  ObserverCore observer(paper_design(), 1000.0);
  Vector xc = Vector::Zero(Ak.rows()), sh = Vector::Zero(Ao.rows());
  for (int k = 0; k < 200; ++k) {
    ControllerInput in;
    in.y = {0.01 * std::sin(0.05 * k), 0.002 * std::cos(0.03 * k), 1e-3 * std::sin(0.1 * k), -5e-4 * k / 200.0};
    const Eigen::Map<const Eigen::Vector4d> y(in.y.data());
    ControllerOutput out;
    ASSERT_TRUE(controller.step(in, k * 1e-3, out));
    const Vector u = Ck * xc + Dk * y;
    xc = Ak * xc + Bk * y;
    EXPECT_EQ(out.u[0], u(0)) << k;
    EXPECT_EQ(out.u[1], u(1)) << k;
    ObserverOutput est;
    ASSERT_TRUE(observer.step(in.y, out.u, est));
    Vector uy(kInputs + kMeasurements);
    uy << u, y;
    sh = Ao * sh + Bo * uy;
    EXPECT_EQ(est.f_hat[0], sh(kStates)) << k;
    EXPECT_EQ(est.f_hat[1], sh(kStates + 1)) << k;
  }
}

TEST(SampledGains, TamperedOrDamagedSectionIsRefusedNamingTheField) {
  expect_refused(edited([](auto& j) { j["sampled"]["controller"]["Ad"][3][4] = j["sampled"]["controller"]["Ad"][3][4].template get<double>() * (1 + 1e-9); }),
                 "sampled.controller.Ad[3][4]", "differs from the exact ZOH");
  expect_refused(edited([](auto& j) { j["sampled"]["observer"]["Bd"][9][5] = 1.0; }), "sampled.observer.Bd[9][5]", "1");
  expect_refused(edited([](auto& j) { j["sampled"]["controller"]["Dd"][1][2] = 1e-3; }), "sampled.controller.Dd[1][2]", "0.001");
  // Another rate than the matrices': the first matrix that differs is named, with the rate.
  expect_refused(edited([](auto& j) { j["sampled"]["rate_hz"] = 999.0; }), "sampled.controller.Ad[0][0]", "at 999 Hz");
  expect_refused(edited([](auto& j) { j["sampled"]["rate_hz"] = 0.0; }), "sampled.rate_hz", "0");
  expect_refused(edited([](auto& j) { j["sampled"]["rate_hz"] = "fast"; }), "sampled.rate_hz", "fast");
  expect_refused(edited([](auto& j) { j["sampled"]["observer"]["Bd"][0].erase(5); }), "sampled.observer.Bd[0]", "must be a row of 6");
  expect_refused(edited([](auto& j) { j["sampled"]["observer"]["Ce"].erase(3); }), "sampled.observer.Ce", "3 rows");
  expect_refused(edited([](auto& j) { j["sampled"]["controller"].erase("Cd"); }), "sampled.controller.Cd", "missing");
  expect_refused(edited([](auto& j) { j.erase("sampled"); }), "sampled", "missing");
  expect_refused(edited([](auto& j) { j["sampled"].erase("rate_hz"); }), "sampled.rate_hz", "missing");
  // Not finite (YAML can say it).
  std::string yaml = gains_to_string(paper_design(), "yaml");
  const auto pos = yaml.find('[', yaml.find("Ce:", yaml.find("sampled:")));
  ASSERT_NE(pos, std::string::npos);
  yaml.replace(pos + 1, yaml.find(',', pos) - pos - 1, ".nan");
  expect_refused(yaml, "sampled.observer.Ce[0][0]", "must be finite");
}

// The tolerance is tight but not zero: an entry that differs in its last bit (another platform's
// matrix exponential) is accepted.
TEST(SampledGains, AcceptsRoundingInTheLastBit) {
  const std::string text = edited([](auto& j) {
    double& v = j["sampled"]["observer"]["Ad"][0][0].template get_ref<double&>();
    v = std::nextafter(v, 2 * v);
  });
  EXPECT_NO_THROW(read_gains_file(write_temp("sampled_ulp.json", text)));
}
