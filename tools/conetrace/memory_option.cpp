// --max-memory, shared by `render` and `compare`: the limit that every estimate is checked
// against (core/util/resource_limits.h).
#include "core/util/resource_limits.h"
#include "tools/conetrace/commands.h"

namespace ct::cli {

void add_max_memory_option(CLI::App* command, std::string& value) {
  command->add_option("--max-memory", value,
                      "Memory the run may use, e.g. 512M or 8G (default: half the physical memory, " +
                          format_bytes(default_memory_limit()) +
                          " here). Files read whole, the scene, the accelerator and the film are "
                          "estimated against it before they are built; a run that needs more exits 2");
}

uint64_t max_memory_bytes(const std::string& value) {
  if (value.empty()) return default_memory_limit();
  try {
    return parse_byte_size(value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--max-memory: ") + e.what());
  }
}

}  // namespace ct::cli
