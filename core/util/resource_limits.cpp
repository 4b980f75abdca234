// The memory limit of a run: see resource_limits.h.
#include "core/util/resource_limits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ct {

uint64_t default_memory_limit() {
  constexpr uint64_t kFloor = uint64_t{1} << 30;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 4 * kFloor;  // unknown: a modest machine
  return std::max(kFloor, static_cast<uint64_t>(pages) * static_cast<uint64_t>(page) / 2);
}

uint64_t parse_byte_size(const std::string& text) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("expected a size such as 512M or 8G, got '" + text + "'");
  }
  std::string unit = text.substr(used);
  if (unit.size() >= 2 && (unit.substr(unit.size() - 2) == "iB" || unit.substr(unit.size() - 2) == "ib"))
    unit.resize(unit.size() - 2);
  else if (unit.size() >= 2 && (unit.back() == 'B' || unit.back() == 'b'))
    unit.pop_back();
  double scale = 1;
  if (unit.size() > 1) throw std::invalid_argument("unknown size unit in '" + text + "'; use K, M, G or T");
  if (!unit.empty()) {
    switch (unit[0]) {
      case 'k':
      case 'K': scale = 0x1p10; break;
      case 'm':
      case 'M': scale = 0x1p20; break;
      case 'g':
      case 'G': scale = 0x1p30; break;
      case 't':
      case 'T': scale = 0x1p40; break;
      case 'b':
      case 'B': break;
      default: throw std::invalid_argument("unknown size unit in '" + text + "'; use K, M, G or T");
    }
  }
  const double bytes = value * scale;
  if (!(bytes >= 1) || bytes >= 0x1p63)
    throw std::invalid_argument("the size '" + text + "' is out of range (1 byte to 8 EiB)");
  return static_cast<uint64_t>(bytes);
}

std::string format_bytes(uint64_t bytes) {
  static const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
  double v = static_cast<double>(bytes);
  int u = -1;
  while (v >= 1024 && u < 5) v /= 1024, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 10 ? "%.1f %s" : "%.0f %s", v, units[u]);
  return buf;
}

std::string over_memory_limit(uint64_t needed, const std::string& what, uint64_t limit) {
  return "needs about " + format_bytes(needed) + " for " + what + ", over the memory limit of " +
         format_bytes(limit) + " (--max-memory raises it)";
}

}  // namespace ct
