// crowdik/compare.h: element-by-element comparison of two solves of the same batch: a device's
// kernel checked against the CPU reference, every output bit.
#pragma once

#include <crowdik/chain.h>
#include <crowdik/humanoid.h>

#include <cstddef>

namespace crowdik {

struct OutputDifference {
  std::size_t chains = 0;            // chains compared
  std::size_t chains_differing = 0;  // chains with any bit of any output different
  std::size_t iteration_mismatches = 0;
  std::size_t flag_mismatches = 0;
  float max_position = 0.0f;    // largest |a - b| of a joint position component, metres
  float max_rotation = 0.0f;    // largest |a - b| of a rotation component
  float max_distance = 0.0f;    // largest |a - b| of ChainStatus::distance
  std::size_t worst_chain = 0;  // the chain with max_position

  bool BitIdentical() const { return chains_differing == 0; }
};

// Compares every pose of every chain and every status field, bit for bit (two NaNs with the
// same bits are equal, as an invalid chain's copied input may hold one). Requires both outputs
// to be sized for the batch.
OutputDifference CompareOutputs(const ChainBatch& batch, const ChainOutput& a,
                                const ChainOutput& b);

// Of the first `count` humanoids of two solves on `rig`, those whose poses, chain statuses or
// humanoid status differ in any bit. Requires both outputs to hold `count` humanoids at least.
std::size_t HumanoidsDiffering(const Rig& rig, const HumanoidOutput& a, const HumanoidOutput& b,
                               std::size_t count);

}  // namespace crowdik
