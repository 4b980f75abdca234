// Where an entity came from, and the error type every loader throws: every message names
// file:line:col and shows the offending line with a caret (pbrt's FileLoc, Tungsten's caret).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

struct SourceLoc {
  std::shared_ptr<const std::string> file;  // shared by every entity of one file
  int line = 0;                             // 1-based; 0 = unknown
  int col = 0;                              // 1-based; 0 = unknown (NFF reports lines)

  std::string str() const;  // "file:line:col", "file:line" or "file"
};

// The offending line for the caret display, or the part of a long line around the column
// the caret points at (io::line_at cuts it).
struct SourceLine {
  std::string text;
  int first_col = 1;       // the column of text[0] in its line
  bool continues = false;  // the line goes on after `text`

  SourceLine() = default;
  SourceLine(std::string whole_line) : text(std::move(whole_line)) {}  // NOLINT: implicit
  bool empty() const { return text.empty(); }
};

struct Diagnostic {
  SourceLoc loc;
  std::string message;
  SourceLine source_line;  // may be empty
};

// Thrown by loaders and validators. what() is the full multi-line report.
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(std::vector<Diagnostic> diags);
  const std::vector<Diagnostic>& diagnostics() const { return diags_; }

 private:
  std::vector<Diagnostic> diags_;
};

// Collects errors so a loader can report several before giving up (at most `limit`).
class DiagnosticSink {
 public:
  explicit DiagnosticSink(int limit = 20) : limit_(limit) {}
  // Records an error; throws SceneError once `limit` errors have been recorded.
  void error(const SourceLoc& loc, std::string message, SourceLine source_line = {});
  bool any() const { return !diags_.empty(); }
  // Throws SceneError if any error was recorded.
  void throw_if_any() const;

 private:
  int limit_;
  std::vector<Diagnostic> diags_;
};

std::string format_diagnostic(const Diagnostic& d);

}  // namespace ct
