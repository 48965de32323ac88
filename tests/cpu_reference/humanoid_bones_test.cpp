// Bone lengths in crowdik::cpu::SolveHumanoids: every bone keeps its rest length times the scale
// over a walking crowd.
#include "humanoid_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <vector>

TEST_CASE("Every bone keeps its rest length times the scale", "[humanoid][bones]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = DefaultHumanoidRig();
  CrowdDesc desc;
  desc.count = 48;
  desc.seed = 5;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  const std::size_t joints = rig.joints.size();
  double worst = 0.0, sum = 0.0;
  std::size_t count = 0;
  for (float time : {0.0f, 1.1f, 2.35f, 4.0f, 6.5f}) {
    const Frame f = Animate(rig, t, walkers, time, 0.0f);
    const Solved s = Solve(rig, t, f, 2);
    for (std::size_t h = 0; h < walkers.size(); ++h)
      for (std::size_t j = 1; j < joints; ++j) {
        const double rest = glm::length(rig.joints[j].offset_ls) * f.humanoids[h].scale;
        const double got = glm::length(s.poses[h * joints + j].position_ws -
                                       s.poses[h * joints + rig.joints[j].parent].position_ws);
        const double e = std::abs(got - rest) / rest;
        worst = std::max(worst, e);
        sum += e;
        ++count;
      }
  }
  std::printf("bone lengths over %zu bones: largest relative error %.3g, mean %.3g\n", count, worst,
              sum / static_cast<double>(count));
  CHECK(worst <= 1e-4);
}
