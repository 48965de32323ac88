// Helpers shared by the tests of the humanoid part of the CPU reference (humanoid_*_test.cpp):
// frames of the crowd animation solved by crowdik::cpu::SolveHumanoids on the default rig, and
// the sole points of the output. Expected values are computed with GLM and double-precision
// arithmetic, independently of the solver's helpers.
#pragma once

#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <numbers>
#include <vector>
#include "test_support.h"

using namespace crowdik::test;

namespace {

using namespace crowdik;

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// ---- Solving ----------------------------------------------------------------------------------

struct Frame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  std::vector<GroundState> states;
};

struct Solved {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chains;
  std::vector<HumanoidStatus> statuses;
};

inline Frame Animate(const Rig& rig, const Terrain& terrain, const std::vector<Walker>& walkers,
                     float time, float dt) {
  Frame f;
  AnimateCrowd(rig, terrain, walkers, time, dt, f.humanoids, f.locals, f.targets);
  f.states.assign(walkers.size(), GroundState{});
  return f;
}

inline Solved Solve(const Rig& rig, const Terrain& terrain, const Frame& f, unsigned threads = 1) {
  const std::size_t n = f.humanoids.size();
  Solved s{std::vector<JointPose>(n * rig.joints.size()),
           std::vector<ChainStatus>(n * rig.chains.size()), std::vector<HumanoidStatus>(n)};
  const HumanoidBatch batch{&rig, &terrain, f.humanoids, f.locals, f.targets, f.states};
  const Error error = cpu::SolveHumanoids(batch, {s.poses, s.chains, s.statuses}, threads);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return s;
}

inline Walker StandingWalker(glm::vec2 start, float scale = 1.0f) {
  Walker w;
  w.start_xz = start;
  w.heading = 0.0f;
  w.phase = 0.0f;  // time 0: double support, both ankle targets on the floor (no lift)
  w.speed = 1.0f;
  w.stride = 1.25f;
  w.step_height = 0.12f;
  w.scale = scale;
  return w;
}

inline std::uint32_t JointId(const char* name) {
  const int j = DefaultHumanoidRig().JointIndex(name);
  REQUIRE(j >= 0);
  return static_cast<std::uint32_t>(j);
}
inline std::uint32_t ChainOf(const char* name) {
  const int c = DefaultHumanoidRig().ChainIndex(name);
  REQUIRE(c >= 0);
  return static_cast<std::uint32_t>(c);
}

inline const JointPose& PoseOf(const Solved& s, std::size_t humanoid, std::uint32_t joint) {
  return s.poses[humanoid * DefaultHumanoidRig().joints.size() + joint];
}

inline float Ground(const Terrain& t, glm::vec3 p) {
  bool outside = false;
  return TerrainHeight(t, p.x, p.z, outside);
}

// The sole points (heel, toe) of leg chain c under the output foot pose.
inline void SolePoints(const Rig& rig, const Solved& s, std::size_t h, std::uint32_t c, float scale,
                       glm::vec3& heel, glm::vec3& toe) {
  const RigChain& chain = rig.chains[c];
  const JointPose& foot = s.poses[h * rig.joints.size() + chain.joint[chain.effector]];
  heel = foot.position_ws + foot.rotation_ws * (chain.heel_ls * scale);
  toe = foot.position_ws + foot.rotation_ws * (chain.toe_ls * scale);
}

// Lowest clearance of the two sole points of leg chain c above the ground under each.
inline float SoleClearance(const Rig& rig, const Terrain& t, const Solved& s, std::size_t h,
                           std::uint32_t c, float scale) {
  glm::vec3 heel, toe;
  SolePoints(rig, s, h, c, scale, heel, toe);
  return std::min(heel.y - Ground(t, heel), toe.y - Ground(t, toe));
}

}  // namespace
