// The caret display of scene errors: long lines are cut around the caret, which still
// points at the offending byte; short lines are shown whole.
#include <gtest/gtest.h>

#include <string>

#include "core/scene_io/scene_io_text.h"
#include "core/source_loc.h"

namespace ct {
namespace {

// The echoed line and the caret line of a one-diagnostic report.
std::pair<std::string, std::string> display(const std::string& data, size_t offset) {
  const auto file = std::make_shared<const std::string>("f.json");
  const size_t line_start = data.rfind('\n', offset == 0 ? 0 : offset - 1);
  const int col = static_cast<int>(offset - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  const std::string s = format_diagnostic({{file, 1, col}, "bad", io::line_at(data, offset)});
  const size_t a = s.find('\n'), b = s.find('\n', a + 1);
  EXPECT_NE(b, std::string::npos) << s;
  return {s.substr(a + 1, b - a - 1), s.substr(b + 1)};
}

TEST(SourceLines, ShortLineShownWhole) {
  const auto [line, caret] = display("ab\tcd\nnext", 4);
  EXPECT_EQ(line, "    ab\tcd");
  EXPECT_EQ(caret, "      \t ^");  // the tab kept, so the caret lines up under 'd'
}

TEST(SourceLines, LongLineCutAroundTheCaret) {
  std::string data(100000, 'a');
  data[60000] = 'X';
  const SourceLine window = io::line_at(data, 60000);
  EXPECT_EQ(window.first_col, 60000 - 200 + 1);
  EXPECT_TRUE(window.continues);
  EXPECT_EQ(window.text.size(), 400u);
  const auto [line, caret] = display(data, 60000);
  EXPECT_EQ(line.substr(0, 7), "    ...");
  EXPECT_EQ(line.substr(line.size() - 3), "...");
  EXPECT_LT(line.size(), 200u);
  ASSERT_EQ(caret.size(), caret.find('^') + 1);
  EXPECT_EQ(line[caret.find('^')], 'X');
}

TEST(SourceLines, CaretNearTheEndOfALongLine) {
  std::string data(5000, 'a');
  data += "Y\n";
  const auto [line, caret] = display(data, 5000);
  EXPECT_EQ(line[caret.find('^')], 'Y');
  EXPECT_NE(line.substr(line.size() - 3), "...");  // the line's end is shown
}

TEST(SourceLines, LineNumberAndColumn) {
  const std::string data = "first\n" + std::string(3000, 'b') + "Z" + std::string(3000, 'b') + "\n";
  const SourceLine s = io::line_number_text(data, 2, 3001);
  EXPECT_EQ(s.text[static_cast<size_t>(3001 - s.first_col)], 'Z');
  EXPECT_TRUE(s.continues);
  EXPECT_EQ(io::line_number_text(data, 1, 0).text, "first");
}

}  // namespace
}  // namespace ct
