// One progress reporter counted in work units: a bar on stderr when stderr is a terminal,
// silent otherwise (batch logs stay clean). Thread-safe; redraws at most ten times a second.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "core/util/stats.h"

namespace ct {

class Progress {
 public:
  Progress(std::string label, uint64_t total, bool enabled);
  ~Progress();
  void advance(uint64_t units);
  void finish();
  // True when stderr is a terminal (and TERM is not "dumb").
  static bool stderr_is_terminal();

 private:
  void draw(uint64_t done, bool final);

  std::string label_;
  uint64_t total_;
  bool enabled_;
  std::atomic<uint64_t> done_{0};
  std::mutex draw_mutex_;
  Stopwatch clock_;
  double last_draw_ = -1;
  bool finished_ = false;
};

}  // namespace ct
