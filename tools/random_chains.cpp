#include "random_chains.h"

#include "rng.h"

#include <numbers>

namespace crowdik {

RandomChainSet MakeRandomChains(std::uint32_t count, std::uint64_t seed, std::uint32_t max_joints) {
  constexpr float kPi = std::numbers::pi_v<float>;
  detail::Rng rng(seed);
  RandomChainSet set;
  set.chains.reserve(count);
  const JointLimit knee = HingeLimit({1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, -0.75f * kPi, 0.0f);
  set.limits.push_back(knee);
  for (std::uint32_t c = 0; c < count; ++c) {
    Chain chain;
    chain.joint_offset = static_cast<std::uint32_t>(set.joints.size());
    chain.joint_count = rng.Between(2, max_joints);
    chain.effector = chain.joint_count - 1;
    // A limb from a root in a 10 m cube, each bone 5-50 cm, bent a little from the last one.
    glm::vec3 position = 10.0f * rng.InCube();
    glm::vec3 direction = rng.OnSphere();
    float reach = 0.0f;
    for (std::uint32_t j = 0; j < chain.joint_count; ++j) {
      const bool hinged = j > 0 && j + 1 < chain.joint_count && rng.Chance(0.2f);
      set.joints.push_back(
          {position, glm::quat(1.0f, 0.0f, 0.0f, 0.0f), 1.0f, hinged ? 0u : CROWDIK_NO_LIMIT});
      const float length = rng.Range(0.05f, 0.5f);
      const glm::vec3 bend = rng.InBall();
      direction = glm::normalize(direction + 0.5f * bend);
      position += length * direction;
      if (j + 1 < chain.joint_count) reach += length;
    }
    // Targets within 20-120 % of the reach from the root: about a sixth out of reach.
    const glm::vec3 root = set.joints[chain.joint_offset].position_ws;
    const float distance = rng.Range(0.2f, 1.2f);
    chain.target_position_ws = root + distance * reach * rng.OnSphere();
    if (rng.Chance(0.25f)) {
      chain.pole_direction_ws = rng.OnSphere();
      chain.pole_weight = 1.0f;
    }
    if (rng.Chance(0.3f)) chain.orientation_weight = 0.5f;
    set.chains.push_back(chain);
  }
  return set;
}

}  // namespace crowdik
