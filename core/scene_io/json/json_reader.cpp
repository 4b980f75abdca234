// Strict JSON reader with source positions: see json_reader.h. Recursive descent whose
// depth is bounded by kMaxJsonNesting, not by the input's size.
#include "core/scene_io/json/json_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "core/scene_io/scene_io_text.h"
#include "core/util/resource_limits.h"

namespace ct::json {

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::null: return "null";
    case Kind::boolean: return "a boolean";
    case Kind::number: return "a number";
    case Kind::string: return "a string";
    case Kind::array: return "an array";
    case Kind::object: return "an object";
  }
  return "?";
}

const Member* Value::find_member(std::string_view key) const {
  for (const Member& m : members)
    if (m.key == key) return &m;
  return nullptr;
}

const Value* Value::find(std::string_view key) const {
  const Member* m = find_member(key);
  return m ? &m->value : nullptr;
}

namespace {

class Parser {
 public:
  Parser(std::string_view text, std::shared_ptr<const std::string> file, uint64_t max_bytes)
      : text_(text), file_(std::move(file)), max_values_(max_bytes / kBytesPerValue) {}

  Value document() {
    // RFC 8259 lets a parser ignore a byte order mark; editors on some systems write one.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = line_start_ = 3;
    skip_ws();
    if (pos_ >= text_.size())
      fail_here(text_.empty() ? "the file is empty: expected a JSON value"
                              : "the file has only whitespace: expected a JSON value");
    Value v = value(0);
    skip_ws();
    if (pos_ < text_.size()) fail_here("unexpected " + describe_here() + " after the end of the JSON value");
    return v;
  }

 private:
  SourceLoc here() const { return {file_, line_, static_cast<int>(pos_ - line_start_) + 1}; }
  [[noreturn]] void fail_at(const SourceLoc& loc, size_t offset, std::string msg) const {
    io::fail(loc, std::move(msg), io::line_at(text_, offset));
  }
  [[noreturn]] void fail_here(std::string msg) const { fail_at(here(), pos_, std::move(msg)); }

  // The text at the cursor for a message: a word, or one character.
  std::string describe_here() const {
    if (pos_ >= text_.size()) return "end of file";
    size_t end = pos_;
    while (end < text_.size() && end - pos_ < 40 &&
           (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_' || text_[end] == '.' ||
            text_[end] == '+' || text_[end] == '-'))
      ++end;
    if (end == pos_) end = pos_ + 1;
    return io::quote(text_.substr(pos_, end - pos_));
  }

  void skip_ws() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        line_start_ = ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++pos_;
      } else {
        break;
      }
    }
  }

  Value value(int depth) {
    if (pos_ >= text_.size()) fail_here("unexpected end of file: expected a value");
    if (++values_ > max_values_)
      fail_here("the JSON document's values would take more than the " + format_bytes(max_values_ * kBytesPerValue) +
                " of the memory limit left after the file (" + std::to_string(values_) + " values so far, about " +
                std::to_string(kBytesPerValue) + " bytes each; --max-memory raises it)");
    Value v;
    v.loc = here();
    const char c = text_[pos_];
    if (c == '{') {
      object(v, depth + 1);
    } else if (c == '[') {
      array(v, depth + 1);
    } else if (c == '"') {
      v.kind = Kind::string;
      v.string = string();
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.kind = Kind::number;
      v.number = number();
    } else if (literal("true")) {
      v.kind = Kind::boolean;
      v.boolean = true;
    } else if (literal("false")) {
      v.kind = Kind::boolean;
    } else if (literal("null")) {
      v.kind = Kind::null;
    } else {
      const std::string what = describe_here();
      if (text_.compare(pos_, 3, "NaN") == 0 || text_.compare(pos_, 3, "nan") == 0 ||
          text_.compare(pos_, 8, "Infinity") == 0 || text_.compare(pos_, 3, "inf") == 0)
        fail_here("got " + what + ": NaN and infinity are not JSON numbers");
      if (c == '\'') fail_here("got a single quote: JSON strings use double quotes");
      if (c == '/') fail_here("got '/': JSON has no comments");
      fail_here("expected a value (object, array, string, number, true, false or null), got " + what);
    }
    return v;
  }

  bool literal(std::string_view word) {
    if (text_.compare(pos_, word.size(), word) != 0) return false;
    const size_t end = pos_ + word.size();
    if (end < text_.size() && std::isalnum(static_cast<unsigned char>(text_[end]))) return false;
    pos_ = end;
    return true;
  }

  void check_depth(int depth) const {
    if (depth > kMaxJsonNesting) fail_here("nesting deeper than " + std::to_string(kMaxJsonNesting) + " levels");
  }

  void object(Value& v, int depth) {
    check_depth(depth);
    v.kind = Kind::object;
    ++pos_;  // '{'
    skip_ws();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return;
    }
    for (;;) {
      skip_ws();
      if (pos_ >= text_.size())
        fail_here("the file ends inside the object started at " + pos_str(v.loc) + ": expected a key");
      if (text_[pos_] != '"') {
        if (text_[pos_] == '}' && !v.members.empty()) fail_here("trailing comma before '}': JSON does not allow one");
        fail_here("expected a key in double quotes, got " + describe_here());
      }
      Member m;
      m.key_loc = here();
      m.key = string();
      skip_ws();
      if (pos_ >= text_.size() || text_[pos_] != ':')
        fail_here("expected ':' after the key '" + m.key + "', got " + describe_here());
      ++pos_;
      skip_ws();
      m.value = value(depth);
      v.members.push_back(std::move(m));
      skip_ws();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == '}') {
        ++pos_;
        break;
      }
      if (pos_ >= text_.size())
        fail_here("the file ends inside the object started at " + pos_str(v.loc) + ": expected ',' or '}'");
      fail_here("expected ',' or '}' after the value of '" + v.members.back().key + "', got " + describe_here());
    }
    check_duplicates(v);
  }

  void check_duplicates(const Value& v) const {
    const auto& ms = v.members;
    auto report = [&](const Member& first, const Member& again) {
      io::fail(again.key_loc, "duplicate key '" + again.key + "' (first at " + pos_str(first.key_loc) + ")",
               io::line_number_text(text_, again.key_loc.line, again.key_loc.col));
    };
    if (ms.size() <= 16) {
      for (size_t i = 1; i < ms.size(); ++i)
        for (size_t j = 0; j < i; ++j)
          if (ms[i].key == ms[j].key) report(ms[j], ms[i]);
      return;
    }
    // Many keys: sort indices instead of the quadratic scan (hostile input).
    std::vector<size_t> idx(ms.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return ms[a].key < ms[b].key; });
    for (size_t i = 1; i < idx.size(); ++i)
      if (ms[idx[i]].key == ms[idx[i - 1]].key) report(ms[idx[i - 1]], ms[idx[i]]);
  }

  static std::string pos_str(const SourceLoc& l) { return std::to_string(l.line) + ":" + std::to_string(l.col); }

  void array(Value& v, int depth) {
    check_depth(depth);
    v.kind = Kind::array;
    ++pos_;  // '['
    skip_ws();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return;
    }
    for (;;) {
      skip_ws();
      if (pos_ < text_.size() && text_[pos_] == ']') fail_here("trailing comma before ']': JSON does not allow one");
      if (pos_ >= text_.size())
        fail_here("the file ends inside the array started at " + pos_str(v.loc) + ": expected a value");
      v.items.push_back(value(depth));
      skip_ws();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == ']') {
        ++pos_;
        return;
      }
      if (pos_ >= text_.size())
        fail_here("the file ends inside the array started at " + pos_str(v.loc) + ": expected ',' or ']'");
      fail_here("expected ',' or ']' in the array started at " + pos_str(v.loc) + ", got " + describe_here());
    }
  }

  double number() {
    const size_t start = pos_;
    const SourceLoc loc = here();
    auto digit = [&] { return pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9'; };
    auto bad = [&](const char* why) {
      size_t end = pos_;
      while (end < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '.' ||
                                    text_[end] == '-' || text_[end] == '+'))
        ++end;
      fail_at(loc, start, "malformed number " + io::quote(text_.substr(start, end - start)) + ": " + why);
    };
    if (text_[pos_] == '-') ++pos_;
    if (!digit()) bad("expected a digit");
    if (text_[pos_] == '0') {
      ++pos_;
      if (digit()) bad("leading zeros are not allowed");
    } else {
      while (digit()) ++pos_;
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (!digit()) bad("expected a digit after the decimal point");
      while (digit()) ++pos_;
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (!digit()) bad("expected a digit in the exponent");
      while (digit()) ++pos_;
    }
    if (pos_ < text_.size() && (std::isalpha(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.'))
      bad("unexpected character after the number");
    const std::string_view token = text_.substr(start, pos_ - start);
    double d = 0;
    const io::NumberStatus s = io::parse_double(token, d);
    if (s == io::NumberStatus::out_of_range)
      fail_at(loc, start, "the number " + io::quote(token) + " is out of range (overflows a double)");
    if (s != io::NumberStatus::ok) fail_at(loc, start, "malformed number " + io::quote(token));
    return d;
  }

  unsigned hex4() {
    if (pos_ + 4 > text_.size()) fail_here("the file ends inside a \\u escape");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[pos_];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f')
        v |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        v |= static_cast<unsigned>(c - 'A' + 10);
      else
        fail_here("expected 4 hex digits after \\u, got " + describe_here());
      ++pos_;
    }
    return v;
  }

  static void append_utf8(std::string& s, unsigned cp) {
    if (cp < 0x80) {
      s += static_cast<char>(cp);
    } else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (cp >> 18));
      s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  // Length of the well-formed UTF-8 sequence at pos_ (lead byte >= 0x80), 0 if malformed.
  size_t utf8_length() const {
    const auto b = [&](size_t i) {
      return pos_ + i < text_.size() ? static_cast<unsigned char>(text_[pos_ + i]) : 0u;
    };
    const unsigned c = b(0);
    auto cont = [&](size_t i) { return (b(i) & 0xC0) == 0x80; };
    if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
    if (c >= 0xE0 && c <= 0xEF) {
      if (!cont(1) || !cont(2)) return 0;
      if (c == 0xE0 && b(1) < 0xA0) return 0;   // overlong
      if (c == 0xED && b(1) >= 0xA0) return 0;  // surrogates
      return 3;
    }
    if (c >= 0xF0 && c <= 0xF4) {
      if (!cont(1) || !cont(2) || !cont(3)) return 0;
      if (c == 0xF0 && b(1) < 0x90) return 0;
      if (c == 0xF4 && b(1) >= 0x90) return 0;
      return 4;
    }
    return 0;
  }

  std::string string() {
    const SourceLoc start_loc = here();
    const size_t start = pos_;
    ++pos_;  // opening quote
    std::string s;
    for (;;) {
      if (pos_ >= text_.size()) fail_at(start_loc, start, "the file ends inside the string started here");
      const unsigned char c = static_cast<unsigned char>(text_[pos_]);
      if (c == '"') {
        ++pos_;
        return s;
      }
      if (c < 0x20)
        fail_here(c == '\n' ? "line break inside a string (missing closing quote?)"
                            : "unescaped control character in a string");
      if (c == '\\') {
        ++pos_;
        if (pos_ >= text_.size()) fail_here("the file ends inside an escape");
        const char e = text_[pos_++];
        switch (e) {
          case '"': s += '"'; break;
          case '\\': s += '\\'; break;
          case '/': s += '/'; break;
          case 'b': s += '\b'; break;
          case 'f': s += '\f'; break;
          case 'n': s += '\n'; break;
          case 'r': s += '\r'; break;
          case 't': s += '\t'; break;
          case 'u': {
            unsigned cp = hex4();
            if (cp >= 0xDC00 && cp <= 0xDFFF) fail_here("unpaired low surrogate in a \\u escape");
            if (cp >= 0xD800 && cp <= 0xDBFF) {
              if (text_.compare(pos_, 2, "\\u") != 0)
                fail_here("a high surrogate \\u escape must be followed by a low one");
              pos_ += 2;
              const unsigned lo = hex4();
              if (lo < 0xDC00 || lo > 0xDFFF) fail_here("a high surrogate \\u escape must be followed by a low one");
              cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            }
            append_utf8(s, cp);
            break;
          }
          default:
            --pos_;
            fail_here("invalid escape '\\" + std::string(1, e) +
                      "'; JSON allows \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX");
        }
        continue;
      }
      if (c < 0x80) {
        s += static_cast<char>(c);
        ++pos_;
        continue;
      }
      const size_t n = utf8_length();
      if (n == 0) fail_here("invalid UTF-8 byte in a string");
      s.append(text_.substr(pos_, n));
      pos_ += n;
    }
  }

  std::string_view text_;
  std::shared_ptr<const std::string> file_;
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
  // A value and the slack of the vector that holds it (capacity grows by doubling).
  static constexpr uint64_t kBytesPerValue = 2 * sizeof(Member);
  uint64_t max_values_;
  uint64_t values_ = 0;
};

}  // namespace

Value parse(std::string_view text, std::shared_ptr<const std::string> file, uint64_t max_bytes) {
  return Parser(text, std::move(file), max_bytes).document();
}

static void write_text(const Value& v, std::string& out, size_t max_chars) {
  if (out.size() > max_chars) return;
  switch (v.kind) {
    case Kind::null: out += "null"; break;
    case Kind::boolean: out += v.boolean ? "true" : "false"; break;
    case Kind::number: {
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof buf, v.number);
      out.append(buf, r.ptr);
      break;
    }
    case Kind::string: {
      out += '"';
      for (char c : v.string) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) out += '?';
        else
          out += c;
      }
      out += '"';
      break;
    }
    case Kind::array:
      out += '[';
      for (size_t i = 0; i < v.items.size(); ++i) {
        if (i) out += ", ";
        write_text(v.items[i], out, max_chars);
        if (out.size() > max_chars) return;
      }
      out += ']';
      break;
    case Kind::object:
      out += '{';
      for (size_t i = 0; i < v.members.size(); ++i) {
        if (i) out += ", ";
        out += '"' + v.members[i].key + "\": ";
        write_text(v.members[i].value, out, max_chars);
        if (out.size() > max_chars) return;
      }
      out += '}';
      break;
  }
}

std::string to_text(const Value& v, size_t max_chars) {
  std::string out;
  write_text(v, out, max_chars);
  if (out.size() > max_chars) out = out.substr(0, max_chars) + "...";
  return out;
}

}  // namespace ct::json
