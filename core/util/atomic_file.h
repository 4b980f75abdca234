// The one way conetrace writes a file (images, stats JSON, compare --json): the target is
// either left as it was or replaced whole, never half-written, and a full disk is an error.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ct {

// Writes `size` bytes to `path` through a temporary in the same directory (created with
// O_EXCL): every write checked (EINTR retried, short writes continued, ENOSPC and the rest
// reported), fsync, close checked, rename onto `path`, then the directory fsynced so that
// the rename survives a crash. The temporary is removed on every failure path. Throws
// std::runtime_error naming `path` and the system's reason.
void write_file_atomically(const std::string& path, const void* data, size_t size);
inline void write_file_atomically(const std::string& path, std::string_view text) {
  write_file_atomically(path, text.data(), text.size());
}

// The longest file name (without directory) this process gives the temporary for `path`:
// output checks compare it with the directory's NAME_MAX before any work.
std::string temporary_name_for(const std::string& path);

// Unlinks every temporary that a write in progress has created. Async-signal-safe (atomic
// loads and unlink only): the CLI's signal handler calls it before _exit.
void remove_live_temporaries() noexcept;

}  // namespace ct
