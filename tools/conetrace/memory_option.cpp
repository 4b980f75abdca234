// --max-memory on `compare`: the limit that every estimate is checked against
// (core/util/resource_limits.h), with the help of `render`'s, from the shared option table.
#include "tools/conetrace/commands.h"

namespace ct::cli {

void add_max_memory_option(CLI::App* command, std::string& value) {
  command->add_option("--max-memory", value, api::find_option("max_memory")->help);
}

}  // namespace ct::cli
