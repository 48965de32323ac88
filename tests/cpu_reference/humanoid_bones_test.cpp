// Bone lengths in crowdik::cpu::SolveHumanoids: every bone keeps its rest length times the scale
// over a walking crowd.
#include "humanoid_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <tuple>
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

TEST_CASE("A thigh twisted past its twist limit comes out at the limit", "[humanoid][limits]") {
  // The default rig's thighs have a twist range of +-30 degrees about the bone, in the pelvis's
  // frame (rigs/humanoid.json); the animation twists the left thigh by 60 degrees about its bone
  // and the right by -20. The left comes out at 30; the right within 1 degree of its animated
  // -20 (the solve's swings turn it a little).
  const Terrain t = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Rig& rig = DefaultHumanoidRig();
  Frame f = Animate(rig, t, {StandingWalker({0.5f, 0.0f})}, 0.0f, 0.0f);
  const glm::vec3 bone_ls(0.0f, -1.0f, 0.0f);  // thigh to calf at rest, in the thigh's frame
  f.locals[JointId("thigh_l")] *= glm::angleAxis(60.0f * kDegree, bone_ls);
  f.locals[JointId("thigh_r")] *= glm::angleAxis(-20.0f * kDegree, bone_ls);
  const Solved s = Solve(rig, t, f);
  for (const auto& [thigh, calf, expected] :
       {std::tuple{"thigh_l", "calf_l", 30.0}, std::tuple{"thigh_r", "calf_r", -20.0}}) {
    CAPTURE(thigh);
    const glm::dquat pelvis(PoseOf(s, 0, JointId("pelvis")).rotation_ws);
    const glm::dquat local =
        glm::conjugate(pelvis) * glm::dquat(PoseOf(s, 0, JointId(thigh)).rotation_ws);
    const glm::dvec3 bone = glm::normalize(glm::dvec3(PoseOf(s, 0, JointId(calf)).position_ws) -
                                           glm::dvec3(PoseOf(s, 0, JointId(thigh)).position_ws));
    const glm::dvec3 a = glm::conjugate(pelvis) * bone;
    double h = glm::dot(glm::dvec3(local.x, local.y, local.z), a), w = local.w;
    if (w < 0.0) h = -h, w = -w;
    const double degrees = 2.0 * std::atan2(h, w) / kDegree;
    if (expected == 30.0)
      CHECK(degrees == Approx(expected).margin(1e-3));
    else
      CHECK(degrees == Approx(expected).margin(1.0));
  }
}
