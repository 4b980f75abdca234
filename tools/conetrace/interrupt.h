// SIGINT and SIGTERM. The first one while the image renders asks the tile loops to stop,
// so that the CLI can write the finished tiles (NAME.partial.exr) and exit 128 + signal;
// any other (a second one, or one outside the render) removes the temporaries being
// written and exits at once with 128 + signal.
#pragma once

#include <atomic>

namespace ct::cli {

void install_interrupt_handlers();

// Between these, the first signal only cancels (the flag render() polls per tile).
void begin_cancellable_render();
void end_cancellable_render();
const std::atomic<bool>* render_cancel_flag();

// The signal that interrupted the run (SIGINT, SIGTERM), or 0.
int interrupting_signal();

}  // namespace ct::cli
