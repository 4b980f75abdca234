#include "tools/conetrace/output_paths.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <system_error>

#include "core/util/atomic_file.h"
#include "tools/conetrace/commands.h"

namespace ct::cli {

namespace fs = std::filesystem;

namespace {

fs::path directory_of(const std::string& path) {
  const fs::path p(path);
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

std::string reason(int err) { return std::error_code(err, std::generic_category()).message(); }

[[noreturn]] void refuse(const NamedPath& out, const std::string& why) {
  throw UsageError(out.what + " " + out.path + ": " + why);
}

// What a path names, for comparing two of them.
struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  fs::path resolved;  // absolute, symlinks resolved as far as the path exists
  fs::path entry;     // the directory entry a rename replaces: resolved directory / name
};

Identity identify(const std::string& path) {
  Identity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  }
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  id.resolved = fs::weakly_canonical(absolute, ec);
  if (ec) id.resolved = absolute.lexically_normal();
  const fs::path dir = fs::weakly_canonical(absolute.parent_path(), ec);
  id.entry = (ec ? absolute.parent_path().lexically_normal() : dir) / absolute.filename();
  return id;
}

bool same_file(const Identity& a, const Identity& b) {
  if (a.exists && b.exists && a.dev == b.dev && a.ino == b.ino) return true;
  return a.resolved == b.resolved || a.entry == b.entry;
}

}  // namespace

void check_output_path(const NamedPath& out) {
  if (out.path.empty()) refuse(out, "the path is empty");
  struct stat st {};
  if (::stat(out.path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) refuse(out, "is a directory; give a file name");
    // A rename would replace a device or a pipe by a regular file (/dev/null itself).
    if (!S_ISREG(st.st_mode)) refuse(out, "is not a regular file; outputs replace files whole, so write to a file");
  }
  const fs::path dir = directory_of(out.path);
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) refuse(out, "the directory '" + dir.string() + "' does not exist");
    refuse(out, "cannot reach the directory '" + dir.string() + "': " + reason(errno));
  }
  if (!S_ISDIR(st.st_mode)) refuse(out, "'" + dir.string() + "' is not a directory");
  // The temporary is created there and renamed: the directory itself must be writable.
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    refuse(out, "the directory '" + dir.string() + "' is not writable (" + reason(errno) + ")");
  errno = 0;
  const long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (name_max > 0) {
    const std::string name = fs::path(out.path).filename().string();
    const std::string tmp = temporary_name_for(out.path);
    if (static_cast<long>(name.size()) > name_max)
      refuse(out, "the file name is " + std::to_string(name.size()) + " bytes, over the directory's limit of " +
                      std::to_string(name_max));
    if (static_cast<long>(tmp.size()) > name_max)
      refuse(out, "the file name is too long for its temporary '" + tmp + "' (" + std::to_string(tmp.size()) +
                      " bytes, over the directory's limit of " + std::to_string(name_max) + "); shorten it by " +
                      std::to_string(tmp.size() - name_max));
  }
}

void check_no_aliases(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  std::vector<Identity> in_ids, out_ids;
  for (const NamedPath& p : inputs) in_ids.push_back(identify(p.path));
  for (const NamedPath& p : outputs) out_ids.push_back(identify(p.path));
  for (size_t o = 0; o < outputs.size(); ++o) {
    for (size_t i = 0; i < inputs.size(); ++i)
      if (same_file(out_ids[o], in_ids[i]))
        refuse(outputs[o], "is the same file as " + inputs[i].what + " " + inputs[i].path +
                               "; an output must not overwrite an input");
    for (size_t e = 0; e < o; ++e)
      if (same_file(out_ids[o], out_ids[e]))
        refuse(outputs[o],
               "is the same file as " + outputs[e].what + " " + outputs[e].path + "; give each output its own file");
  }
}

}  // namespace ct::cli
