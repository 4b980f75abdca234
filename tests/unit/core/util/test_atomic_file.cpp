#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/util/atomic_file.h"

namespace ct {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const fs::path d = fs::temp_directory_path() / ("conetrace-atomic-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path().string());
  return found;
}

TEST(AtomicFile, WritesAndReplacesWhole) {
  const fs::path p = scratch_dir() / "replace.json";
  write_file_atomically(p.string(), std::string_view("first version, longer than the second\n"));
  write_file_atomically(p.string(), std::string_view("second\n"));
  EXPECT_EQ(contents(p), "second\n");
  EXPECT_TRUE(temporaries_in(p.parent_path()).empty());
}

TEST(AtomicFile, EmptyContentIsAFile) {
  const fs::path p = scratch_dir() / "empty.txt";
  write_file_atomically(p.string(), std::string_view(""));
  EXPECT_TRUE(fs::is_regular_file(p));
  EXPECT_EQ(fs::file_size(p), 0u);
}

// A write that the file system refuses part-way (here the file-size limit, which makes
// write(2) return short and then EFBIG, as a full disk returns short and then ENOSPC).
TEST(AtomicFile, FailedWriteKeepsTheOldFileAndLeavesNoTemporary) {
  const fs::path dir = scratch_dir();
  const fs::path p = dir / "precious.png";
  write_file_atomically(p.string(), std::string_view("precious"));
  const std::string big(1 << 20, 'x');
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    write_file_atomically(p.string(), big);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(message.find("cannot write " + p.string()), std::string::npos) << message;
  EXPECT_EQ(contents(p), "precious");
  EXPECT_TRUE(temporaries_in(dir).empty());
}

TEST(AtomicFile, MissingDirectoryFailsWithItsName) {
  const fs::path p = scratch_dir() / "no-such-dir" / "out.exr";
  try {
    write_file_atomically(p.string(), std::string_view("x"));
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, StaleTemporaryOfTheSamePidIsNotReused) {
  const fs::path dir = scratch_dir();
  const fs::path p = dir / "stale.txt";
  // The first name this process would use, left by an earlier process with our pid.
  const fs::path stale = dir / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-0");
  std::ofstream(stale) << "someone else's";
  write_file_atomically(p.string(), std::string_view("new"));
  EXPECT_EQ(contents(p), "new");
  EXPECT_EQ(contents(stale), "someone else's");
  fs::remove(stale);
}

TEST(AtomicFile, TemporaryNameIsHiddenAndLongest) {
  const std::string name = temporary_name_for("some/dir/image.exr");
  EXPECT_EQ(name.rfind(".image.exr.tmp-", 0), 0u) << name;
  EXPECT_EQ(name.find('/'), std::string::npos) << name;
  EXPECT_EQ(name.substr(name.size() - 3), "-99") << name;
}

TEST(AtomicFile, RemovingLiveTemporariesWithNoneIsHarmless) {
  remove_live_temporaries();
  const fs::path p = scratch_dir() / "after.txt";
  write_file_atomically(p.string(), std::string_view("ok"));
  EXPECT_EQ(contents(p), "ok");
}

}  // namespace
}  // namespace ct
