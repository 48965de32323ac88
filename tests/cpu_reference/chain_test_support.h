// Helpers shared by the tests of the CPU reference solver, crowdik::cpu::Solve
// (chain_solver_*_test.cpp). Expected values are computed with GLM (glm::length, glm::cross,
// glm::angleAxis) and atan2, independently of the solver's helpers in
// cpu_reference/src/fabrik_math.h.
#pragma once

#include <crowdik/chain_solver.h>
#include <crowdik/scenarios.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include "test_support.h"

using namespace crowdik::test;

namespace {

using crowdik::Chain;
using crowdik::ChainSet;
using crowdik::ChainStatus;
using crowdik::Joint;
using crowdik::JointLimit;
using crowdik::JointPose;

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;
const glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);

// ---- Solving and comparing ------------------------------------------------------------------

struct Output {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> statuses;
};

inline Output SolveSet(const ChainSet& set, unsigned thread_count = 1) {
  Output out{std::vector<JointPose>(set.joints.size()),
             std::vector<ChainStatus>(set.chains.size())};
  const crowdik::Error error =
      crowdik::cpu::Solve(set.Batch(), {out.poses, out.statuses}, thread_count);
  REQUIRE_FALSE(error);
  return out;
}

template <class T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

inline bool SamePose(const JointPose& a, const JointPose& b) {
  return SameBits(a.position_ws, b.position_ws) && SameBits(a.rotation_ws, b.rotation_ws);
}

inline bool IsInputPose(const JointPose& out, const Joint& in) {
  return SameBits(out.position_ws, in.position_ws) && SameBits(out.rotation_ws, in.rotation_ws);
}

inline const Joint* InputOf(const ChainSet& set, const Chain& c) {
  return set.joints.data() + c.joint_offset;
}
inline const JointPose* OutputOf(const Output& out, const Chain& c) {
  return out.poses.data() + c.joint_offset;
}

inline bool IsFlagged(const ChainStatus& s, std::uint32_t flag) { return (s.flags & flag) != 0; }

// Sum of the input bone lengths up to the effector, in the order the spec sums them.
inline float InputReach(const ChainSet& set, const Chain& c) {
  const Joint* in = InputOf(set, c);
  float reach = 0.0f;
  for (std::uint32_t i = 0; i < c.effector; ++i)
    reach = reach + glm::length(in[i + 1].position_ws - in[i].position_ws);
  return reach;
}

// The shortest rotation from unit a to unit b, by axis and angle.
inline glm::quat Swing(glm::vec3 a, glm::vec3 b) {
  const glm::vec3 axis = glm::cross(a, b);
  const float s = glm::length(axis);
  if (s == 0.0f) return kIdentity;
  return glm::angleAxis(std::atan2(s, glm::dot(a, b)), axis / s);
}

inline std::string Str(glm::vec3 v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

// Counts the failures of a property over many chains and keeps the first few for the report,
// so that one REQUIRE covers a whole batch.
class Violations {
 public:
  template <class... Args>
  void Add(const Args&... what) {
    if (++count_ > 5) return;
    std::ostringstream s;
    (s << ... << what);
    text_ += s.str() + "\n";
  }
  std::size_t count() const { return count_; }
  const std::string& text() const { return text_; }

 private:
  std::size_t count_ = 0;
  std::string text_;
};

#define REQUIRE_NONE(violations)        \
  do {                                  \
    INFO((violations).text());          \
    REQUIRE((violations).count() == 0); \
  } while (false)

// ---- Batches ----------------------------------------------------------------------------------

struct Solved {
  ChainSet set;
  Output out;
};

struct BatchKind {
  bool features, degenerate;
  std::uint64_t seed;
};

// The four mixes of RandomChains, each with its own seed.
constexpr BatchKind kBatchKinds[] = {
    {false, false, 11}, {true, false, 12}, {false, true, 13}, {true, true, 14}};

inline Solved SolveRandom(BatchKind kind, std::uint32_t count = 2000) {
  crowdik::RandomChainsDesc desc;
  desc.count = count;
  desc.seed = kind.seed;
  desc.features = kind.features;
  desc.degenerate = kind.degenerate;
  Solved s{crowdik::RandomChains(desc), {}};
  s.out = SolveSet(s.set);
  return s;
}

inline std::string Describe(BatchKind kind) {
  return std::string("features ") + (kind.features ? "on" : "off") + ", degenerate " +
         (kind.degenerate ? "on" : "off") + ", seed " + std::to_string(kind.seed);
}

// A small seeded generator for hand-built chains (std::mt19937 is specified bit for bit; the
// float conversion is done here, not by a library distribution). Draws are braced or named, as
// the order of a call's arguments is unspecified.
class TestRng {
 public:
  explicit TestRng(std::uint32_t seed) : engine_(seed) {}
  float Range(float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(engine_() >> 8) * 0x1p-24f;
  }
  glm::vec3 Direction() {
    for (;;) {
      const glm::vec3 v{Range(-1, 1), Range(-1, 1), Range(-1, 1)};
      const float l = glm::length(v);
      if (l > 0.1f && l <= 1.0f) return v / l;
    }
  }
  glm::quat Rotation() {
    for (;;) {
      const glm::quat q{Range(-1, 1), Range(-1, 1), Range(-1, 1), Range(-1, 1)};
      const float l = std::sqrt(glm::dot(q, q));
      if (l > 0.1f && l <= 1.0f) return q / l;
    }
  }

 private:
  std::mt19937 engine_;
};

// A chain through `positions`: identity rotations, tip effector, plain FABRIK settings.
inline ChainSet OneChain(const std::vector<glm::vec3>& positions, glm::vec3 target) {
  ChainSet set;
  for (const glm::vec3& p : positions) set.joints.push_back({p, kIdentity, 0.0f, CROWDIK_NO_LIMIT});
  Chain c{};
  c.joint_count = static_cast<std::uint32_t>(positions.size());
  c.effector = c.joint_count - 1;
  c.max_iterations = 64;
  c.target_position_ws = target;
  c.tolerance = 1e-4f;
  c.target_rotation_ws = kIdentity;
  c.pole_direction_ws = glm::vec3(0.0f, 0.0f, 1.0f);
  c.root_parent_rotation_ws = kIdentity;
  c.ik_weight = 1.0f;
  set.chains.push_back(c);
  return set;
}

// Positions of a randomly bent limb of `joint_count` joints from `root`, bones 0.2 to 0.5 m.
inline std::vector<glm::vec3> BentPositions(TestRng& rng, std::size_t joint_count, glm::vec3 root) {
  std::vector<glm::vec3> p{root};
  glm::vec3 d = rng.Direction();
  while (p.size() < joint_count) {
    p.push_back(p.back() + d * rng.Range(0.2f, 0.5f));
    d = glm::normalize(d + rng.Direction() * 0.8f);
  }
  return p;
}

// Checks for hand-built chains: finite output, bone lengths kept, root in place.
inline void RequireSoundPose(const ChainSet& set, const Output& out, std::size_t chain) {
  const Chain& c = set.chains[chain];
  const Joint* in = InputOf(set, c);
  const JointPose* o = OutputOf(out, c);
  REQUIRE(SameBits(o[0].position_ws, in[0].position_ws));
  for (std::uint32_t i = 0; i < c.joint_count; ++i) {
    INFO("joint " << i);
    REQUIRE(Finite(o[i].position_ws));
    REQUIRE(Finite(o[i].rotation_ws));
    REQUIRE(glm::dot(o[i].rotation_ws, o[i].rotation_ws) == Approx(1.0f).margin(1e-5));
    if (i + 1 < c.joint_count) {
      const float in_length = glm::length(in[i + 1].position_ws - in[i].position_ws);
      const float out_length = glm::length(o[i + 1].position_ws - o[i].position_ws);
      REQUIRE(out_length == Approx(in_length).epsilon(1e-5).margin(1e-6));
    }
  }
}

}  // namespace
