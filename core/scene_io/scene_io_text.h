// Shared text helpers of the scene loaders (NFF, JSON, mesh scanners): reading a file once
// with the OS's reason on failure, strict number parsing, quoting bad tokens briefly, and
// the lists of valid names that error messages end with. Internal to ct_scene_io, but for
// closest_name, which the CLI also asks for the command a typo meant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/source_loc.h"

namespace ct::io {

// A whole file in memory; `path` is shared by every SourceLoc made from it.
struct TextFile {
  std::shared_ptr<const std::string> path;
  std::string data;
};

// Reads the file in one go. Throws SceneError naming the path and the reason: the OS's,
// not a regular file (a device or FIFO would never end, or block), or larger than
// `max_bytes` (the run's memory limit). A UTF-8 byte-order mark is dropped; a UTF-16 one
// is an error.
TextFile read_text_file(const std::string& path, uint64_t max_bytes);

// Throws a SceneError with one diagnostic.
[[noreturn]] void fail(const SourceLoc& loc, std::string message, SourceLine source_line = {});

enum class NumberStatus { ok, not_a_number, non_finite, out_of_range };

// Parses the whole token as a double (std::from_chars; a leading '+' is accepted).
// "nan", "inf" and overflowing literals such as 1e999 are reported, never returned;
// literals that underflow become 0 or a subnormal, as in C.
NumberStatus parse_double(std::string_view token, double& out);
// Parses the whole token as a decimal integer.
NumberStatus parse_int64(std::string_view token, long long& out);
// "got 'abc'" phrasing for a bad number, e.g. "is not finite" for nan.
std::string describe_bad_number(std::string_view token, NumberStatus status);

// The token quoted for a message: at most ~40 characters, control and non-ASCII bytes
// shown as \xNN so binary garbage cannot flood a terminal.
std::string quote(std::string_view token);

// The line that contains `offset` (without its newline) for a caret display: the whole
// line, or for a long one the 400 bytes around `offset`, with the column they start at.
SourceLine line_at(std::string_view data, std::size_t offset);
// Same, for a 1-based line number and column (0: the line's start); scans from the start
// of the file: error paths only.
SourceLine line_number_text(std::string_view data, int line, int col);

// Where the file ends: just after its last character (a final newline ends the last line
// rather than starting another), 1:1 when the file is empty. Errors about what the whole
// file lacks ("no view in the file") point here and say "at end of file", as a compiler
// does for a missing closing brace. Scans the whole file: error paths only.
SourceLoc end_of_file(const TextFile& file);

// "a, b, c" for an error that lists the valid names.
std::string join_names(const std::vector<std::string>& names);
// The closest name by edit distance when it is close enough to be a likely typo, else "".
std::string closest_name(std::string_view name, const std::vector<std::string>& names);

// Lower-cased extension without the dot ("OBJ" -> "obj"), "" if none.
std::string extension_lower(const std::string& path);

}  // namespace ct::io
