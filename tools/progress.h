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
  // Frame `done` (1-based) is solved; `note` ends the line ("3 mismatching so far"). `once`:
  // seconds of the run so far spent on work the later frames do not repeat (a check of the
  // first frames), left out of the rate and the time left.
  void Frame(std::uint32_t done, const std::string& note, double once = 0.0);
  // Ends a bar drawn in place before the run's end, so that a message printed next (an error)
  // starts on a line of its own.
  void Close();

 private:
  std::string label_;
  std::uint32_t frames_;
  std::size_t humanoids_;
  bool terminal_;
  bool open_ = false;  // a bar is drawn and its line not ended
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace crowdik
