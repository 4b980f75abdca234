// A strict RFC 8259 JSON reader that keeps source positions: every value and every object
// key carries its file:line:col, so scene errors can point at the offending text
// (nlohmann's DOM keeps none). No comments, no trailing commas, no NaN; duplicate keys
// are errors; numbers go through std::from_chars (overflow such as 1e999 is an error);
// nesting is limited (kMaxJsonNesting); strings must be valid UTF-8 and pass through as bytes.
// Columns count bytes from 1, matching the caret display of format_diagnostic().
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/limits.h"
#include "core/source_loc.h"

namespace ct::json {

enum class Kind { null, boolean, number, string, array, object };

const char* kind_name(Kind k);  // "a number", "an array", ... for messages

struct Member;

struct Value {
  Kind kind = Kind::null;
  SourceLoc loc;  // where the value starts
  bool boolean = false;
  double number = 0;
  std::string string;           // decoded (escapes resolved)
  std::vector<Value> items;     // arrays
  std::vector<Member> members;  // objects, in file order

  bool is(Kind k) const { return kind == k; }
  // The member's value, or nullptr.
  const Value* find(std::string_view key) const;
  const Member* find_member(std::string_view key) const;
};

struct Member {
  std::string key;
  SourceLoc key_loc;
  Value value;
};

// Parses a whole document. `file` names the source in every SourceLoc. Throws SceneError
// (file:line:col, the line's text) at the first syntax error, or where the values made so
// far would take more than `max_bytes` (a value takes ~150 bytes: "0," can cost 75 times
// its text).
Value parse(std::string_view text, std::shared_ptr<const std::string> file, uint64_t max_bytes = UINT64_MAX);

// Compact JSON text of a value, cut at about `max_chars` (for messages such as
// "-D r=2 overrides r = 1").
std::string to_text(const Value& v, size_t max_chars = 60);

}  // namespace ct::json
