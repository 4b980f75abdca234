// The memory limit of a run (`--max-memory`) and the estimates checked against it before
// anything large is allocated: a file read whole, the scene's arrays as the loaders grow
// them, the accelerator and the film. A request over the limit is bad input (exit 2) that
// names the limit and the option raising it, instead of a run that swaps or is killed.
#pragma once

#include <cstdint>
#include <string>

namespace ct {

// Half of the machine's physical memory (at least 1 GiB): room for the run while the rest
// of the machine keeps working.
uint64_t default_memory_limit();

// "512M", "8G", "1.5G", "2T", "1000000" (bytes; K, M, G, T are powers of 1024, an
// optional trailing "iB" or "B" is accepted). Throws std::invalid_argument otherwise.
uint64_t parse_byte_size(const std::string& text);

// "1.5 GiB", "300 MiB", "12 KiB", "17 bytes".
std::string format_bytes(uint64_t bytes);

// "needs about 3.2 GiB for WHAT, over the memory limit of 2 GiB (--max-memory raises it)".
std::string over_memory_limit(uint64_t needed, const std::string& what, uint64_t limit);

}  // namespace ct
