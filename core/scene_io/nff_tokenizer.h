// Splits an NFF file into whitespace-separated tokens with their line and column. NFF is
// token-based, not line-based: the SPD files put a whole cylinder on one line where the
// spec shows three, and a view spans several lines. '#' starts a comment to the end of the
// line wherever it appears. Tokens are views into the file's buffer: no allocation per token.
// The mesh scanners (mesh_scan.cpp) use it too: OFF and ASCII PLY are token-based as well.
#pragma once

#include <cstddef>
#include <string_view>

namespace ct::nff {

struct Token {
  std::string_view text;
  int line = 0;  // 1-based
  int col = 0;   // 1-based, in bytes
  size_t offset = 0;
  bool first_on_line = false;  // where error recovery may resume
};

class Tokenizer {
 public:
  explicit Tokenizer(std::string_view data) : data_(data) {}

  // The next token without consuming it; false at the end of the file.
  bool peek(Token& t) {
    if (!has_peek_) {
      has_peek_ = scan(peeked_);
      if (!has_peek_) return false;
    }
    t = peeked_;
    return true;
  }
  bool next(Token& t) {
    if (!peek(t)) return false;
    has_peek_ = false;
    return true;
  }
  void skip() { has_peek_ = false; }

  // Just after the last token scanned: where a truncated entity is reported.
  int end_line() const { return end_line_; }
  int end_col() const { return end_col_; }
  size_t end_offset() const { return end_offset_; }
  std::string_view data() const { return data_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

  bool scan(Token& t) {
    const size_t n = data_.size();
    bool newline = pos_ == 0;
    for (;;) {
      while (pos_ < n && is_space(data_[pos_])) {
        if (data_[pos_] == '\n') {
          ++line_;
          line_start_ = pos_ + 1;
          newline = true;
        }
        ++pos_;
      }
      if (pos_ < n && data_[pos_] == '#') {
        while (pos_ < n && data_[pos_] != '\n') ++pos_;
        continue;
      }
      break;
    }
    if (pos_ >= n) return false;
    const size_t start = pos_;
    while (pos_ < n && !is_space(data_[pos_]) && data_[pos_] != '#') ++pos_;
    t.text = data_.substr(start, pos_ - start);
    t.line = line_;
    t.col = static_cast<int>(start - line_start_) + 1;
    t.offset = start;
    t.first_on_line = newline;
    end_line_ = line_;
    end_col_ = static_cast<int>(pos_ - line_start_) + 1;
    end_offset_ = pos_;
    return true;
  }

  std::string_view data_;
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
  int end_line_ = 1, end_col_ = 1;
  size_t end_offset_ = 0;
  bool has_peek_ = false;
  Token peeked_;
};

}  // namespace ct::nff
