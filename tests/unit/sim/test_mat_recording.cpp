// The MAT recording (aftc/sim/mat_recording.hpp) and the column table both recordings share
// (aftc/sim/record_columns.hpp): every column's value is the CSV's, a written file read back with
// matio holds every column, unit and report figure, names are valid MATLAB identifiers, and a
// failed write leaves the previous file.
#include <gtest/gtest.h>
#include <matio.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "aftc/sim/mat_recording.hpp"
#include "aftc/sim/record_columns.hpp"
#include "aftc/sim/run_report.hpp"
#include "csv_fields.hpp"

using namespace aftc;
namespace fs = std::filesystem;

namespace {

std::string temp_dir(const std::string& name) {
  const std::string d = testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Record k with every field distinct from every other (a column reading the wrong field differs).
SimRecord distinct_record(int k) {
  SimRecord r;
  double v = 1.0 + 0.125 * k;
  auto next = [&v] { return v += 1.0; };
  r.t = 0.001 * k;
  r.road_f = next();
  r.road_r = next();
  for (double& y : r.y) y = next();
  for (double& x : r.truth.x) x = next();
  for (double* p : {&r.truth.zs_ddot, &r.truth.phi_ddot, &r.truth.defl_f, &r.truth.defl_r, &r.truth.tire_load_f,
                    &r.truth.tire_load_r, &r.truth.force[0], &r.truth.force[1], &r.u[0], &r.u[1], &r.uN[0], &r.uN[1],
                    &r.uC[0], &r.uC[1], &r.f_true[0], &r.f_true[1], &r.f_hat[0], &r.f_hat[1]}) {
    *p = -next();
  }
  r.detected = k % 2 == 0;
  r.compensation_on = k % 3 == 0;
  r.estimate_valid = k % 5 != 0;
  r.estimate_age = 7 + k;
  r.command_late = k % 7 == 1;
  r.command_missing = k % 4 == 1;
  r.isolation[0] = {IsolatedKind::Loss, next(), 0.0, -1.0};
  r.isolation[1] = {IsolatedKind::Stuck, 1.0, next(), -1.0};
  r.reconfigured = {next(), next()};
  r.stamp_ns = 9007199254740993LL + k;  // above 2^53: int64 keeps it exact
  return r;
}

CaseResult made_up_case(const std::string& name, int samples) {
  CaseResult c;
  c.sim_case = {name, ControllerType::II, true, CompensationMode::Auto};
  for (int k = 0; k < samples; ++k) c.records.push_back(distinct_record(k));
  return c;
}

nlohmann::ordered_json made_up_report(const std::vector<CaseResult>& cases) {
  nlohmann::ordered_json j;
  j["scenario"] = "made-up";
  j["rate_hz"] = 1000.0;
  j["design"] = {{"gamma", 15.5}, {"observer_method", "riccati"}};
  j["cases"] = nlohmann::ordered_json::array();
  double x = 0.1;
  for (const auto& c : cases) {
    j["cases"].push_back({{"name", c.sim_case.name},
                          {"status", "ok"},
                          {"samples", c.records.size()},
                          {"rms", {{"zs_ddot", x += 0.25}, {"u_f", 1.0 / 3.0}}},
                          {"detection_delay_s", std::nan("")},
                          {"reconfigure", true},
                          {"csv", c.sim_case.name + ".csv"}});
  }
  j["transport"] = {{"timing", "lockstep"}, {"cases", {{{"case", cases.front().sim_case.name}, {"samples", 4}}}}};
  return j;
}

struct MatClose {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

std::string text(matvar_t* v) {
  EXPECT_NE(v, nullptr);
  if (v == nullptr || v->class_type != MAT_C_CHAR) return "<not a string>";
  if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {  // MATLAB 7.3 keeps UTF-16
    std::string ascii;
    for (std::size_t i = 0; i < v->nbytes / 2; ++i) ascii += static_cast<char>(static_cast<const mat_uint16_t*>(v->data)[i]);
    return ascii;
  }
  return std::string(static_cast<const char*>(v->data), v->nbytes);
}

double number(matvar_t* v) {
  EXPECT_NE(v, nullptr);
  if (v == nullptr || v->class_type != MAT_C_DOUBLE) return -12345.0;
  return *static_cast<const double*>(v->data);
}

matvar_t* field(matvar_t* s, const char* name) {
  matvar_t* f = s == nullptr ? nullptr : Mat_VarGetStructFieldByName(s, name, 0);
  EXPECT_NE(f, nullptr) << "no field " << name;
  return f;
}

/// Every column of the case struct `v` against the records, exactly, in its class.
void expect_columns(matvar_t* v, const std::vector<SimRecord>& records) {
  for (const RecordColumn& col : kRecordColumns) {
    matvar_t* f = field(v, std::string(col.name).c_str());
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(f->rank, 2);
    EXPECT_EQ(f->dims[0], records.size()) << col.name;
    EXPECT_EQ(f->dims[1], 1u) << col.name;
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (col.kind == ColumnKind::Real) {
        ASSERT_EQ(f->class_type, MAT_C_DOUBLE) << col.name;
        EXPECT_EQ(static_cast<const double*>(f->data)[i], col.real(records[i])) << col.name << " row " << i;
      } else if (col.kind == ColumnKind::Flag) {
        ASSERT_EQ(f->class_type, MAT_C_UINT8) << col.name;
        EXPECT_TRUE(f->isLogical) << col.name;
        EXPECT_EQ(static_cast<const unsigned char*>(f->data)[i], col.integer(records[i])) << col.name;
      } else {
        ASSERT_EQ(f->class_type, MAT_C_INT64) << col.name;
        EXPECT_EQ(static_cast<const mat_int64_t*>(f->data)[i], col.integer(records[i])) << col.name;
      }
    }
    EXPECT_EQ(text(field(field(v, "units"), std::string(col.name).c_str())), std::string(col.unit));
  }
}

}  // namespace

TEST(RecordColumns, AreTheCsvColumnsWithTheCsvValues) {
  const std::vector<std::string> header = split_fields(csv_header());
  ASSERT_EQ(header.size(), kRecordColumns.size());
  for (int k = 0; k < 3; ++k) {
    const SimRecord r = distinct_record(k);
    const std::vector<std::string> values = split_fields(csv_line(r));
    ASSERT_EQ(values.size(), kRecordColumns.size());
    for (std::size_t c = 0; c < kRecordColumns.size(); ++c) {
      const RecordColumn& col = kRecordColumns[c];
      EXPECT_EQ(header[c], col.name);
      EXPECT_FALSE(col.unit.empty()) << col.name;
      if (col.kind == ColumnKind::Real) {
        const double v = col.real(r);
        EXPECT_NEAR(std::stod(values[c]), v, 1e-8 * std::abs(v) + 1e-12) << col.name;
      } else {
        EXPECT_EQ(std::stoll(values[c]), col.integer(r)) << col.name;
        if (col.kind == ColumnKind::Flag) {
          EXPECT_TRUE(col.integer(r) == 0 || col.integer(r) == 1) << col.name;
        }
      }
    }
  }
}

TEST(MatRecording, NamesAreValidMatlabIdentifiers) {
  EXPECT_EQ(matlab_identifier("II_fault"), "II_fault");
  EXPECT_EQ(matlab_identifier("1 fault-front"), "x1_fault_front");
  EXPECT_EQ(matlab_identifier("_x"), "x_x");
  EXPECT_EQ(matlab_identifier("f\xc3\xbcr"), "f_r");  // one '_' for the two bytes of U+00FC
  EXPECT_EQ(matlab_identifier(""), "x");
  EXPECT_EQ(matlab_identifier("end"), "xEnd");
  EXPECT_EQ(matlab_identifier("function"), "xFunction");
  EXPECT_EQ(matlab_identifier(std::string(80, 'a')), std::string(63, 'a'));
  std::vector<CaseResult> cases;
  for (const char* n : {"a b", "a_b", "a.b", "aftc_run", "ok"}) cases.push_back(made_up_case(n, 0));
  EXPECT_EQ(mat_case_variables(cases), (std::vector<std::string>{"a_b", "a_b_2", "a_b_3", "aftc_run_2", "ok"}));
}

TEST(MatRecording, FormatsAndReportAnnotations) {
  EXPECT_EQ(parse_recording_format("csv"), RecordingFormat::Csv);
  EXPECT_EQ(parse_recording_format("mat"), RecordingFormat::Mat);
  EXPECT_EQ(parse_recording_format("both"), RecordingFormat::Both);
  EXPECT_THROW(parse_recording_format("xml"), std::invalid_argument);
  const std::vector<CaseResult> cases = {made_up_case("I fault", 1)};
  auto csv = made_up_report(cases);
  annotate_recordings(csv, RecordingFormat::Csv, cases);
  EXPECT_EQ(csv["cases"][0]["csv"], "I fault.csv");
  EXPECT_FALSE(csv["cases"][0].contains("mat_variable"));
  EXPECT_FALSE(csv.contains("mat"));
  auto mat = made_up_report(cases);
  annotate_recordings(mat, RecordingFormat::Mat, cases);
  EXPECT_FALSE(mat["cases"][0].contains("csv"));
  EXPECT_EQ(mat["cases"][0]["mat_variable"], "I_fault");
  EXPECT_EQ(mat["mat"], kMatFileName);
  auto both = made_up_report(cases);
  annotate_recordings(both, RecordingFormat::Both, cases);
  EXPECT_TRUE(both["cases"][0].contains("csv"));
  EXPECT_EQ(both["cases"][0]["mat_variable"], "I_fault");
}

TEST(MatRecording, WrittenFileReadsBackWithEveryColumnUnitAndFigure) {
  const std::string dir = temp_dir("mat_readback");
  const std::vector<CaseResult> cases = {made_up_case("I fault", 5), made_up_case("empty", 0)};
  const auto report = made_up_report(cases);
  const std::string path = dir + "/run.mat";
  const MatWriteResult w = write_run_mat(path, report, cases);
  EXPECT_FALSE(w.mat73);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  std::unique_ptr<mat_t, MatClose> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat.get()), MAT_FT_MAT5);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string variable = i == 0 ? "I_fault" : "empty";
    std::unique_ptr<matvar_t, VarFree> v(Mat_VarRead(mat.get(), variable.c_str()));
    ASSERT_NE(v, nullptr) << variable;
    EXPECT_EQ(text(field(v.get(), "name")), cases[i].sim_case.name);
    expect_columns(v.get(), cases[i].records);
    matvar_t* columns = field(v.get(), "columns");
    ASSERT_EQ(columns->class_type, MAT_C_CELL);
    ASSERT_EQ(columns->dims[1], kRecordColumnCount);
    EXPECT_EQ(text(Mat_VarGetCell(columns, 15)), "zs_ddot");
    matvar_t* rep = field(v.get(), "report");
    EXPECT_EQ(number(field(field(rep, "rms"), "zs_ddot")), report["cases"][i]["rms"]["zs_ddot"].get<double>());
    EXPECT_EQ(number(field(field(rep, "rms"), "u_f")), 1.0 / 3.0);
    EXPECT_TRUE(std::isnan(number(field(rep, "detection_delay_s"))));
    EXPECT_EQ(number(field(rep, "samples")), static_cast<double>(cases[i].records.size()));
    EXPECT_EQ(text(field(rep, "status")), "ok");
    matvar_t* reconfigure = field(rep, "reconfigure");
    EXPECT_TRUE(reconfigure->isLogical);
    EXPECT_EQ(*static_cast<const unsigned char*>(reconfigure->data), 1);
    // The transport figures of a run over DDS, for the case they belong to.
    if (i == 0) {
      EXPECT_EQ(number(field(field(rep, "transport"), "samples")), 4.0);
    } else {
      EXPECT_EQ(Mat_VarGetStructFieldByName(rep, "transport", 0), nullptr);
    }
  }
  std::unique_ptr<matvar_t, VarFree> run(Mat_VarRead(mat.get(), kMatRunVariable));
  ASSERT_NE(run, nullptr);
  EXPECT_EQ(text(field(run.get(), "scenario")), "made-up");
  EXPECT_EQ(number(field(field(run.get(), "design"), "gamma")), 15.5);
  EXPECT_EQ(Mat_VarGetStructFieldByName(run.get(), "cases", 0)->class_type, MAT_C_CELL);
  EXPECT_EQ(text(Mat_VarGetCell(field(run.get(), "cases"), 0)), "I_fault");
  EXPECT_EQ(text(Mat_VarGetCell(field(run.get(), "case_names"), 0)), "I fault");
}

TEST(MatRecording, TextIsUtf16AsMatlabKeepsIt) {
  const std::string dir = temp_dir("mat_utf16");
  // U+00FC, U+2192, U+1F697 (a surrogate pair) and a byte that is not UTF-8.
  const std::vector<CaseResult> cases = {made_up_case("f\xc3\xbc \xe2\x86\x92 \xf0\x9f\x9a\x97 \xff", 1)};
  write_run_mat(dir + "/run.mat", made_up_report(cases), cases);
  std::unique_ptr<mat_t, MatClose> mat(Mat_Open((dir + "/run.mat").c_str(), MAT_ACC_RDONLY));
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(mat_case_variables(cases)[0], "f_______");
  std::unique_ptr<matvar_t, VarFree> v(Mat_VarRead(mat.get(), "f_______"));
  ASSERT_NE(v, nullptr);
  matvar_t* name = field(v.get(), "name");
  ASSERT_EQ(name->class_type, MAT_C_CHAR);
  const std::vector<mat_uint16_t> expected = {'f', 0xFC, ' ', 0x2192, ' ', 0xD83D, 0xDE97, ' ', 0xFFFD};
  ASSERT_EQ(name->dims[1], expected.size());
  const auto* units = static_cast<const mat_uint16_t*>(name->data);
  EXPECT_EQ(std::vector<mat_uint16_t>(units, units + expected.size()), expected);
}

TEST(MatRecording, LargeCasesAreWrittenAsMatlab73) {
  const std::string dir = temp_dir("mat73");
  const std::vector<CaseResult> cases = {made_up_case("big", 20), made_up_case("empty", 0)};
  MatWriteOptions options;
  options.mat5_limit_bytes = 1000;  // 20 samples x 48 columns x 8 bytes exceed it
  const MatWriteResult w = write_run_mat(dir + "/run.mat", made_up_report(cases), cases, options);
  EXPECT_TRUE(w.mat73);
  EXPECT_EQ(w.column_bytes, 20 * kRecordColumnCount * sizeof(double));
  std::unique_ptr<mat_t, MatClose> mat(Mat_Open((dir + "/run.mat").c_str(), MAT_ACC_RDONLY));
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat.get()), MAT_FT_MAT73);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::unique_ptr<matvar_t, VarFree> v(Mat_VarRead(mat.get(), cases[i].sim_case.name.c_str()));
    ASSERT_NE(v, nullptr);
    expect_columns(v.get(), cases[i].records);
    EXPECT_EQ(number(field(field(field(v.get(), "report"), "rms"), "u_f")), 1.0 / 3.0);
  }
}

TEST(MatRecording, AFailedWriteLeavesThePreviousFile) {
  const std::string dir = temp_dir("mat_failed");
  const std::string path = dir + "/run.mat";
  const std::vector<CaseResult> cases = {made_up_case("a", 3)};
  write_run_mat(path, made_up_report(cases), cases);
  const auto before = fs::file_size(path);
  // The temporary file cannot be made (a non-empty directory is in its place).
  fs::create_directories(path + ".tmp/blocked");
  const std::vector<CaseResult> more = {made_up_case("a", 30), made_up_case("b", 30)};
  try {
    write_run_mat(path, made_up_report(more), more);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".tmp"), std::string::npos) << e.what();
  }
  EXPECT_EQ(fs::file_size(path), before);
  std::unique_ptr<mat_t, MatClose> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  ASSERT_NE(mat, nullptr);
  std::unique_ptr<matvar_t, VarFree> v(Mat_VarRead(mat.get(), "a"));
  ASSERT_NE(v, nullptr);
  expect_columns(v.get(), cases[0].records);
  // A report that does not match the cases is refused before anything is written.
  EXPECT_THROW(write_run_mat(dir + "/other.mat", made_up_report(cases), more), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir + "/other.mat"));
}
