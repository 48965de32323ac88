// The pole and the orientation targets in the CPU reference solver: bending toward the pole,
// orientation weights 1 and 0, bone rotations carried through half turns.
#include "chain_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

TEST_CASE("The chain bends toward the pole", "[properties][pole]") {
  TestRng rng(7);
  ChainSet set;
  std::size_t started_other_side = 0;
  for (int k = 0; k < 500; ++k) {
    const float l0 = rng.Range(0.2f, 0.6f), l1 = rng.Range(0.2f, 0.6f);
    const glm::vec3 root = rng.Direction() * 3.0f;
    const glm::vec3 mid = root + rng.Direction() * l0;
    const std::vector<glm::vec3> p{root, mid, mid + rng.Direction() * l1};
    // A distance in the reachable annulus, away from both of its edges.
    const float distance = rng.Range(std::abs(l0 - l1) + 0.05f * (l0 + l1), 0.95f * (l0 + l1));
    const glm::vec3 axis = rng.Direction();
    ChainSet one = OneChain(p, root + axis * distance);
    glm::vec3 pole{};
    do pole = rng.Direction();
    while (glm::length(glm::cross(pole, axis)) < 0.3f);
    one.chains[0].pole_direction_ws = pole * rng.Range(0.5f, 2.0f);
    one.chains[0].pole_weight = 1.0f;
    // FABRIK converges slowly for targets near the inner edge of the annulus; with 16
    // iterations 15 % stop short, with 256 none (with or without the pole).
    one.chains[0].max_iterations = 256;
    const glm::vec3 offset = mid - root;
    started_other_side += glm::dot(offset - axis * glm::dot(offset, axis), pole) < 0.0f;
    set.Append(one);
  }
  const Output out = SolveSet(set);
  Violations violations;
  std::size_t reached = 0;
  for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
    const Chain& c = set.chains[ci];
    const JointPose* o = OutputOf(out, c);
    const glm::vec3 root = o[0].position_ws;
    const glm::vec3 axis = glm::normalize(c.target_position_ws - root);
    const glm::vec3 offset = o[1].position_ws - root;
    const glm::vec3 bend = offset - axis * glm::dot(offset, axis);
    reached += IsFlagged(out.statuses[ci], CROWDIK_STATUS_REACHED);
    if (out.statuses[ci].iterations == 0 || !(glm::dot(bend, c.pole_direction_ws) > 0.0f))
      violations.Add("chain ", ci, ": mid joint offset ", Str(bend), ", pole ",
                     Str(c.pole_direction_ws), ", iterations ", out.statuses[ci].iterations);
  }
  WARN("pole chains: " << started_other_side << " of " << set.chains.size()
                       << " started bent away from the pole; " << reached << " reached");
  REQUIRE(started_other_side > 100);
  REQUIRE_NONE(violations);
  REQUIRE(reached == set.chains.size());
}

TEST_CASE("Orientation weight 1 gives the effector exactly the target rotation", "[properties]") {
  const Solved s = SolveRandom({true, false, 41});
  std::size_t checked = 0;
  Violations violations;
  for (std::size_t ci = 0; ci < s.set.chains.size(); ++ci) {
    const Chain& c = s.set.chains[ci];
    if (c.orientation_weight != 1.0f || InputOf(s.set, c)[c.effector].orientation_weight != 1.0f ||
        c.ik_weight != 1.0f)
      continue;
    ++checked;
    // The target is used normalised: exactly that, up to the last bit of the normalisation.
    const glm::quat want = glm::normalize(c.target_rotation_ws);
    if (!(QuatDifference(OutputOf(s.out, c)[c.effector].rotation_ws, want) <= 3e-7f))
      violations.Add("chain ", ci, ": effector rotation is not the target rotation");
  }
  REQUIRE(checked > 100);
  REQUIRE_NONE(violations);
}

TEST_CASE("Orientation weight 0 leaves each rotation swing times input, but for a twist limit",
          "[properties]") {
  const Solved s = SolveRandom({true, false, 42});
  std::size_t checked = 0, skipped = 0;
  float worst = 0.0f;
  Violations violations;
  for (std::size_t ci = 0; ci < s.set.chains.size(); ++ci) {
    const Chain& c = s.set.chains[ci];
    if (c.ik_weight != 1.0f) continue;
    const Joint* in = InputOf(s.set, c);
    const JointPose* o = OutputOf(s.out, c);
    for (std::uint32_t i = 0; i < c.effector; ++i) {
      if (c.orientation_weight * in[i].orientation_weight != 0.0f) continue;
      const glm::vec3 in_bone = in[i + 1].position_ws - in[i].position_ws;
      const glm::vec3 out_bone = o[i + 1].position_ws - o[i].position_ws;
      glm::quat expected = in[i].rotation_ws;
      if (glm::length(in_bone) > 0.0f) {
        const glm::vec3 a = glm::normalize(in_bone), b = glm::normalize(out_bone);
        // Near half a turn the swing axis is ill-conditioned: any axis is right there.
        if (glm::dot(a, b) < -0.999f) {
          ++skipped;
          continue;
        }
        expected = Swing(a, b) * in[i].rotation_ws;
      }
      ++checked;
      float difference = QuatDifference(o[i].rotation_ws, expected);
      if (in[i].limit != CROWDIK_NO_LIMIT &&
          (s.set.limits[in[i].limit].type & CROWDIK_LIMIT_TWIST) != 0) {
        // A twist limit may turn the joint about its output bone (ClampTwist): what is left of
        // the difference is off that axis.
        const glm::quat d = o[i].rotation_ws * glm::conjugate(expected);
        difference = glm::length(glm::cross(glm::vec3(d.x, d.y, d.z), glm::normalize(out_bone)));
      }
      worst = std::max(worst, difference);
      if (!(difference <= 1e-4f))
        violations.Add("chain ", ci, " joint ", i, ": rotation off swing x input by ", difference);
    }
    const std::uint32_t e = c.effector;
    if (c.orientation_weight * in[e].orientation_weight == 0.0f) {
      // The effector keeps its local rotation under its parent.
      const glm::quat carried =
          o[e - 1].rotation_ws * glm::conjugate(in[e - 1].rotation_ws) * in[e].rotation_ws;
      if (!(QuatDifference(o[e].rotation_ws, carried) <= 1e-5f))
        violations.Add("chain ", ci, " effector: rotation off the carried one by ",
                       QuatDifference(o[e].rotation_ws, carried));
    }
  }
  WARN("orientation weight 0: " << checked << " joints checked, worst difference " << worst << ", "
                                << skipped << " near half-turn swings skipped");
  REQUIRE(checked > 10000);
  REQUIRE_NONE(violations);
}

TEST_CASE("Each bone's rotation carries its input direction onto its output one, half turns too",
          "[properties]") {
  // The bones turn by 179 to 180 degrees, where (a x b, 1 + a.b) cancels (SwingBetween,
  // docs/ALGORITHM.md Helpers).
  const ChainSet set = crowdik::HalfTurnChains(20000, 180);
  const Output out = SolveSet(set);
  double worst = 0.0;
  std::size_t near_half_turn = 0;
  Violations violations;
  for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
    const Chain& c = set.chains[ci];
    const Joint* in = InputOf(set, c);
    const JointPose* o = OutputOf(out, c);
    const double error = BoneSwingError(in[0].position_ws, in[1].position_ws, in[0].rotation_ws,
                                        o[0].position_ws, o[1].position_ws, o[0].rotation_ws);
    const glm::vec3 a = in[1].position_ws - in[0].position_ws,
                    b = o[1].position_ws - o[0].position_ws;
    near_half_turn += glm::dot(glm::normalize(a), glm::normalize(b)) <
                      std::cos(179.0f * std::numbers::pi_v<float> / 180.0f);
    worst = std::max(worst, error);
    if (!(error <= 1e-5))
      violations.Add("chain ", ci, ": swing carries the bone ", error, " off its new direction");
  }
  std::printf("half turns: %zu of %zu bones turned by 179-180 degrees, worst |swing(a) - b| %.3g\n",
              near_half_turn, set.chains.size(), worst);
  CHECK(near_half_turn > 19000);
  REQUIRE_NONE(violations);
}
