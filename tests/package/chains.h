// A small chain batch written by hand, as a user would: chains of 3 to 7 joints along x, each
// reaching for a target beside its tip (test support, which makes such batches for the suite,
// is not installed).
#pragma once

#include <crowdik/chain.h>

#include <vector>

struct HandMadeChains {
  std::vector<crowdik::Chain> chains;
  std::vector<crowdik::Joint> joints;
  crowdik::ChainBatch Batch() const { return {chains, joints, {}}; }
};

inline HandMadeChains MakeChains(unsigned count) {
  HandMadeChains set;
  const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  for (unsigned c = 0; c < count; ++c) {
    const unsigned n = 3 + c % 5;
    crowdik::Chain chain{};
    chain.joint_offset = static_cast<unsigned>(set.joints.size());
    chain.joint_count = n;
    chain.effector = n - 1;
    chain.max_iterations = 64;
    chain.target_position_ws =
        glm::vec3(0.5f * static_cast<float>(n - 1), 0.3f, 0.2f + 0.001f * static_cast<float>(c));
    chain.tolerance = 1e-4f;
    chain.target_rotation_ws = identity;
    chain.root_parent_rotation_ws = identity;
    chain.ik_weight = 1.0f;
    set.chains.push_back(chain);
    for (unsigned j = 0; j < n; ++j)
      set.joints.push_back(
          {glm::vec3(static_cast<float>(j), 0.0f, 0.0f), identity, 0.0f, CROWDIK_NO_LIMIT});
  }
  return set;
}
