#include <gtest/gtest.h>

#include "wos/core/yaml_reader.hpp"

using namespace wos;

namespace {
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}
}  // namespace

TEST(YamlReader, ReadsTypedFields) {
  YamlMap m(parseYaml("a: 1.5\nb: [1, 2]\nc: {d: x}\nn: 3\n", "f.yaml"), "f.yaml", "");
  EXPECT_DOUBLE_EQ(m.number("a"), 1.5);
  EXPECT_EQ(m.vec2("b"), Vec2(1, 2));
  EXPECT_EQ(m.map("c").string("d"), "x");
  EXPECT_EQ(m.integer("n"), 3);
  EXPECT_DOUBLE_EQ(m.number("absent", 7.0), 7.0);
  EXPECT_NO_THROW(m.finish());
}

TEST(YamlReader, ErrorsNameFileFieldAndValue) {
  const auto node = parseYaml("a: .nan\nb: hello\nc: [1]\nd: .inf\nx: {y: 1, z: 2}\n", "f.yaml");
  EXPECT_EQ(errorOf([&] { YamlMap(node, "f.yaml", "").number("a"); }),
            "f.yaml: a: NaN is not allowed (got '.nan')");
  EXPECT_EQ(errorOf([&] { YamlMap(node, "f.yaml", "").number("b"); }),
            "f.yaml: b: expected a number (got 'hello')");
  EXPECT_EQ(errorOf([&] { YamlMap(node, "f.yaml", "").vec2("c"); }),
            "f.yaml: c: expected a list of 2 numbers (got <sequence of 1>)");
  EXPECT_EQ(errorOf([&] { YamlMap(node, "f.yaml", "").number("d"); }),
            "f.yaml: d: infinity is not allowed (got '.inf')");
  EXPECT_EQ(errorOf([&] { YamlMap(node, "f.yaml", "").number("missing"); }),
            "f.yaml: missing: missing required field");
  EXPECT_EQ(errorOf([&] {
              YamlMap m(node, "f.yaml", "");
              YamlMap x = m.map("x");
              x.number("y");
              x.finish();
            }),
            "f.yaml: x.z: unknown field");
  EXPECT_EQ(errorOf([&] { YamlMap(node, "f.yaml", "").integer("c"); }),
            "f.yaml: c: expected a number (got <sequence of 1>)");
}

TEST(YamlReader, SyntaxErrorNamesLine) {
  const std::string msg = errorOf([] { parseYaml("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml: YAML syntax error at line"), std::string::npos) << msg;
}

TEST(YamlReader, MissingFileIsAnInputError) {
  EXPECT_EQ(errorOf([] { readTextFile("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: cannot open file");
}

TEST(YamlReader, KeysArePlainNamesGivenOnce) {
  EXPECT_EQ(errorOf([] { YamlMap(parseYaml("a: 1\nb: 2\na: 3\n", "f.yaml"), "f.yaml", ""); }),
            "f.yaml: a: duplicate key (given more than once)");
  EXPECT_EQ(errorOf([] { YamlMap(parseYaml("? [1, 2]\n: x\n", "f.yaml"), "f.yaml", "p"); }),
            "f.yaml: p: a key must be a plain name (got <sequence of 2>)");
}

TEST(YamlReader, AMisspeltKeyIsNamedBeforeTheMissingOne) {
  const auto node = parseYaml("name: x\npatchez: []\nfrictoin: 1\n", "f.yaml");
  EXPECT_EQ(errorOf([&] {
              YamlMap m(node, "f.yaml", "");
              m.string("name");
              m.number("patches");
            }),
            "f.yaml: patchez: unknown field (did you mean 'patches'?)");
  EXPECT_EQ(errorOf([&] {
              YamlMap m(node, "f.yaml", "");
              m.string("name");
              m.has("patchez");
              m.optionalNumber("friction");
              m.finish();
            }),
            "f.yaml: frictoin: unknown field (did you mean 'friction'?)");
  // Far from every known key: no suggestion.
  EXPECT_EQ(errorOf([&] { YamlMap(node, "f.yaml", "").number("height"); }),
            "f.yaml: height: missing required field");
}
