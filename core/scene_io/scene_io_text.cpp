// Shared text helpers of the scene loaders: see scene_io_text.h.
#include "core/scene_io/scene_io_text.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "core/util/resource_limits.h"

namespace ct::io {

[[noreturn]] void fail(const SourceLoc& loc, std::string message, SourceLine source_line) {
  throw SceneError({Diagnostic{loc, std::move(message), std::move(source_line)}});
}

static std::string os_reason(int err) { return std::strerror(err); }

static const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// A byte-order mark says how the text is encoded. UTF-8's is dropped (editors on Windows
// write it; it carries no meaning), so that line 1 reads, and counts columns, as shown.
static void drop_utf8_bom(TextFile& f) {
  const std::string_view d = f.data;
  if (d.substr(0, 3) == "\xEF\xBB\xBF") {
    f.data.erase(0, 3);
  } else if (d.substr(0, 2) == "\xFF\xFE" || d.substr(0, 2) == "\xFE\xFF") {
    fail({f.path, 1, 1},
         "the file starts with a UTF-16 byte-order mark: scene and mesh files "
         "are read as UTF-8 (or ASCII); save it as UTF-8");
  }
}

TextFile read_text_file(const std::string& path, uint64_t max_bytes) {
  TextFile f;
  f.path = std::make_shared<const std::string>(path);
  const SourceLoc where{f.path, 0, 0};
  const std::string too_large = "the file is larger than the memory limit of " + format_bytes(max_bytes) +
                                " that a file read whole must fit (--max-memory raises it)";
  // POSIX calls rather than iostreams: they give errno (the OS's reason), tell a
  // directory or a device apart, and let us size the buffer once. O_NONBLOCK: opening a
  // FIFO nobody writes to must not wait; it is refused below anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(where, "cannot open the file: " + os_reason(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    fail(where, "cannot read the file: " + os_reason(err));
  }
  // /dev/zero, /dev/urandom or a pipe never end, or end when they like: only regular files.
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(where, std::string("cannot read the file: it is ") + file_kind(st.st_mode) + ", not a regular file");
  }
  if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    fail(where, too_large + "; it has " + format_bytes(static_cast<uint64_t>(st.st_size)));
  }
  if (st.st_size > 0) f.data.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail(where, "cannot read the file: " + os_reason(err));
    }
    // The file may grow while it is read (or be a /proc file that claims size 0).
    if (f.data.size() + static_cast<size_t>(n) > max_bytes) {
      ::close(fd);
      fail(where, too_large);
    }
    f.data.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  drop_utf8_bom(f);
  return f;
}

NumberStatus parse_double(std::string_view token, double& out) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') {
    ++first;  // C's strtod and scanf accept a leading '+'; from_chars does not
    if (first != last && (*first == '-' || *first == '+')) return NumberStatus::not_a_number;
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec == std::errc::invalid_argument || ptr != last) return NumberStatus::not_a_number;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports underflow and overflow alike; strtod tells them apart (rare path).
    std::string copy(first, last);
    errno = 0;
    v = std::strtod(copy.c_str(), nullptr);
    if (!std::isfinite(v)) return NumberStatus::out_of_range;
  }
  if (!std::isfinite(v)) return NumberStatus::non_finite;
  out = v;
  return NumberStatus::ok;
}

NumberStatus parse_int64(std::string_view token, long long& out) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+' && first + 1 != last && first[1] != '-') ++first;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v, 10);
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc() || ptr != last) {
    double d = 0;  // "nan" or "1e999" deserve the sharper message
    const NumberStatus s = parse_double(token, d);
    return s == NumberStatus::ok ? NumberStatus::not_a_number : s;
  }
  out = v;
  return NumberStatus::ok;
}

std::string describe_bad_number(std::string_view token, NumberStatus status) {
  switch (status) {
    case NumberStatus::non_finite: return "got " + quote(token) + ", which is not finite";
    case NumberStatus::out_of_range: return "got " + quote(token) + ", which is out of range";
    default: return "got " + quote(token);
  }
}

std::string quote(std::string_view token) {
  constexpr size_t kMax = 40;
  std::string s = "'";
  const size_t n = std::min(token.size(), kMax);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 32 && c < 127) {
      s += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 15];
    }
  }
  s += "'";
  if (token.size() > kMax) s += "... (" + std::to_string(token.size()) + " bytes)";
  return s;
}

SourceLine line_at(std::string_view data, size_t offset) {
  constexpr size_t kAround = 200;  // bytes kept on each side of `offset` in a long line
  offset = std::min(offset, data.size());
  // The line's start, for the column of the window's first byte (rfind is a fast scan, and
  // this runs only for the few errors reported).
  const size_t nl_before = offset == 0 ? std::string_view::npos : data.rfind('\n', offset - 1);
  const size_t line_start = nl_before == std::string_view::npos ? 0 : nl_before + 1;
  size_t line_end = data.find('\n', offset);
  if (line_end == std::string_view::npos) line_end = data.size();
  const size_t begin = offset - line_start > kAround ? offset - kAround : line_start;
  const size_t end = line_end - offset > kAround ? offset + kAround : line_end;
  SourceLine s(std::string(data.substr(begin, end - begin)));
  s.first_col = static_cast<int>(std::min<size_t>(begin - line_start + 1, INT32_MAX));
  s.continues = end < line_end;
  if (!s.continues && !s.text.empty() && s.text.back() == '\r') s.text.pop_back();
  return s;
}

SourceLine line_number_text(std::string_view data, int line, int col) {
  size_t pos = 0;
  for (int l = 1; l < line && pos < data.size(); ++l) {
    const size_t nl = data.find('\n', pos);
    if (nl == std::string_view::npos) return {};
    pos = nl + 1;
  }
  size_t line_end = data.find('\n', pos);
  if (line_end == std::string_view::npos) line_end = data.size();
  return line_at(data, std::min(line_end, pos + static_cast<size_t>(std::max(col - 1, 0))));
}

SourceLoc end_of_file(const TextFile& file) {
  const std::string_view d = file.data;
  size_t end = d.size();
  if (end > 0 && d[end - 1] == '\n') --end;
  if (end > 0 && d[end - 1] == '\r') --end;
  const size_t nl_before = end == 0 ? std::string_view::npos : d.rfind('\n', end - 1);
  const size_t line_start = nl_before == std::string_view::npos ? 0 : nl_before + 1;
  const auto lines_before = std::count(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(line_start), '\n');
  const auto clamp = [](size_t n) { return static_cast<int>(std::min<size_t>(n, INT32_MAX)); };
  return {file.path, clamp(static_cast<size_t>(lines_before) + 1), clamp(end - line_start + 1)};
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i) s += ", ";
    s += names[i];
  }
  return s;
}

static size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string closest_name(std::string_view name, const std::vector<std::string>& names) {
  if (name.size() > 64) return {};
  std::string best;
  size_t best_d = 3;  // more than two edits is a different word, not a typo
  for (const std::string& n : names) {
    const size_t d = edit_distance(name, n);
    if (d < best_d && d <= std::max<size_t>(1, n.size() / 3) && d < n.size()) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

std::string extension_lower(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace ct::io
