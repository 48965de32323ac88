// WorldToLocal (crowdik/humanoid.h): the local transforms it returns pose the solved world pose
// again by forward kinematics, recomposed here with GLM.
#include "humanoid_test_support.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <vector>

TEST_CASE("WorldToLocal's local transforms recompose the solved world poses",
          "[humanoid][world-to-local]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = DefaultHumanoidRig();
  CrowdDesc desc;
  desc.count = 32;
  desc.seed = 77;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  const std::size_t joints = rig.joints.size();
  std::vector<glm::quat> rotations(joints);
  std::vector<glm::vec3> translations(joints);
  double worst_position = 0.0, worst_angle = 0.0, worst_norm = 0.0;
  for (float time : {0.0f, 0.8f, 2.9f}) {
    const Frame f = Animate(rig, t, walkers, time, 0.0f);
    const Solved s = Solve(rig, t, f, 2);
    for (std::size_t h = 0; h < walkers.size(); ++h) {
      const std::span<const JointPose> world(&s.poses[h * joints], joints);
      WorldToLocal(rig, world, rotations, translations);
      std::vector<glm::quat> q(joints);
      std::vector<glm::vec3> p(joints);
      for (std::size_t j = 0; j < joints; ++j) {
        worst_norm =
            std::max(worst_norm, std::abs(1.0 - static_cast<double>(glm::length(rotations[j]))));
        const std::uint32_t parent = rig.joints[j].parent;
        q[j] = parent == CROWDIK_NO_PARENT ? rotations[j] : q[parent] * rotations[j];
        p[j] =
            parent == CROWDIK_NO_PARENT ? translations[j] : p[parent] + q[parent] * translations[j];
        worst_position =
            std::max(worst_position, static_cast<double>(glm::length(p[j] - world[j].position_ws)));
        worst_angle =
            std::max(worst_angle, static_cast<double>(QuatDifference(q[j], world[j].rotation_ws)));
      }
      // A non-root joint's translation is its bone: the rig's offset at the humanoid's scale.
      for (std::size_t j = 1; j < joints; ++j)
        CHECK(glm::length(translations[j]) ==
              Approx(glm::length(rig.joints[j].offset_ls) * f.humanoids[h].scale).epsilon(1e-4));
    }
  }
  std::printf("world to local and back: position %.3g m, rotation component %.3g, |q| - 1 %.3g\n",
              worst_position, worst_angle, worst_norm);
  CHECK(worst_position <= 2e-6);
  CHECK(worst_angle <= 2e-6);
  CHECK(worst_norm <= 1e-6);
}
