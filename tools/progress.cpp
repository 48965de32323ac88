#include "progress.h"

#include <unistd.h>

#include <algorithm>

namespace crowdik {

Progress::Progress(std::string label, std::uint32_t frames, std::size_t humanoids)
    : label_(std::move(label)),
      frames_(std::max(frames, 1u)),
      humanoids_(humanoids),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::Frame(std::uint32_t done, const std::string& note, double once) {
  const auto now = std::chrono::steady_clock::now();
  const bool last = done >= frames_;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double solving = std::max(seconds - once, 0.0);
  const double rate = solving > 0.0 ? static_cast<double>(humanoids_) * done / solving : 0.0;
  const double left = done > 0 ? solving / done * (frames_ - done) : 0.0;
  if (terminal_) {
    if (!last && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(static_cast<double>(kWidth) * done / frames_);
    std::fprintf(stderr, "\r%s [%s%s] frame %u/%u, %.0f humanoids/s, %.0f s left, %s\033[K",
                 label_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), done, frames_,
                 rate, left, note.c_str());
    open_ = !last;
    if (last) std::fputc('\n', stderr);
    return;
  }
  const std::uint32_t every = std::max(frames_ / 10u, 1u);
  if (done % every == 0 || last)
    std::fprintf(stderr, "%s: frame %u of %u, %.0f humanoids/s, %.1f s, %.0f s left, %s\n",
                 label_.c_str(), done, frames_, rate, seconds, left, note.c_str());
}

void Progress::Close() {
  if (open_) std::fputc('\n', stderr);
  open_ = false;
}

}  // namespace crowdik
