// The JSON reader: positions of values and keys, escapes, numbers, and errors that name
// line:col.
#include <gtest/gtest.h>

#include "core/scene_io/json/json_reader.h"

namespace ct::json {
namespace {

Value parse_text(const std::string& text) { return parse(text, std::make_shared<const std::string>("t.json")); }

std::string error_of(const std::string& text) {
  try {
    parse_text(text);
  } catch (const SceneError& e) {
    return e.what();
  }
  ADD_FAILURE() << "parsed without an error: " << text.substr(0, 80);
  return {};
}

#define EXPECT_ERROR(text, needle) \
  do { \
    const std::string err_ = error_of(text); \
    EXPECT_NE(err_.find(needle), std::string::npos) << "want \"" << (needle) << "\" in:\n" << err_; \
  } while (0)

TEST(JsonReader, PositionsOfValuesAndKeys) {
  const Value v = parse_text("{\n  \"a\": [1, 2.5],\n\t\"bb\" :{\"c\": true}, \"d\": null\n}");
  ASSERT_TRUE(v.is(Kind::object));
  EXPECT_EQ(v.loc.line, 1);
  EXPECT_EQ(v.loc.col, 1);
  ASSERT_EQ(v.members.size(), 3u);
  EXPECT_EQ(v.members[0].key, "a");
  EXPECT_EQ(v.members[0].key_loc.line, 2);
  EXPECT_EQ(v.members[0].key_loc.col, 3);
  const Value& a = v.members[0].value;
  EXPECT_EQ(a.loc.col, 8);
  EXPECT_EQ(a.items[1].loc.col, 12);
  EXPECT_EQ(a.items[1].number, 2.5);
  EXPECT_EQ(v.members[1].key_loc.line, 3);
  EXPECT_EQ(v.members[1].key_loc.col, 2);  // byte columns: a tab is one
  const Value* c = v.members[1].value.find("c");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->boolean);
  EXPECT_EQ(c->loc.col, 14);
  EXPECT_EQ(v.find("d")->kind, Kind::null);
  EXPECT_EQ(v.find("zz"), nullptr);
  EXPECT_EQ(*v.loc.file, "t.json");
}

TEST(JsonReader, StringsAndEscapes) {
  const Value v = parse_text(R"(["a\"b\\c\/d\b\f\n\r\t", "\u00e9\u20ac\ud83d\ude00", "é€😀"])");
  EXPECT_EQ(v.items[0].string, "a\"b\\c/d\b\f\n\r\t");
  EXPECT_EQ(v.items[1].string, "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80");
  EXPECT_EQ(v.items[2].string, v.items[1].string);  // UTF-8 passes through
  EXPECT_ERROR(R"(["\x"])", "invalid escape");
  EXPECT_ERROR(R"(["\ud83d"])", "low one");
  EXPECT_ERROR(R"(["\ude00"])", "unpaired low surrogate");
  EXPECT_ERROR(R"(["\u12g4"])", "4 hex digits");
  EXPECT_ERROR("[\"a\nb\"]", "t.json:1:4");
  EXPECT_ERROR("[\"a\nb\"]", "line break inside a string");
  EXPECT_ERROR("[\"\xff\"]", "invalid UTF-8");
  EXPECT_ERROR("[\"\xc0\xaf\"]", "invalid UTF-8");  // overlong
  EXPECT_ERROR("[\"abc", "t.json:1:2: error: the file ends inside the string");
}

TEST(JsonReader, Numbers) {
  const Value v = parse_text("[0, -0, 12, -3.25, 1e3, 2E-2, 1.5e+2, 1e-400]");
  const double want[] = {0, -0.0, 12, -3.25, 1000, 0.02, 150, 0};
  for (size_t i = 0; i < 8; ++i) EXPECT_EQ(v.items[i].number, want[i]);
  EXPECT_ERROR("[1e999]", "t.json:1:2");
  EXPECT_ERROR("[1e999]", "out of range");
  EXPECT_ERROR("[-1e999]", "out of range");
  EXPECT_ERROR("[NaN]", "not JSON numbers");
  EXPECT_ERROR("[nan]", "not JSON numbers");
  EXPECT_ERROR("[Infinity]", "not JSON numbers");
  EXPECT_ERROR("[-Infinity]", "malformed number");
  EXPECT_ERROR("[01]", "leading zeros");
  EXPECT_ERROR("[1.]", "after the decimal point");
  EXPECT_ERROR("[.5]", "t.json:1:2");
  EXPECT_ERROR("[+1]", "expected a value");
  EXPECT_ERROR("[1e]", "exponent");
  EXPECT_ERROR("[0x10]", "malformed number");
  EXPECT_ERROR("[1.5.2]", "malformed number");
}

TEST(JsonReader, StrictSyntax) {
  EXPECT_ERROR("{\"a\": 1,}", "trailing comma");
  EXPECT_ERROR("[1, 2,]", "trailing comma");
  EXPECT_ERROR("{\"a\": 1 // c\n}", "expected ',' or '}'");
  EXPECT_ERROR("// c\n{}", "no comments");
  EXPECT_ERROR("{'a': 1}", "expected a key in double quotes");
  EXPECT_ERROR("{\"a\" 1}", "expected ':' after the key 'a'");
  EXPECT_ERROR("[1 2]", "t.json:1:4");
  EXPECT_ERROR("{\"a\": tru}", "expected a value");
  EXPECT_ERROR("{} {}", "after the end of the JSON value");
  EXPECT_ERROR("", "the file is empty");
  EXPECT_ERROR("  \n ", "only whitespace");
  EXPECT_ERROR("{\"a\": [1, {\"b\": 2}", "the file ends inside the array started at 1:7");
  EXPECT_ERROR("\x01\x02garbage", "t.json:1:1");
  EXPECT_EQ(parse_text("\xEF\xBB\xBF{}").kind, Kind::object);  // a BOM is allowed
}

TEST(JsonReader, DuplicateKeys) {
  EXPECT_ERROR("{\"a\": 1,\n \"a\": 2}", "t.json:2:2: error: duplicate key 'a' (first at 1:2)");
  std::string many = "{";
  for (int i = 0; i < 100; ++i) many += "\"k" + std::to_string(i) + "\": 0, ";
  many += "\"k7\": 1}";
  EXPECT_ERROR(many, "duplicate key 'k7'");
}

TEST(JsonReader, DepthLimit) {
  const std::string ok = std::string(kMaxJsonNesting, '[') + std::string(kMaxJsonNesting, ']');
  EXPECT_EQ(parse_text(ok).kind, Kind::array);
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_ERROR(deep, "nesting deeper than 200 levels");
  EXPECT_ERROR(deep, "t.json:1:201");
  std::string objs;
  for (int i = 0; i < 1000; ++i) objs += "{\"a\":";
  EXPECT_ERROR(objs, "nesting deeper");
}

TEST(JsonReader, ToText) {
  const Value v = parse_text(R"({"a": [1, 2.5, true, null, "s\"q"]})");
  EXPECT_EQ(to_text(v), R"({"a": [1, 2.5, true, null, "s\"q"]})");
  std::string items = "[0";
  for (int i = 0; i < 1000; ++i) items += ", 1";
  const Value big = parse_text(items + "]");
  EXPECT_LE(to_text(big, 20).size(), 24u);
}

}  // namespace
}  // namespace ct::json
