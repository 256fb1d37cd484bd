#include "aftc/sim/mat_recording.hpp"

#include <matio.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <utility>

#include "aftc/sim/record_columns.hpp"

namespace aftc {
namespace {

constexpr std::size_t kMaxIdentifier = 63;  // MATLAB's namelengthmax

struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarFree>;
using Fields = std::vector<std::pair<std::string, Var>>;

Var checked(matvar_t* v, const std::string& name) {
  if (v == nullptr) throw std::runtime_error("cannot create the MAT variable " + name);
  return Var(v);
}

/// A rows x 1 column (or 1 x 1 scalar) of class `cls` copied from `data`.
Var make_numeric(const std::string& name, matio_classes cls, matio_types type, std::size_t rows, const void* data,
                 int flags = 0) {
  std::size_t dims[2] = {rows, 1};
  return checked(Mat_VarCreate(name.c_str(), cls, type, 2, dims, const_cast<void*>(data), flags), name);
}

Var make_double(const std::string& name, double v) { return make_numeric(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 1, &v); }

/// UTF-8 text as UTF-16 code units (a byte that does not decode becomes U+FFFD).
std::vector<mat_uint16_t> to_utf16(const std::string& text) {
  std::vector<mat_uint16_t> out;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xE ? 2 : (b >> 3) == 0x1E ? 3 : -1;
    char32_t cp = extra == 0 ? b : extra == 1 ? b & 0x1F : extra == 2 ? b & 0x0F : b & 0x07;
    bool ok = extra >= 0 && i + static_cast<std::size_t>(extra) < text.size();
    for (int k = 1; ok && k <= extra; ++k) {
      const auto c = static_cast<unsigned char>(text[i + k]);
      ok = (c >> 6) == 0x2;
      cp = (cp << 6) | (c & 0x3F);
    }
    if (!ok || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    if (cp >= 0x10000) {
      out.push_back(static_cast<mat_uint16_t>(0xD800 + ((cp - 0x10000) >> 10)));
      out.push_back(static_cast<mat_uint16_t>(0xDC00 + ((cp - 0x10000) & 0x3FF)));
    } else {
      out.push_back(static_cast<mat_uint16_t>(cp));
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

/// A char row, stored as UTF-16 as MATLAB keeps its text (Octave cannot read compressed UTF-8
/// text that is not ASCII).
Var make_string(const std::string& name, const std::string& text) {
  std::vector<mat_uint16_t> units = to_utf16(text);
  std::size_t dims[2] = {1, units.size()};
  return checked(Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UINT16, 2, dims, units.empty() ? nullptr : units.data(), 0),
                 name);
}

/// Puts `value` into field `field` of struct `s` (which has that field), owned by `s` from here on.
void set_field(matvar_t* s, const std::string& field, Var value) {
  Var old(Mat_VarSetStructFieldByName(s, field.c_str(), 0, value.get()));
  value.release();
}

Var make_struct(const std::string& name, Fields fields) {
  std::vector<const char*> names;
  for (const auto& f : fields) names.push_back(f.first.c_str());
  std::size_t dims[2] = {1, 1};
  Var s = checked(Mat_VarCreateStruct(name.c_str(), 2, dims, names.empty() ? nullptr : names.data(),
                                      static_cast<unsigned>(names.size())),
                  name);
  for (auto& [field, value] : fields) set_field(s.get(), field, std::move(value));
  return s;
}

Var make_cell(const std::string& name, std::vector<Var> items) {
  std::size_t dims[2] = {1, items.size()};
  Var c = checked(Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), name);
  for (std::size_t i = 0; i < items.size(); ++i) {
    Var old(Mat_VarSetCell(c.get(), static_cast<int>(i), items[i].get()));
    items[i].release();
  }
  return c;
}

Var make_strings(const std::string& name, const std::vector<std::string>& texts) {
  std::vector<Var> items;
  for (const auto& t : texts) items.push_back(make_string("", t));
  return make_cell(name, std::move(items));
}

/// A JSON value as MATLAB data: numbers double (NaN for NaN), booleans logical, strings char,
/// objects structs (keys as identifiers), arrays of numbers rows, other arrays cells.
Var from_json(const std::string& name, const nlohmann::ordered_json& j) {
  if (j.is_boolean()) {
    const unsigned char b = j.get<bool>() ? 1 : 0;
    return make_numeric(name, MAT_C_UINT8, MAT_T_UINT8, 1, &b, MAT_F_LOGICAL);
  }
  if (j.is_number()) return make_double(name, j.get<double>());
  if (j.is_string()) return make_string(name, j.get<std::string>());
  if (j.is_null()) return make_double(name, std::numeric_limits<double>::quiet_NaN());
  if (j.is_object()) {
    Fields fields;
    std::set<std::string> taken;
    for (const auto& [key, value] : j.items()) {
      std::string field = matlab_identifier(key);
      for (int k = 2; taken.count(field) != 0; ++k) field = matlab_identifier(key) + "_" + std::to_string(k);
      taken.insert(field);
      fields.emplace_back(field, from_json(field, value));
    }
    return make_struct(name, std::move(fields));
  }
  const bool numbers = std::all_of(j.begin(), j.end(), [](const auto& v) { return v.is_number(); });
  if (numbers && !j.empty()) {
    std::vector<double> v;
    for (const auto& x : j) v.push_back(x.get<double>());
    std::size_t dims[2] = {1, v.size()};
    return checked(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.data(), 0), name);
  }
  std::vector<Var> items;
  for (const auto& x : j) items.push_back(from_json("", x));
  return make_cell(name, std::move(items));
}

/// One recorded column of a case as a column vector of the column's class.
Var column_var(const RecordColumn& col, const std::vector<SimRecord>& records) {
  const std::string name(col.name);
  const std::size_t n = records.size();
  if (col.kind == ColumnKind::Real) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = col.real(records[i]);
    return make_numeric(name, MAT_C_DOUBLE, MAT_T_DOUBLE, n, n ? v.data() : nullptr);
  }
  if (col.kind == ColumnKind::Flag) {
    std::vector<unsigned char> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = col.integer(records[i]) != 0 ? 1 : 0;
    return make_numeric(name, MAT_C_UINT8, MAT_T_UINT8, n, n ? v.data() : nullptr, MAT_F_LOGICAL);
  }
  std::vector<mat_int64_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = col.integer(records[i]);
  return make_numeric(name, MAT_C_INT64, MAT_T_INT64, n, n ? v.data() : nullptr);
}

/// The case's entry of report.json, with its transport figures (a run over DDS) as "transport".
nlohmann::ordered_json case_report(const nlohmann::ordered_json& report, std::size_t i, const std::string& name) {
  nlohmann::ordered_json entry = report.at("cases").at(i);
  if (report.contains("transport") && report["transport"].contains("cases")) {
    for (const auto& t : report["transport"]["cases"]) {
      if (t.value("case", std::string()) == name) entry["transport"] = t;
    }
  }
  return entry;
}

Var case_var(const std::string& variable, const CaseResult& c, const nlohmann::ordered_json& report, std::size_t i) {
  Fields fields;
  fields.emplace_back("name", make_string("name", c.sim_case.name));
  Fields units;
  std::vector<std::string> names;
  for (const RecordColumn& col : kRecordColumns) {
    fields.emplace_back(std::string(col.name), column_var(col, c.records));
    units.emplace_back(std::string(col.name), make_string(std::string(col.name), std::string(col.unit)));
    names.emplace_back(col.name);
  }
  fields.emplace_back("columns", make_strings("columns", names));
  fields.emplace_back("units", make_struct("units", std::move(units)));
  fields.emplace_back("report", from_json("report", case_report(report, i, c.sim_case.name)));
  return make_struct(variable, std::move(fields));
}

Var run_var(const nlohmann::ordered_json& report, const std::vector<CaseResult>& cases,
            const std::vector<std::string>& variables) {
  nlohmann::ordered_json run = report;
  run.erase("cases");
  Var base = from_json(kMatRunVariable, run);
  std::vector<std::string> names;
  for (const auto& c : cases) names.push_back(c.sim_case.name);
  Fields extra;
  extra.emplace_back("cases", make_strings("cases", variables));
  extra.emplace_back("case_names", make_strings("case_names", names));
  for (auto& [field, value] : extra) {
    if (Mat_VarAddStructField(base.get(), field.c_str()) != 0) {
      throw std::runtime_error("cannot add the MAT field " + std::string(kMatRunVariable) + "." + field);
    }
    set_field(base.get(), field, std::move(value));
  }
  return base;
}

const std::set<std::string>& matlab_keywords() {
  static const std::set<std::string> k = {"break", "case", "catch", "classdef", "continue", "else", "elseif",
                                          "end", "for", "function", "global", "if", "otherwise", "parfor",
                                          "persistent", "return", "spmd", "switch", "try", "while"};
  return k;
}

}  // namespace

const std::vector<std::string> kRecordingFormatNames = {"csv", "mat", "both"};

RecordingFormat parse_recording_format(const std::string& text) {
  if (text == "csv") return RecordingFormat::Csv;
  if (text == "mat") return RecordingFormat::Mat;
  if (text == "both") return RecordingFormat::Both;
  throw std::invalid_argument("unknown recording format '" + text + "' (expected csv, mat or both)");
}

std::string matlab_identifier(std::string_view text) {
  std::string id;
  for (const char ch : text) {
    const auto b = static_cast<unsigned char>(ch);
    if ((b & 0xC0) == 0x80) continue;  // the rest of a UTF-8 character: one '_' for all of it
    id += (b < 0x80 && std::isalnum(b)) || ch == '_' ? ch : '_';
  }
  if (matlab_keywords().count(id) != 0) {
    id[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(id[0])));
    id = "x" + id;
  } else if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) {
    id = "x" + id;
  }
  return id.substr(0, kMaxIdentifier);
}

std::vector<std::string> mat_case_variables(const std::vector<CaseResult>& cases) {
  std::vector<std::string> out;
  std::set<std::string> taken = {kMatRunVariable};
  for (const auto& c : cases) {
    const std::string base = matlab_identifier(c.sim_case.name);
    std::string v = base;
    for (int k = 2; taken.count(v) != 0; ++k) {
      const std::string suffix = "_" + std::to_string(k);
      v = base.substr(0, kMaxIdentifier - suffix.size()) + suffix;
    }
    taken.insert(v);
    out.push_back(v);
  }
  return out;
}

void annotate_recordings(nlohmann::ordered_json& report, RecordingFormat format, const std::vector<CaseResult>& cases) {
  const std::vector<std::string> variables = mat_case_variables(cases);
  auto& entries = report.at("cases");
  for (std::size_t i = 0; i < entries.size() && i < variables.size(); ++i) {
    if (!writes_csv(format)) entries[i].erase("csv");
    if (writes_mat(format)) entries[i]["mat_variable"] = variables[i];
  }
  if (writes_mat(format)) report["mat"] = kMatFileName;
}

MatWriteResult write_run_mat(const std::string& path, const nlohmann::ordered_json& report,
                             const std::vector<CaseResult>& cases, const MatWriteOptions& options) {
  if (report.at("cases").size() != cases.size()) {
    throw std::invalid_argument("write_run_mat: the report has " + std::to_string(report.at("cases").size()) +
                                " cases, the recordings " + std::to_string(cases.size()));
  }
  MatWriteResult result;
  for (const auto& c : cases) {
    result.column_bytes = std::max(result.column_bytes, c.records.size() * kRecordColumnCount * sizeof(double));
  }
  result.mat73 = result.column_bytes > options.mat5_limit_bytes;
  const std::vector<std::string> variables = mat_case_variables(cases);
  std::vector<Var> vars;
  for (std::size_t i = 0; i < cases.size(); ++i) vars.push_back(case_var(variables[i], cases[i], report, i));
  vars.push_back(run_var(report, cases, variables));

  const std::string tmp = path + ".tmp";
  std::remove(tmp.c_str());
  mat_t* mat = Mat_CreateVer(tmp.c_str(), nullptr, result.mat73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
  if (mat == nullptr) throw std::runtime_error("cannot write " + tmp);
  bool ok = true;
  for (auto& v : vars) ok = ok && Mat_VarWrite(mat, v.get(), MAT_COMPRESSION_ZLIB) == 0;
  ok = Mat_Close(mat) == 0 && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("write failed: " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
  return result;
}

}  // namespace aftc
