// The progress of a run on stderr: on a terminal one line redrawn in place (a bar, the frame,
// humanoids/s, the time left), at most ten times a second; otherwise a plain line at every
// tenth of the run, for logs.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace crowdik {

class Progress {
 public:
  // `label` starts every line; `frames` frames of `humanoids` humanoids each.
  Progress(std::string label, std::uint32_t frames, std::size_t humanoids);
  // Frame `done` (1-based) is solved; `note` ends the line ("3 mismatching so far").
  void Frame(std::uint32_t done, const std::string& note);

 private:
  std::string label_;
  std::uint32_t frames_;
  std::size_t humanoids_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace crowdik
