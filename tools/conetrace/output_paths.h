// Output paths are checked before any work, as input errors (exit 2): a typo or an
// unwritable directory must not cost a render, and no output may overwrite an input or
// another output of the same run.
#pragma once

#include <string>
#include <vector>

namespace ct::cli {

// A path as the user gave it, with the option (or role) that named it, for messages.
struct NamedPath {
  std::string what;  // "-o", "--stats", "--json", "the scene", ...
  std::string path;
};

// Throws UsageError when `out.path` cannot be written through core/atomic_file: its
// directory is missing, not a directory or not writable; the target is a directory or
// not a regular file; or the file name or its temporary's exceeds the directory's NAME_MAX.
void check_output_path(const NamedPath& out);

// Throws UsageError when an output is the same file as an input or as another output:
// by device and inode where both exist, by normalised path (symlinks resolved, `./x` is
// `x`) otherwise.
void check_no_aliases(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

}  // namespace ct::cli
