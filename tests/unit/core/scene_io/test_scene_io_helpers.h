// Helpers for the scene loader tests: scene text written to a temporary file, and the
// error message a load produces.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/scene.h"

namespace ct::test {

inline std::filesystem::path temp_path() {
  return std::filesystem::temp_directory_path() / ("ct_scene_io_" + std::to_string(::getpid()));
}

// Removes the test files when the test program exits.
struct TempDirCleanup {
  ~TempDirCleanup() {
    std::error_code ec;
    std::filesystem::remove_all(temp_path(), ec);
  }
};
inline TempDirCleanup temp_dir_cleanup;

inline std::string temp_dir() {
  static const std::string dir = [] {
    std::filesystem::create_directories(temp_path());
    return temp_path().string();
  }();
  return dir;
}

// Writes `text` to <temp>/<name> and returns the path.
inline std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The message of the SceneError that loading throws ("" and a test failure if none).
inline std::string load_error(const std::string& path, const SceneLoadOptions& o = {}) {
  try {
    load_scene(path, o);
  } catch (const SceneError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a SceneError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << path << " loaded without an error";
  return {};
}

inline std::string data_path(const std::string& name) { return std::string(CT_SOURCE_DIR) + "/tests/data/" + name; }

}  // namespace ct::test

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "expected to find \"" << (needle) << "\" in:\n" \
      << (haystack)
