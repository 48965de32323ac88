// The pictures of `crowdik crowd`: small scenes solved by the Vulkan kernel (and checked bit
// for bit against the CPU reference), drawn as PNG files with cairo.
#pragma once

#include <crowdik/vk.h>

#include <cstddef>
#include <string>
#include <vector>

namespace crowdik {

struct PictureReport {
  std::vector<std::string> files;   // the PNG files written, in order
  std::size_t humanoid_frames = 0;  // humanoid-frames of the scenes, solved by both solvers
  std::size_t mismatches = 0;       // of them, those where any output bit differs
};

// Solves the picture scenes on a humanoid solver of their own (the default rig, on `context`)
// and with the CPU reference: a humanoid walking the course's stairs, one walking its slopes,
// and one standing with a foot on a box too high for a straight leg. Writes crowd_stairs.png,
// crowd_slope.png, foot_step_edge.png and folded_leg.png into `out_dir` (created when
// missing). Returns a solver's error or kIo naming a file that cannot be written.
Error WriteCrowdPictures(vk::Context& context, const std::string& out_dir, PictureReport& report);

}  // namespace crowdik
