// Typed YAML fields (aftc/config/yaml_fields.hpp): present fields are read, absent ones keep
// their value, and every error is a ConfigError naming the file, the dotted field and the value.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <unistd.h>

#include "aftc/config/config_error.hpp"
#include "aftc/config/yaml_fields.hpp"

using namespace aftc;

namespace {

YamlMap parse(const std::string& yaml, const std::string& path = "") {
  return YamlMap(YAML::Load(yaml), "cfg.yaml", path);
}

/// Runs `read` and expects a ConfigError with this field and value whose message names the
/// file, the field, the value and contains `reason`.
template <class Read>
void expect_field_error(Read read, const std::string& field, const std::string& value, const std::string& reason) {
  try {
    read();
    FAIL() << "no error for " << field;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "cfg.yaml");
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_EQ(e.value(), value) << what;
    EXPECT_NE(what.find("cfg.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("'" + field + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(YamlFields, PresentFieldsAreReadAndAbsentOnesKeepTheirValue) {
  const YamlMap m = parse("x: 2.5\nn: -7\nflag: false\nname: lmi\nlist: [1, 2.5, -3]\nsub: {y: 4}\n");
  EXPECT_TRUE(m.has("x"));
  EXPECT_FALSE(m.has("absent"));
  double x = 0, absent = 9.0;
  m.read("x", x);
  m.read("absent", absent);
  EXPECT_EQ(x, 2.5);
  EXPECT_EQ(absent, 9.0);
  int n = 0, n_absent = 3;
  m.read("n", n);
  m.read("n_absent", n_absent);
  EXPECT_EQ(n, -7);
  EXPECT_EQ(n_absent, 3);
  bool flag = true;
  m.read("flag", flag);
  EXPECT_FALSE(flag);
  std::string name = "riccati";
  m.read("name", name, {"riccati", "lmi"});
  EXPECT_EQ(name, "lmi");
  double list[3] = {0, 0, 0};
  m.read_array("list", list, 3);
  EXPECT_EQ(list[0], 1.0);
  EXPECT_EQ(list[1], 2.5);
  EXPECT_EQ(list[2], -3.0);
  // A sub-mapping knows its dotted path; an absent one is empty and reads nothing.
  const YamlMap sub = m.map("sub");
  EXPECT_EQ(sub.field("y"), "sub.y");
  EXPECT_EQ(sub.file(), "cfg.yaml");
  double y = 0;
  sub.read("y", y);
  EXPECT_EQ(y, 4.0);
  const YamlMap none = m.map("nothing");
  EXPECT_FALSE(none.has("y"));
  double kept = 1.5;
  none.read("y", kept);
  EXPECT_EQ(kept, 1.5);
  EXPECT_NO_THROW(none.reject_unknown({}));
  EXPECT_EQ(m.field("x"), "x");
}

TEST(YamlFields, TypeErrorsNameTheDottedField) {
  const YamlMap inner = parse("outer:\n  inner:\n    x: abc\n    i: 2.5\n    big: 3000000000\n    b: maybe\n"
                              "    s: [1, 2]\n    inf: .inf\n    null_value:\n").map("outer").map("inner");
  double d = 1.0;
  int i = 1;
  bool b = true;
  std::string s = "kept";
  expect_field_error([&] { inner.read("x", d); }, "outer.inner.x", "abc", "must be a number");
  expect_field_error([&] { inner.read("i", i); }, "outer.inner.i", "2.5", "must be an integer");
  expect_field_error([&] { inner.read("big", i); }, "outer.inner.big", "3000000000", "integer out of range");
  expect_field_error([&] { inner.read("b", b); }, "outer.inner.b", "maybe", "must be true or false");
  expect_field_error([&] { inner.read("s", s); }, "outer.inner.s", "[1, 2]", "must be a string");
  expect_field_error([&] { inner.read("s", d); }, "outer.inner.s", "[1, 2]", "must be a number");
  expect_field_error([&] { inner.read("inf", d); }, "outer.inner.inf", ".inf", "must be finite");
  expect_field_error([&] { inner.read("null_value", d); }, "outer.inner.null_value", "null", "must be a number");
  // A failed read leaves the value alone.
  EXPECT_EQ(d, 1.0);
  EXPECT_EQ(i, 1);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "kept");
}

TEST(YamlFields, ChecksAndAllowedValuesAreEnforced) {
  const YamlMap m = parse("neg: -1\ncount: 0\nmethod: kalman\n", "design");
  double v = 5;
  expect_field_error([&] { m.read("neg", v, [](double x) { return x > 0; }, "must be > 0"); }, "design.neg", "-1",
                     "must be > 0");
  expect_field_error([&] { m.read("neg", v, [](double x) { return x > 0; }); }, "design.neg", "-1", "out of range");
  int n = 5;
  expect_field_error([&] { m.read("count", n, [](int x) { return x >= 1; }, "must be >= 1"); }, "design.count", "0",
                     "must be >= 1");
  std::string method = "riccati";
  expect_field_error([&] { m.read("method", method, {"riccati", "lmi"}); }, "design.method", "kalman",
                     "must be one of: lmi, riccati");
  EXPECT_EQ(v, 5.0);
  EXPECT_EQ(n, 5);
  EXPECT_EQ(method, "riccati");
  // Any string is accepted without an allowed set.
  m.read("method", method);
  EXPECT_EQ(method, "kalman");
}

TEST(YamlFields, ArraysNeedTheirLengthAndNameTheBadItem) {
  const YamlMap m = parse("short: [1, 2]\nscalar: 3\nbad: [1, x, 3]\nnegative: [1, 2, -3]\nnan: [1, .nan, 3]\n", "k");
  double v[3] = {7, 8, 9};
  expect_field_error([&] { m.read_array("short", v, 3); }, "k.short", "[1, 2]", "must be a list of 3 numbers");
  expect_field_error([&] { m.read_array("scalar", v, 3); }, "k.scalar", "3", "must be a list of 3 numbers");
  expect_field_error([&] { m.read_array("bad", v, 3); }, "k.bad[1]", "x", "must be a number");
  expect_field_error([&] { m.read_array("nan", v, 3); }, "k.nan[1]", ".nan", "must be finite");
  expect_field_error([&] { m.read_array("negative", v, 3, [](double x) { return x > 0; }, "must be > 0"); },
                     "k.negative[2]", "-3", "must be > 0");
  // All or nothing: the items before the bad one were not stored either.
  EXPECT_EQ(v[0], 7.0);
  EXPECT_EQ(v[1], 8.0);
  EXPECT_EQ(v[2], 9.0);
}

TEST(YamlFields, UnknownKeysAndNonMappingsAreRefused) {
  const YamlMap m = parse("a: 1\nb: 2\ntypo: 3\nlist: [1, 2]\n", "vehicle");
  expect_field_error([&] { m.reject_unknown({"a", "b", "list"}); }, "vehicle.typo", "",
                     "unknown field (known: a, b, list)");
  EXPECT_NO_THROW(m.reject_unknown({"a", "b", "list", "typo"}));
  expect_field_error([&] { m.map("list"); }, "vehicle.list", "[1, 2]", "must be a mapping");
  expect_field_error([&] { m.map("a"); }, "vehicle.a", "1", "must be a mapping");
  expect_field_error([&] { parse("[1, 2]\n"); }, "<root>", "[1, 2]", "must be a mapping");
  // An empty document is an empty mapping.
  EXPECT_FALSE(parse("").has("a"));
  // fail() names the field under the map's path.
  expect_field_error([&] { m.fail("a", "1", "custom reason"); }, "vehicle.a", "1", "custom reason");
}

TEST(YamlFields, YamlTextOfNodes) {
  EXPECT_EQ(yaml_text(YAML::Node()), "null");
  EXPECT_EQ(yaml_text(YAML::Load("~")), "null");
  EXPECT_EQ(yaml_text(YAML::Load("12.50")), "12.50");  // the text as written
  EXPECT_EQ(yaml_text(YAML::Load("[1, 2]")), "[1, 2]");
  EXPECT_EQ(yaml_text(YAML::Load("{a: 1}")), "{a: 1}");
}

TEST(YamlFields, LoadYamlFileNamesTheFile) {
  const std::string good = write_temp("yaml_fields_good.yaml", "a: 1\n");
  EXPECT_EQ(load_yaml_file(good)["a"].as<int>(), 1);
  const std::string missing = testing::TempDir() + "/no_such_dir/none.yaml";
  try {
    load_yaml_file(missing);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "<file>");
    EXPECT_EQ(e.file(), missing);
    EXPECT_NE(std::string(e.what()).find("cannot open file"), std::string::npos) << e.what();
  }
  const std::string malformed = write_temp("yaml_fields_malformed.yaml", "a: [1, 2\n");
  try {
    load_yaml_file(malformed);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "<file>");
    EXPECT_NE(std::string(e.what()).find(malformed), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos) << e.what();
  }
}

// yaml_text() asks for flow style (YAML::Flow) so that a value fits on the one line of an error
// message, but a node written in block style keeps its style: "vehicle:\n  - 1\n  - 2" gives
// the message "...: field 'vehicle' = - 1\n- 2: must be a mapping", split over two lines.
// Enable when yaml_text() emits block-style nodes on one line too.
TEST(YamlFields, BlockStyleValuesAreShownOnOneLine) {
  EXPECT_EQ(yaml_text(YAML::Load("- 1\n- 2\n")), "[1, 2]");
  EXPECT_EQ(yaml_text(YAML::Load("a: 1\nb: 2\n")), "{a: 1, b: 2}");
  try {
    parse("vehicle:\n  - 1\n  - 2\n").map("vehicle");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}
