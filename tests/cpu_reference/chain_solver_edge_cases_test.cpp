// The named degenerate cases of docs/ALGORITHM.md in the CPU reference solver, and the cases
// found from outside: zero-length bones, targets at the root, at full reach, inside the reach.
#include "chain_test_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

// ---- Named edge cases -------------------------------------------------------------------------

TEST_CASE("DefaultChainIsValid", "[edge]") {
  // A Chain made with {} is a valid job: two joints from joint 0, the tip as effector, unit
  // rotations, full IK weight; only the joints and the target need setting.
  const glm::quat unit(1.0f, 0.0f, 0.0f, 0.0f);
  const std::vector<crowdik::Joint> joints{
      {glm::vec3(0.0f), unit, 0.0f, CROWDIK_NO_LIMIT},
      {glm::vec3(1.0f, 0.0f, 0.0f), unit, 0.0f, CROWDIK_NO_LIMIT},
      {glm::vec3(2.0f, 0.0f, 0.0f), unit, 0.0f, CROWDIK_NO_LIMIT}};
  crowdik::Chain chain;
  chain.joint_count = 3;
  chain.effector = 2;
  chain.target_position_ws = glm::vec3(1.0f, 1.0f, 0.0f);
  const std::vector<crowdik::Chain> chains{chain, crowdik::Chain{}};
  // The second chain, all defaults, is valid too (it overlaps the first, so alone).
  CHECK(crowdik::ValidateChain({{&chains[1], 1}, joints, {}}, 0));
  std::vector<crowdik::JointPose> poses(joints.size());
  std::vector<crowdik::ChainStatus> statuses(1);
  REQUIRE_FALSE(crowdik::cpu::Solve({{chains.data(), 1}, joints, {}}, {poses, statuses}));
  CHECK(statuses[0].flags == CROWDIK_STATUS_REACHED);
  CHECK(glm::length(poses[2].position_ws - chain.target_position_ws) <= chain.tolerance);
  CHECK(glm::length(poses[1].position_ws - poses[0].position_ws) == Approx(1.0f).epsilon(1e-5));
  CHECK(poses[0].position_ws == joints[0].position_ws);
}

TEST_CASE("ZeroLengthBone", "[edge]") {
  for (std::size_t zero : {0u, 1u, 2u}) {
    for (const bool pole : {false, true}) {
      INFO("zero-length bone " << zero << ", pole " << pole);
      std::vector<glm::vec3> bones{{0, 0.4f, 0}, {0.1f, 0.3f, 0}, {0.2f, 0.2f, 0.1f}};
      bones[zero] = glm::vec3(0.0f);
      std::vector<glm::vec3> p{{0.1f, -0.2f, 0.3f}};
      for (const glm::vec3& bone : bones) p.push_back(p.back() + bone);
      ChainSet set = OneChain(p, p[0] + glm::vec3(0.25f, 0.2f, 0.15f));
      set.chains[0].pole_weight = pole ? 1.0f : 0.0f;
      set.chains[0].pole_direction_ws = glm::vec3(1, 0, 0);
      REQUIRE(SameBits(set.joints[zero].position_ws, set.joints[zero + 1].position_ws));
      const Output out = SolveSet(set);
      RequireSoundPose(set, out, 0);
      REQUIRE(SameBits(out.poses[zero].position_ws, out.poses[zero + 1].position_ws));
      REQUIRE(IsFlagged(out.statuses[0], CROWDIK_STATUS_REACHED));
    }
  }
}

TEST_CASE("TargetAtRoot", "[edge]") {
  TestRng rng(61);
  for (int k = 0; k < 20; ++k) {
    for (const bool pole : {false, true}) {
      INFO("chain " << k << ", pole " << pole);
      const std::vector<glm::vec3> p = BentPositions(rng, 5, rng.Direction());
      ChainSet set = OneChain(p, p[0]);
      set.chains[0].pole_weight = pole ? 1.0f : 0.0f;
      const Output out = SolveSet(set);
      RequireSoundPose(set, out, 0);
      REQUIRE_FALSE(IsFlagged(out.statuses[0], CROWDIK_STATUS_UNREACHABLE));
      REQUIRE_FALSE(IsFlagged(out.statuses[0], CROWDIK_STATUS_INVALID));
    }
  }
}

TEST_CASE("TargetAtFullReach", "[edge]") {
  TestRng rng(62);
  std::size_t stretched = 0, iterated = 0;
  float worst_stretched = 0.0f, worst_iterated = 0.0f;
  for (int k = 0; k < 50; ++k) {
    INFO("chain " << k);
    const std::vector<glm::vec3> p = BentPositions(rng, 5, rng.Direction() * 3.0f);
    ChainSet set = OneChain(p, {});
    Chain& c = set.chains[0];
    const float reach = InputReach(set, c);
    c.target_position_ws = p[0] + rng.Direction() * reach;
    const Output out = SolveSet(set);
    RequireSoundPose(set, out, 0);
    const float distance = glm::length(out.poses[c.effector].position_ws - c.target_position_ws);
    // Rounding puts the target just past (stretched, no iteration) or just inside the reach.
    if (out.statuses[0].iterations == 0) {
      // Stretched straight at it: off by rounding of the world coordinates only.
      ++stretched;
      worst_stretched = std::max(worst_stretched, distance);
      REQUIRE(distance <=
              8.0f * std::numeric_limits<float>::epsilon() * (glm::length(p[0]) + reach));
    } else {
      // FABRIK closes in on a target at full reach only as 1/iterations, so it does not
      // reach 1e-4 in 64 iterations; it must still get close and keep closing in.
      ++iterated;
      worst_iterated = std::max(worst_iterated, distance / reach);
      REQUIRE(distance <= 1e-2f * reach);
      c.max_iterations = 1024;
      const Output longer = SolveSet(set);
      REQUIRE(longer.statuses[0].distance < 0.25f * out.statuses[0].distance);
    }
  }
  WARN("target at full reach: " << stretched << " stretched (worst distance " << worst_stretched
                                << " m), " << iterated << " iterated (worst distance after 64 "
                                << "iterations " << worst_iterated << " x reach)");
  REQUIRE(stretched > 0);
  REQUIRE(iterated > 0);
}

namespace {

// Straight chains of 5 joints along `line` from random roots, target on the line at 0.6 x reach.
std::vector<ChainSet> StraightChainsWithTargetOnLine(TestRng& rng, glm::vec3 line) {
  std::vector<ChainSet> sets;
  for (int k = 0; k < 5; ++k) {
    const glm::vec3 root = rng.Direction();
    std::vector<glm::vec3> p{root};
    for (int i = 0; i < 4; ++i) p.push_back(p.back() + line * rng.Range(0.2f, 0.5f));
    sets.push_back(OneChain(p, root + line * (0.6f * glm::length(p.back() - root))));
  }
  return sets;
}

float LargestBend(const Output& out, glm::vec3 line) {
  float largest = 0.0f;
  for (const JointPose& pose : out.poses)
    largest = std::max(largest,
                       glm::length(glm::cross(pose.position_ws - out.poses[0].position_ws, line)));
  return largest;
}

}  // namespace

TEST_CASE("TargetOnLineOfStraightChain", "[edge]") {
  TestRng rng(63);
  std::vector<glm::vec3> lines{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
  for (int k = 0; k < 5; ++k) lines.push_back(rng.Direction());
  std::size_t oblique_bent = 0;
  std::uint32_t max_iterations = 0;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const glm::vec3 line = lines[l];
    const bool axis_aligned = l < 3;
    for (const ChainSet& plain : StraightChainsWithTargetOnLine(rng, line)) {
      INFO("line " << Str(line));
      // Without a pole FABRIK has no side to bend to.
      const Output out = SolveSet(plain);
      RequireSoundPose(plain, out, 0);
      // Along an axis the joints stay exactly on the line. Along an oblique line the joints
      // are off it by rounding, and each iteration amplifies that (about x2.7): the chain
      // ends up bent to a side picked by rounding (reported, see docs/ALGORITHM.md "What the
      // user sees").
      if (axis_aligned)
        REQUIRE(LargestBend(out, line) == 0.0f);
      else
        oblique_bent += LargestBend(out, line) > 1e-3f;

      // With a pole it bends toward the pole and reaches.
      ChainSet set = plain;
      glm::vec3 pole{};
      do pole = rng.Direction();
      while (glm::length(glm::cross(pole, line)) < 0.3f);
      set.chains[0].pole_direction_ws = pole;
      set.chains[0].pole_weight = 1.0f;
      // AlignToPole starts the bend at 1e-3 x reach; it takes 10 to 50 iterations to unfold.
      set.chains[0].max_iterations = 256;
      const Output bent = SolveSet(set);
      max_iterations = std::max(max_iterations, bent.statuses[0].iterations);
      RequireSoundPose(set, bent, 0);
      REQUIRE(IsFlagged(bent.statuses[0], CROWDIK_STATUS_REACHED));
      const glm::vec3 root = set.joints[0].position_ws;
      for (std::size_t i = 1; i + 1 < bent.poses.size(); ++i) {
        INFO("joint " << i);
        const glm::vec3 offset = bent.poses[i].position_ws - root;
        REQUIRE(glm::dot(offset - line * glm::dot(offset, line), pole) >= 0.0f);
      }
      REQUIRE(LargestBend(bent, line) > 0.01f);
    }
  }
  WARN("target on the line of a straight chain, no pole: "
       << oblique_bent
       << " of 25 chains on oblique lines bent by more than 1 mm (rounding noise grown); with "
       << "a pole at most " << max_iterations << " iterations to reach");
}

TEST_CASE("PoleParallelToChain", "[edge]") {
  TestRng rng(64);
  for (int k = 0; k < 20; ++k) {
    const std::vector<glm::vec3> p = BentPositions(rng, 4, rng.Direction());
    ChainSet plain = OneChain(p, p[0] + rng.Direction() * 0.5f);
    plain.chains[0].pole_weight = 0.0f;
    const Output expected = SolveSet(plain);
    for (const float scale : {2.0f, -0.5f}) {
      for (const float weight : {1.0f, 0.5f}) {
        INFO("chain " << k << ", pole scale " << scale << ", weight " << weight);
        ChainSet set = plain;
        set.chains[0].pole_direction_ws = (set.chains[0].target_position_ws - p[0]) * scale;
        set.chains[0].pole_weight = weight;
        const Output out = SolveSet(set);
        RequireSoundPose(set, out, 0);
        // No bending plane: the pole is ignored, exactly.
        REQUIRE(std::equal(out.poses.begin(), out.poses.end(), expected.poses.begin(), SamePose));
        REQUIRE(SameBits(out.statuses[0], expected.statuses[0]));
      }
    }
  }
}

// ---- Cases found from outside (issue "Wrong answers found from outside") ---------------------

TEST_CASE("A target inside the inner radius is UNREACHABLE", "[edge]") {
  // Bones of 2 m and 0.5 m: no pose puts the tip nearer than 1.5 m to the root.
  ChainSet set = OneChain({{0, 0, 0}, {2, 0, 0}, {2, 0.5f, 0}}, {0.22f, 0.0f, 0.0f});
  set.chains[0].max_iterations = 100;
  const Output out = SolveSet(set);
  CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_UNREACHABLE));
  CHECK_FALSE(IsFlagged(out.statuses[0], CROWDIK_STATUS_REACHED));
  CHECK(out.statuses[0].distance == Approx(1.5f - 0.22f).margin(1e-3));
  RequireSoundPose(set, out, 0);
  // Just outside the inner radius: reachable, and reached.
  set.chains[0].target_position_ws = {1.0f, 1.2f, 0.0f};
  const Output reachable = SolveSet(set);
  CHECK(reachable.statuses[0].flags == CROWDIK_STATUS_REACHED);
}

TEST_CASE("Joints past a mid-chain effector stay rigid at a partial IK weight", "[edge]") {
  // Four joints 1 m apart, effector 1, an orientation target half a turn from the effector's
  // rotation: the blend must turn the tail as one body, not each joint to its own hemisphere.
  TestRng rng(121);
  Violations violations;
  for (int k = 0; k < 2000; ++k) {
    ChainSet set = OneChain({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {0.5f, 0.5f, 0.0f});
    const glm::quat r = rng.Rotation();
    for (Joint& j : set.joints) j.rotation_ws = r;
    Chain& c = set.chains[0];
    c.effector = 1;
    c.ik_weight = 0.5f;
    c.orientation_weight = 1.0f;
    set.joints[1].orientation_weight = 1.0f;
    c.target_rotation_ws =
        glm::normalize(glm::angleAxis(std::numbers::pi_v<float>, rng.Direction()) * r);
    const Output out = SolveSet(set);
    const JointPose* o = out.poses.data();
    const glm::quat move = o[1].rotation_ws * glm::conjugate(set.joints[1].rotation_ws);
    for (std::uint32_t j = 2; j < 4; ++j) {
      const glm::vec3 rigid =
          o[1].position_ws + move * (set.joints[j].position_ws - set.joints[1].position_ws);
      const float off = glm::length(o[j].position_ws - rigid);
      const float turn = QuatDifference(o[j].rotation_ws, move * set.joints[j].rotation_ws);
      if (!(off <= 1e-4f) || !(turn <= 1e-4f))
        violations.Add("case ", k, " joint ", j, ": ", off,
                       " m from its rigid place, rotation off by ", turn);
    }
  }
  REQUIRE_NONE(violations);
}

TEST_CASE("REACHED and UNREACHABLE exclude each other", "[edge]") {
  // A resting straight chain, rotated: its float length can exceed the float sum of its bones
  // by a rounding step, while its tip is on the target.
  TestRng rng(131);
  ChainSet set;
  for (int k = 0; k < 3000; ++k) {
    const glm::vec3 d = rng.Direction();
    const glm::vec3 root = rng.Direction() * rng.Range(0.0f, 3.0f);
    std::vector<glm::vec3> p{root};
    for (int i = 0; i < 4; ++i) p.push_back(p.back() + d * rng.Range(0.05f, 0.4f));
    ChainSet one = OneChain(p, p.back());
    one.chains[0].tolerance = 1e-3f;
    set.Append(one);
  }
  const Output out = SolveSet(set);
  std::size_t both = 0, reached = 0;
  for (const ChainStatus& s : out.statuses) {
    both += IsFlagged(s, CROWDIK_STATUS_REACHED) && IsFlagged(s, CROWDIK_STATUS_UNREACHABLE);
    reached += IsFlagged(s, CROWDIK_STATUS_REACHED);
  }
  CHECK(both == 0);
  CHECK(reached == set.chains.size());
  for (const BatchKind kind : kBatchKinds) {
    const Solved s = SolveRandom(kind);
    for (const ChainStatus& st : s.out.statuses)
      REQUIRE_FALSE(
          (IsFlagged(st, CROWDIK_STATUS_REACHED) && IsFlagged(st, CROWDIK_STATUS_UNREACHABLE)));
  }
}

TEST_CASE("Rotations at the edge of the unit tolerance keep bone lengths", "[edge]") {
  // |q|^2 = 1.0009 is accepted as unit (within 1e-3): the solvers normalise before use.
  const float scale = std::sqrt(1.0009f);
  crowdik::RandomChainsDesc desc;
  desc.seed = 141;
  desc.degenerate = false;
  ChainSet set = crowdik::RandomChains(desc);
  for (Joint& j : set.joints) j.rotation_ws = j.rotation_ws * scale;
  for (Chain& c : set.chains) {
    c.target_rotation_ws = c.target_rotation_ws * scale;
    c.root_parent_rotation_ws = c.root_parent_rotation_ws * scale;
  }
  const Output out = SolveSet(set);
  Violations violations;
  for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
    const Chain& c = set.chains[ci];
    REQUIRE_FALSE(IsFlagged(out.statuses[ci], CROWDIK_STATUS_INVALID));
    const Joint* in = InputOf(set, c);
    const JointPose* o = OutputOf(out, c);
    for (std::uint32_t i = 0; i + 1 < c.joint_count; ++i) {
      const float want = glm::length(in[i + 1].position_ws - in[i].position_ws);
      const float got = glm::length(o[i + 1].position_ws - o[i].position_ws);
      if (!(std::abs(got - want) <= 1e-5f * std::max(1.0f, want)))
        violations.Add("chain ", ci, " bone ", i, ": ", got, " m, input ", want, " m");
    }
  }
  REQUIRE_NONE(violations);
}
