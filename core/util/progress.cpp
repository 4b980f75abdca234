#include "core/util/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace ct {

bool Progress::stderr_is_terminal() {
  const char* term = std::getenv("TERM");
  return ::isatty(STDERR_FILENO) && !(term && std::strcmp(term, "dumb") == 0);
}

Progress::Progress(std::string label, uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total ? total : 1), enabled_(enabled) {}

Progress::~Progress() { finish(); }

void Progress::advance(uint64_t units) {
  const uint64_t done = done_.fetch_add(units) + units;
  if (!enabled_) return;
  std::unique_lock<std::mutex> lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another thread is drawing: skip, never wait
  const double now = clock_.seconds();
  if (now - last_draw_ < 0.1) return;
  last_draw_ = now;
  draw(done, false);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  std::lock_guard<std::mutex> lock(draw_mutex_);
  finished_ = true;
  draw(done_.load(), true);
}

void Progress::draw(uint64_t done, bool final) {
  const double frac = static_cast<double>(done) / static_cast<double>(total_);
  const int width = 30;
  const int filled = static_cast<int>(frac * width + 0.5);
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = 0;
  const double t = clock_.seconds();
  const double eta = frac > 0 ? t * (1 - frac) / frac : 0;
  std::fprintf(stderr, "\r%s [%s] %5.1f%%  %.1fs elapsed, %.1fs left ", label_.c_str(), bar, 100 * frac, t,
               final ? 0.0 : eta);
  if (final) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace ct
