// The one JSON entry (io::parse_json) refuses a key repeated in one object, wherever it is,
// and names its line, column and path; keys that only look alike, or sit in different
// objects, or inside strings, are not duplicates. Positions are counted by hand from the
// literals below (1-based, bytes).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "imualign/core/errors.hpp"
#include "imualign/io/json.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {
std::string error_of(const std::string& text) {
  try {
    (void)io::parse_json(text, "f.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(JsonDuplicates, RefusedWithLineColumnAndPath) {
  EXPECT_EQ(error_of(R"({"a": 1, "a": 2})"),
            "f.json:1:10: duplicate key 'a' (first at line 1, column 2): a key may appear only once in an object");
  EXPECT_THAT(error_of("{\"s\": [{\"x\": 1},\n {\"x\": 1, \"y\": 2, \"x\": 3}]}"),
              HasSubstr("f.json:2:19: duplicate key 's[1].x' (first at line 2, column 3)"));
  EXPECT_THAT(error_of(R"({"a": {"b": {"c": 1, "c": 1}}})"), HasSubstr(":1:22: duplicate key 'a.b.c'"));
  EXPECT_THAT(error_of(R"([{"k": 1}, [{"k": 1, "k": 2}]])"), HasSubstr("duplicate key '[1][0].k'"));
  // Escapes are decoded before comparing: "\u0061" is "a".
  EXPECT_THAT(error_of(R"({"a": 1, "\u0061": 2})"), HasSubstr("duplicate key 'a'"));
}

TEST(JsonDuplicates, LookAlikesAreNotDuplicates) {
  EXPECT_EQ(error_of(R"({"a": {"a": 1}, "b": [{"a": 1}, {"a": 2}]})"), "no error");
  EXPECT_EQ(error_of(R"({"a": "{\"a\": 1, \"a\": 2}", "A": 1, "a ": 2})"), "no error");  // in a string; case; space
  EXPECT_EQ(error_of(R"({"x\\": 1, "x": 2})"), "no error");  // "x\" is not "x"
  EXPECT_EQ(error_of(R"({"k": [1, 2, {"k": [3, {"k": 4}]}]})"), "no error");
}

TEST(JsonDuplicates, DeepNestingDoesNotExhaustTheStack) {
  const int depth = 100000;
  std::string deep(depth, '[');
  deep += std::string(depth, ']');
  EXPECT_NO_THROW((void)io::parse_json(deep, "deep.json"));
  std::string objects;
  for (int i = 0; i < depth; ++i) objects += "{\"a\": ";
  objects += "{\"z\": 1, \"z\": 2}";
  objects += std::string(depth, '}');
  EXPECT_THAT(error_of(objects), HasSubstr("duplicate key 'a.a.a."));
}
