// Helpers shared by the tests of the humanoid kernel (vk::HumanoidSolver): a context and solver,
// one solver's side of a run fed its own ground states, the element-by-element differences of two
// solves, the shipped rigs and the crowds and arm targets the tests solve.
#pragma once

#include <crowdik/crowd.h>
#include <crowdik/humanoid_solver.h>
#include <crowdik/vk.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <glm/gtc/quaternion.hpp>
#include <memory>
#include <string>
#include <vector>
#include "test_support.h"

using namespace crowdik;

using namespace crowdik::test;

namespace crowdik::test {

// The context that the humanoid tests of host_tests share, and the default rig's solver on it
// (default HumanoidSolverDesc), created once and pointed at `terrain` (SetTerrain) at each call
// (humanoid_vk_support.cpp): the walks and scenes of several tests need the same kernel, and
// under AddressSanitizer (scripts/dev.sh test) lavapipe takes 25-40 s to build one.
vk::Context& SharedHumanoidContext();
vk::HumanoidSolver& SharedDefaultSolver(const Terrain& terrain);

}  // namespace crowdik::test

namespace {

constexpr float kDt = 1.0f / 60.0f;

inline std::unique_ptr<vk::Context> MakeHumanoidContext() {
  std::unique_ptr<vk::Context> context;
  const Error error = vk::Context::Create({}, context);
  INFO(error.message);
  REQUIRE(context);
  return context;
}

inline std::unique_ptr<vk::HumanoidSolver> MakeHumanoidSolver(
    vk::Context& context, const Terrain& terrain, const Rig& rig = DefaultHumanoidRig(),
    const vk::HumanoidSolverDesc& desc = {}) {
  std::unique_ptr<vk::HumanoidSolver> solver;
  const Error error = vk::HumanoidSolver::Create(context, rig, terrain, desc, solver);
  INFO(error.message);
  REQUIRE(solver);
  return solver;
}

// One solver's side of a run: its outputs and the ground states it feeds itself.
struct Side {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chains;
  std::vector<HumanoidStatus> statuses;
  std::vector<GroundState> states;

  Side(const Rig& rig, std::size_t n)
      : poses(n * rig.joints.size()), chains(n * rig.chains.size()), statuses(n), states(n) {}
  HumanoidOutput View() { return {poses, chains, statuses}; }
  void FeedBack() {
    for (std::size_t h = 0; h < statuses.size(); ++h) states[h] = statuses[h].state;
  }
};

struct Animation {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
};

inline void SolveCpu(const Rig& rig, const Terrain& t, const Animation& a, Side& side) {
  const HumanoidBatch batch{&rig, &t, a.humanoids, a.locals, a.targets, side.states};
  const Error error = cpu::SolveHumanoids(batch, side.View(), 0);
  INFO(error.message);
  REQUIRE_FALSE(error);
}

inline void SolveVk(vk::HumanoidSolver& solver, const Rig& rig, const Terrain& t,
                    const Animation& a, Side& side) {
  const HumanoidBatch batch{&rig, &t, a.humanoids, a.locals, a.targets, side.states};
  const Error error = solver.Solve(batch, side.View());
  INFO(error.message);
  REQUIRE_FALSE(error);
}

// Element-by-element differences of two solves of the same frames.
struct HumanoidDifference {
  std::size_t humanoids = 0, joints = 0, chains = 0;
  std::size_t poses_differing = 0, chains_differing = 0, statuses_differing = 0;
  std::size_t chain_flag_mismatches = 0, iteration_mismatches = 0, humanoid_flag_mismatches = 0;
  float max_position = 0.0f, max_rotation = 0.0f, max_distance = 0.0f, max_state = 0.0f;

  bool BitIdentical() const {
    return poses_differing == 0 && chains_differing == 0 && statuses_differing == 0;
  }
  void Add(const Side& a, const Side& b) {
    humanoids += a.statuses.size();
    joints += a.poses.size();
    chains += a.chains.size();
    for (std::size_t i = 0; i < a.poses.size(); ++i) {
      const JointPose &p = a.poses[i], &q = b.poses[i];
      if (std::memcmp(&p, &q, sizeof(JointPose)) == 0) continue;
      ++poses_differing;
      for (int k = 0; k < 3; ++k)
        max_position = std::max(max_position, std::abs(p.position_ws[k] - q.position_ws[k]));
      for (int k = 0; k < 4; ++k)
        max_rotation = std::max(max_rotation, std::abs(p.rotation_ws[k] - q.rotation_ws[k]));
    }
    for (std::size_t i = 0; i < a.chains.size(); ++i) {
      const ChainStatus &p = a.chains[i], &q = b.chains[i];
      if (std::memcmp(&p, &q, sizeof(ChainStatus)) == 0) continue;
      ++chains_differing;
      chain_flag_mismatches += p.flags != q.flags;
      iteration_mismatches += p.iterations != q.iterations;
      max_distance = std::max(max_distance, std::abs(p.distance - q.distance));
    }
    for (std::size_t i = 0; i < a.statuses.size(); ++i) {
      const HumanoidStatus &p = a.statuses[i], &q = b.statuses[i];
      if (std::memcmp(&p, &q, sizeof(HumanoidStatus)) == 0) continue;
      ++statuses_differing;
      humanoid_flag_mismatches += p.flags != q.flags;
      max_state = std::max(max_state, std::abs(p.state.pelvis_offset - q.state.pelvis_offset));
      for (int k = 0; k < CROWDIK_MAX_LEGS; ++k)
        max_state = std::max({max_state, std::abs(p.state.foot_offset[k] - q.state.foot_offset[k]),
                              std::abs(p.state.foot_tilt_x[k] - q.state.foot_tilt_x[k]),
                              std::abs(p.state.foot_tilt_z[k] - q.state.foot_tilt_z[k])});
    }
  }
};

// Bit for bit on lavapipe; elsewhere within the documented bound, with the same flags.
inline void RequireAgreement(const vk::Context& context, const HumanoidDifference& d) {
  if (context.is_lavapipe()) {
    REQUIRE(d.BitIdentical());
  } else {
    REQUIRE(d.max_position <= kOtherDevicePositionBound);
    REQUIRE(d.max_rotation <= kOtherDeviceRotationBound);
    REQUIRE(d.humanoid_flag_mismatches == 0);
  }
}

// Walkers spread over the stairs of StairsTerrain(6, 4, ...): on the approach, the steps and the
// top, feet on and over the risers.
inline std::vector<Walker> StairsWalkers(std::uint32_t count, std::uint32_t seed) {
  CrowdDesc crowd;
  crowd.count = count;
  crowd.seed = seed;
  crowd.area_min = {0.6f, -1.8f};
  crowd.area_max = {3.6f, 1.8f};
  return MakeCrowd(crowd);
}

inline Rig LoadShippedRig(const std::string& file) {
  const std::string path = std::string(CROWDIK_RIG_DIR) + "/" + file;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  INFO(path);
  REQUIRE(f);
  std::string json;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) json.append(buffer, n);
  std::fclose(f);
  Rig rig;
  const Error error = LoadRig(json, rig);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return rig;
}

// Arm and spine targets that pull: a hand target around the animated one (some out of reach),
// IK weights 0, 1/3, 2/3, 1 and orientation weights 0, 1/2, 1 mixed in every SIMD group. Every
// third humanoid has arms of different weights (one of them 0 in some): a humanoid goes to the
// pipeline with the arms compiled out only when both arms weigh 0.
inline void PullArms(const Rig& rig, Animation& a) {
  const std::size_t chains = rig.chains.size();
  for (std::size_t h = 0; h < a.humanoids.size(); ++h)
    for (std::size_t c = 0; c < chains; ++c) {
      if (rig.chains[c].role != CROWDIK_ROLE_ARM) continue;
      HumanoidTarget& t = a.targets[h * chains + c];
      const float k = static_cast<float>((h * 7 + c * 3) % 11) / 10.0f;  // 0 .. 1
      t.position_ws += glm::vec3(0.4f * k - 0.1f, 0.6f * k - 0.3f, 0.9f * k - 0.2f);
      t.weight = static_cast<float>((h + (h % 3 == 0 ? c : 0)) % 4) / 3.0f;
      t.rotation_ws = glm::normalize(glm::quat(1.0f, 0.3f * k, -0.2f, 0.5f * k));
      t.rotation_weight = static_cast<float>(h % 3) / 2.0f;
    }
}

}  // namespace
