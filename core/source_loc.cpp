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
  const SourceLine& line = d.source_line;
  if (line.empty()) return s;
  // Keep the display to one readable line: binary garbage must not flood the terminal, and
  // a long line shows the part around the caret, cut with "..." where text is left out.
  constexpr size_t kShown = 160, kBeforeCaret = 80;
  const long caret = d.loc.col > 0 ? static_cast<long>(d.loc.col) - line.first_col : -1;
  const bool caret_inside = caret >= 0 && caret <= static_cast<long>(line.text.size());
  size_t from = 0;
  if (caret_inside && static_cast<size_t>(caret) + 1 > kShown - 10) from = static_cast<size_t>(caret) - kBeforeCaret;
  std::string text = line.text.substr(from, kShown);
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 32 && c != '\t') c = '?';
    else if (static_cast<unsigned char>(c) >= 127)
      c = '?';
  const std::string head = from > 0 || line.first_col > 1 ? "..." : "";
  const bool cut_tail = from + kShown < line.text.size() || line.continues;
  s += "\n    " + head + text + (cut_tail ? "..." : "");
  if (caret_inside && static_cast<size_t>(caret) - from <= text.size()) {
    std::string pad(head.size() + static_cast<size_t>(caret) - from, ' ');
    for (size_t i = head.size(); i < pad.size(); ++i)
      if (text[i - head.size()] == '\t') pad[i] = '\t';
    s += "\n    " + pad + "^";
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

SceneError::SceneError(std::vector<Diagnostic> diags) : std::runtime_error(join(diags)), diags_(std::move(diags)) {}

void DiagnosticSink::error(const SourceLoc& loc, std::string message, SourceLine source_line) {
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
