// The `crowdik chains` subcommand: a seeded batch of random chains solved on the Vulkan device
// and by the CPU reference, compared bit for bit.
#pragma once

#include <crowdik/layout.h>
#include <crowdik/vk.h>

#include <cstdint>

namespace crowdik {

struct ChainsOptions {
  std::uint32_t count = 100000;  // chains in the batch
  std::uint64_t seed = 1;
  std::uint32_t max_joints = CROWDIK_MAX_JOINTS;  // the longest chain (the shortest has 2)
  unsigned threads = 0;                           // of the CPU reference; 0: all hardware threads
  vk::ContextDesc device;
};

// Solves the batch on both; prints the device, how many chains matched bit for bit and each
// one's throughput. Returns 0, 1 on an error (its message on stderr), or 2 when a lavapipe
// device disagreed with the CPU reference on any bit.
int RunChains(const ChainsOptions& options);

}  // namespace crowdik
