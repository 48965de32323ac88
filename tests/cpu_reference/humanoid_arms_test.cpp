// Arms and spine in crowdik::cpu::SolveHumanoids: unweighted arms keep the animation's forward
// kinematics, an arm target beyond reach pulls the chest.
#include "humanoid_test_support.h"

#include <algorithm>
#include <cstdio>
#include <glm/geometric.hpp>
#include <vector>

TEST_CASE("Arms with target weight 0 keep the animation's forward kinematics", "[humanoid][arms]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = DefaultHumanoidRig();
  CrowdDesc desc;
  desc.count = 16;
  desc.seed = 77;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  float worst_position = 0.0f, worst_rotation = 0.0f;
  for (float time : {0.0f, 0.7f, 2.9f}) {
    const Frame f = Animate(rig, t, walkers, time, 0.0f);
    const Solved s = Solve(rig, t, f);
    for (std::size_t h = 0; h < walkers.size(); ++h) {
      for (std::uint32_t c = 0; c < chains; ++c) {
        if (rig.chains[c].role != CROWDIK_ROLE_ARM) continue;
        REQUIRE(f.targets[h * chains + c].weight == 0.0f);
        CHECK(s.chains[h * chains + c].flags == 0u);
        CHECK(s.chains[h * chains + c].iterations == 0u);
      }
      // Every joint hanging from the sub-base outside the spine: the arms and clavicles.
      for (std::uint32_t j = 1; j < joints; ++j) {
        const RigJoint& joint = rig.joints[j];
        const bool arm =
            joint.chain != CROWDIK_NO_CHAIN && rig.chains[joint.chain].role == CROWDIK_ROLE_ARM;
        if (!arm && j != JointId("clavicle_l") && j != JointId("clavicle_r")) continue;
        const JointPose& parent = s.poses[h * joints + joint.parent];
        const JointPose& pose = s.poses[h * joints + j];
        const glm::quat q = parent.rotation_ws * f.locals[h * joints + j];
        const glm::vec3 p =
            parent.position_ws + parent.rotation_ws * (joint.offset_ls * f.humanoids[h].scale);
        worst_position = std::max(worst_position, glm::length(pose.position_ws - p));
        worst_rotation = std::max(worst_rotation, QuatDifference(pose.rotation_ws, q));
      }
    }
  }
  std::printf(
      "unweighted arms vs forward kinematics: largest position difference %.3g m, rotation %.3g\n",
      static_cast<double>(worst_position), static_cast<double>(worst_rotation));
  CHECK(worst_position <= 1e-5f);
  CHECK(worst_rotation <= 1e-5f);
}

TEST_CASE("An arm target beyond reach pulls the chest toward it, more with more weight",
          "[humanoid][arms]") {
  const Terrain t = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Rig& base = DefaultHumanoidRig();
  const std::uint32_t arm_l = ChainOf("arm_l"), chest = JointId("chest"), hand = JointId("hand_l");
  const Frame rest = Animate(DefaultHumanoidRig(), t, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  const Solved unpulled = Solve(DefaultHumanoidRig(), t, rest);
  const glm::vec3 chest0 = PoseOf(unpulled, 0, chest).position_ws;
  // 1.2 m ahead of the left shoulder (+x forward, -z left for heading 0): out of the arm's reach.
  const glm::vec3 shoulder = PoseOf(unpulled, 0, JointId("upperarm_l")).position_ws;
  const glm::vec3 goal = shoulder + glm::vec3(1.2f, 0.0f, -0.1f);
  const glm::vec3 toward = glm::normalize(goal - chest0);
  struct Pull {
    float rig_weight, target_weight;
  };
  float previous_along = 0.0f;
  for (const Pull pull : {Pull{0.5f, 0.5f}, Pull{0.5f, 1.0f}, Pull{2.0f, 1.0f}}) {
    Rig rig = base;
    rig.chains[arm_l].weight = pull.rig_weight;
    Frame f = rest;
    f.targets[arm_l].position_ws = goal;
    f.targets[arm_l].weight = pull.target_weight;
    const Solved s = Solve(rig, t, f);
    const glm::vec3 moved = PoseOf(s, 0, chest).position_ws - chest0;
    const float along = glm::dot(moved, toward);
    // The sub-base target asked for: the shortfall of the arm's reach times w / (1 + w).
    const float w = pull.rig_weight * pull.target_weight;
    const float arm_reach = glm::length(base.joints[JointId("lowerarm_l")].offset_ls) +
                            glm::length(base.joints[hand].offset_ls);
    const float shortfall = glm::length(goal - shoulder) - arm_reach;
    const float asked = shortfall * w / (1.0f + w);
    const float hand_gap = glm::length(PoseOf(s, 0, hand).position_ws - goal);
    const float hand_gap0 = glm::length(PoseOf(unpulled, 0, hand).position_ws - goal);
    std::printf(
        "arm pull weight %.2f: chest moved %.4f m toward the target (%.4f m sideways), asked "
        "%.4f m; hand %.4f m from the target (%.4f m unpulled), arm flags %u\n",
        static_cast<double>(w), static_cast<double>(along),
        static_cast<double>(glm::length(moved - toward * along)), static_cast<double>(asked),
        static_cast<double>(hand_gap), static_cast<double>(hand_gap0), s.chains[arm_l].flags);
    CHECK(along > 0.01f);
    CHECK(along > previous_along + 0.005f);
    CHECK(glm::length(moved) <= asked + 0.01f);
    CHECK(hand_gap < hand_gap0 - along * 0.5f);
    CHECK((s.chains[arm_l].flags & CROWDIK_STATUS_UNREACHABLE) != 0);
    previous_along = along;
  }
}
