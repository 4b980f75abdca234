#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ct {

namespace {

// A stale temporary of an earlier process with our pid makes O_EXCL fail: try the next
// suffix, up to this many.
constexpr int kMaxAttempts = 100;

// The temporaries being written now, in a fixed array so that a signal handler can walk it
// without allocating or locking. `taken` reserves a slot for one writer; `live` says that
// `path` is complete and may exist on disk.
struct LiveTemporary {
  std::atomic<bool> taken{false};
  std::atomic<bool> live{false};
  char path[PATH_MAX];
};
constexpr int kMaxLiveTemporaries = 8;
LiveTemporary g_live[kMaxLiveTemporaries];

std::string system_reason(int err) { return std::error_code(err, std::generic_category()).message(); }

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error("cannot write " + path + ": " + what + (what.empty() ? "" : ": ") + system_reason(err));
}

std::filesystem::path directory_of(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
}

std::string temporary_name(const std::string& path, int attempt) {
  // Hidden, and unique per process and attempt.
  return "." + std::filesystem::path(path).filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
         std::to_string(attempt);
}

// Owns one slot of g_live and the temporary it names: the destructor removes the file
// unless commit() renamed it, so every failure path (exceptions included) cleans up.
class Temporary {
 public:
  explicit Temporary(const std::string& target) : target_(target) {
    for (LiveTemporary& s : g_live) {
      bool expected = false;
      if (s.taken.compare_exchange_strong(expected, true)) {
        slot_ = &s;
        break;
      }
    }
    if (!slot_) throw std::runtime_error("cannot write " + target + ": too many files being written at once");
  }
  ~Temporary() {
    if (fd_ >= 0) ::close(fd_);
    if (slot_->live.load()) ::unlink(slot_->path);
    slot_->live.store(false);
    slot_->taken.store(false);
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;

  // Creates the temporary (O_EXCL) beside the target; returns its descriptor.
  int create() {
    const std::filesystem::path dir = directory_of(target_);
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
      const std::string tmp = (dir / temporary_name(target_, attempt)).string();
      if (tmp.size() >= sizeof(slot_->path)) fail(target_, "the temporary's path is too long", ENAMETOOLONG);
      std::memcpy(slot_->path, tmp.c_str(), tmp.size() + 1);
      // Live before it exists: a signal between open and the store must not miss it.
      slot_->live.store(true);
      fd_ = ::open(slot_->path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ >= 0) return fd_;
      const int err = errno;
      slot_->live.store(false);
      if (err != EEXIST) fail(target_, "cannot create " + tmp, err);
    }
    fail(target_, "every temporary name is taken", EEXIST);
  }

  // Closes the descriptor, reporting what close says (NFS reports write errors there).
  void close() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail(target_, "close", errno);
  }

  void commit() {
    if (::rename(slot_->path, target_.c_str()) != 0) fail(target_, "cannot rename the temporary onto it", errno);
    slot_->live.store(false);
  }

 private:
  std::string target_;
  LiveTemporary* slot_ = nullptr;
  int fd_ = -1;
};

void write_all(int fd, const std::string& path, const char* p, size_t left) {
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, "", errno);
    }
    if (n == 0) fail(path, "the file system accepted no more bytes", ENOSPC);
    p += n;
    left -= static_cast<size_t>(n);
  }
}

void sync_directory(const std::string& path) {
  const int dfd = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) fail(path, "cannot open its directory to sync it", errno);
  // Some file systems cannot sync a directory (EINVAL): the rename is then as durable as
  // they make it.
  const int rc = ::fsync(dfd);
  const int err = errno;
  ::close(dfd);
  if (rc != 0 && err != EINVAL) fail(path, "cannot sync its directory", err);
}

}  // namespace

void write_file_atomically(const std::string& path, const void* data, size_t size) {
  Temporary tmp(path);
  const int fd = tmp.create();
  write_all(fd, path, static_cast<const char*>(data), size);
  // A full disk can also surface only here (delayed allocation, NFS).
  if (::fsync(fd) != 0) fail(path, "fsync", errno);
  tmp.close();
  tmp.commit();
  sync_directory(path);
}

std::string temporary_name_for(const std::string& path) { return temporary_name(path, kMaxAttempts - 1); }

void remove_live_temporaries() noexcept {
  for (LiveTemporary& s : g_live)
    if (s.live.load()) ::unlink(s.path);
}

}  // namespace ct
