// The `crowdik crowd` subcommand: the built-in scene, a crowd walking over the demo course on
// the Vulkan device, checked against the CPU reference frame by frame (run.h), and the pictures
// of crowd_pictures.h.
#pragma once

#include <crowdik/vk.h>

#include <cstdint>
#include <string>

namespace crowdik {

struct CrowdOptions {
  std::uint32_t count = 10000;  // humanoids in the crowd
  std::uint32_t frames = 240;   // at 60 frames per second
  std::uint64_t seed = 1;
  std::uint32_t sample = 64;  // the first `sample` humanoids are checked on the CPU every frame
  std::string out_dir = "crowdik_pictures";
  std::string glb;                // when set: the solved walk of the first glb_count humanoids
  std::uint32_t glb_count = 100;  // as a .glb (crowdik/gltf.h)
  bool viewer = false;            // and the viewer page beside it (viewer_page.h)
  std::string bvh;                // when set: the solved walk of humanoid 0 as BVH
  vk::ContextDesc device;
};

// Runs the crowd and writes the pictures; prints the device, the agreement with the CPU
// reference and the throughputs. Returns 0, 1 on an error (its message on stderr), or 2 when
// a lavapipe device disagreed with the CPU reference on any bit.
int RunCrowd(const CrowdOptions& options);

}  // namespace crowdik
