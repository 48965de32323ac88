// Joint limits in the humanoid kernel against the CPU reference: a crowd whose thighs the
// animation twists past the default rig's +-30 degree twist limit comes out within it on both
// solvers, bit for bit.
#include "humanoid_vk_support.h"

#include <crowdik/crowd.h>
#include <crowdik/terrains.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace {

// Joint j's twist about its bone to `child` in `parent`'s frame (docs/ALGORITHM.md,
// ClampTwist), in degrees.
double TwistDegrees(const JointPose& parent, const JointPose& joint, const JointPose& child) {
  const glm::dquat frame(parent.rotation_ws);
  const glm::dquat local = glm::conjugate(frame) * glm::dquat(joint.rotation_ws);
  const glm::dvec3 a = glm::conjugate(frame) * glm::normalize(glm::dvec3(child.position_ws) -
                                                              glm::dvec3(joint.position_ws));
  double h = glm::dot(glm::dvec3(local.x, local.y, local.z), a), w = local.w;
  if (w < 0.0) h = -h, w = -w;
  return 2.0 * std::atan2(h, w) * 180.0 / std::numbers::pi;
}

}  // namespace

TEST_CASE("Thighs twisted past their twist limit come out within it on both solvers",
          "[humanoid-equivalence]") {
  const Terrain terrain = PlaneTerrain(20.0f, 20.0f, 0.1f);
  const Rig& rig = DefaultHumanoidRig();
  CrowdDesc desc;
  desc.count = 64;
  desc.seed = 31;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  Animation a;
  AnimateCrowd(rig, terrain, walkers, 1.3f, 0.0f, a.humanoids, a.locals, a.targets);
  const std::size_t joints = rig.joints.size();
  const int pelvis = rig.JointIndex("pelvis");
  const int thigh[2] = {rig.JointIndex("thigh_l"), rig.JointIndex("thigh_r")};
  const int calf[2] = {rig.JointIndex("calf_l"), rig.JointIndex("calf_r")};
  REQUIRE(std::min({pelvis, thigh[0], thigh[1], calf[0], calf[1]}) >= 0);
  // Twists of -90 to 90 degrees about each thigh's bone (its frame's -y at rest).
  for (std::size_t h = 0; h < walkers.size(); ++h)
    for (int leg = 0; leg < 2; ++leg) {
      const float degrees = -90.0f + 180.0f * static_cast<float>((h * 2 + leg) % 37) / 36.0f;
      glm::quat& local = a.locals[h * joints + static_cast<std::size_t>(thigh[leg])];
      local = local * glm::angleAxis(degrees * std::numbers::pi_v<float> / 180.0f,
                                     glm::vec3(0.0f, -1.0f, 0.0f));
    }
  Side cpu_side(rig, walkers.size()), vk_side(rig, walkers.size());
  SolveCpu(rig, terrain, a, cpu_side);
  SolveVk(SharedDefaultSolver(terrain), rig, terrain, a, vk_side);
  HumanoidDifference d;
  d.Add(cpu_side, vk_side);
  RequireAgreement(SharedHumanoidContext(), d);
  double most = 0.0;
  for (std::size_t h = 0; h < walkers.size(); ++h)
    for (int leg = 0; leg < 2; ++leg) {
      const JointPose* p = vk_side.poses.data() + h * joints;
      most = std::max(most, std::abs(TwistDegrees(p[pelvis], p[thigh[leg]], p[calf[leg]])));
    }
  std::printf("thigh twists of up to 90 degrees animated: at most %.6f degrees solved\n", most);
  CHECK(most <= 30.0 + 1e-3);
  CHECK(most >= 30.0 - 1e-3);  // some were clamped
}
