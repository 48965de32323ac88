// The batch `crowdik chains` solves: seeded random limbs of the kinds a user's chains have
// (bent limbs, reachable and unreachable targets, poles, hinges, orientation targets). The
// suites' wider and degenerate batches are test support (tests/support/scenarios.h).
#pragma once

#include <crowdik/chain.h>

#include <cstdint>
#include <vector>

namespace crowdik {

// A batch that owns its storage.
struct RandomChainSet {
  std::vector<Chain> chains;
  std::vector<Joint> joints;
  std::vector<JointLimit> limits;

  ChainBatch Batch() const { return {chains, joints, limits}; }
};

// `count` chains of 2 to `max_joints` joints (<= CROWDIK_MAX_JOINTS), the same for the same
// seed on every machine.
RandomChainSet MakeRandomChains(std::uint32_t count, std::uint64_t seed, std::uint32_t max_joints);

}  // namespace crowdik
