#include "core/source_loc.h"

namespace ct {

std::string SourceLoc::str() const {
  std::string s = file ? *file : std::string("<input>");
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && col > 0) s += ":" + std::to_string(col);
  return s;
}

std::string format_diagnostic(const Diagnostic& d) {
  std::string s = d.loc.str() + ": error: " + d.message;
  if (!d.source_line.empty()) {
    std::string text = d.source_line;
    // Keep the display to one readable line: binary garbage must not flood the terminal.
    for (char& c : text)
      if (static_cast<unsigned char>(c) < 32 && c != '\t') c = '?';
      else if (static_cast<unsigned char>(c) >= 127) c = '?';
    if (text.size() > 160) text = text.substr(0, 157) + "...";
    s += "\n    " + text;
    if (d.loc.col > 0 && d.loc.col <= static_cast<int>(text.size()) + 1) {
      std::string caret(static_cast<size_t>(d.loc.col - 1), ' ');
      for (size_t i = 0; i < caret.size(); ++i)
        if (text[i] == '\t') caret[i] = '\t';
      s += "\n    " + caret + "^";
    }
  }
  return s;
}

static std::string join(const std::vector<Diagnostic>& diags) {
  std::string s;
  for (size_t i = 0; i < diags.size(); ++i) {
    if (i) s += "\n";
    s += format_diagnostic(diags[i]);
  }
  return s;
}

SceneError::SceneError(std::vector<Diagnostic> diags)
    : std::runtime_error(join(diags)), diags_(std::move(diags)) {}

void DiagnosticSink::error(const SourceLoc& loc, std::string message, std::string source_line) {
  diags_.push_back({loc, std::move(message), std::move(source_line)});
  if (static_cast<int>(diags_.size()) >= limit_) {
    diags_.push_back({loc, "too many errors; stopping", {}});
    throw SceneError(diags_);
  }
}

void DiagnosticSink::throw_if_any() const {
  if (!diags_.empty()) throw SceneError(diags_);
}

}  // namespace ct
