// Tests of the CPU reference solver, crowdik::cpu::Solve: properties over seeded random batches
// (crowdik::RandomChains) and the named degenerate cases of docs/ALGORITHM.md. Expected values
// are computed here with GLM (glm::length, glm::cross, glm::angleAxis, atan2), independently of
// the solver's helpers in cpu_reference/src/fabrik_math.h.
#include <catch2/catch.hpp>

#include <crowdik/chain_solver.h>
#include <crowdik/scenarios.h>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using crowdik::Chain;
using crowdik::ChainSet;
using crowdik::ChainStatus;
using crowdik::Joint;
using crowdik::JointLimit;
using crowdik::JointPose;

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
const glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);

// ---- Solving and comparing ----------------------------------------------------------------

struct Output {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> statuses;
};

Output SolveSet(const ChainSet& set, unsigned thread_count = 1) {
  Output out{std::vector<JointPose>(set.joints.size()),
             std::vector<ChainStatus>(set.chains.size())};
  const std::string error =
      crowdik::cpu::Solve(set.Batch(), {out.poses, out.statuses}, thread_count);
  REQUIRE(error.empty());
  return out;
}

template <class T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool SamePose(const JointPose& a, const JointPose& b) {
  return SameBits(a.position_ws, b.position_ws) && SameBits(a.rotation_ws, b.rotation_ws);
}

bool IsInputPose(const JointPose& out, const Joint& in) {
  return SameBits(out.position_ws, in.position_ws) && SameBits(out.rotation_ws, in.rotation_ws);
}

const Joint* InputOf(const ChainSet& set, const Chain& c) {
  return set.joints.data() + c.joint_offset;
}
const JointPose* OutputOf(const Output& out, const Chain& c) {
  return out.poses.data() + c.joint_offset;
}

bool Finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool Finite(glm::quat q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

// Sum of the input bone lengths up to the effector, in the order the spec sums them.
float InputReach(const ChainSet& set, const Chain& c) {
  const Joint* in = InputOf(set, c);
  float reach = 0.0f;
  for (std::uint32_t i = 0; i < c.effector; ++i)
    reach = reach + glm::length(in[i + 1].position_ws - in[i].position_ws);
  return reach;
}

bool HasDirectionLimit(const ChainSet& set, const Joint& j) {
  return j.limit != crowdik::NO_LIMIT_PLACEHOLDER;
}

}  // namespace
