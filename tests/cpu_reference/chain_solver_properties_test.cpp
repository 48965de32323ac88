// Properties of the CPU reference solver over seeded random batches (crowdik::RandomChains): the
// generator, bone lengths, reach, unreachable targets, IK weight 0, rigid tails, threads.
#include "chain_test_support.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace {

bool HasDirectionLimit(const ChainSet& set, const Joint& j) {
  return j.limit != CROWDIK_NO_LIMIT &&
         (set.limits[j.limit].type & (CROWDIK_LIMIT_HINGE | CROWDIK_LIMIT_CONE)) != 0;
}

}  // namespace

// ---- The generator ----------------------------------------------------------------------------

TEST_CASE("RandomChains is deterministic and well formed", "[scenarios]") {
  crowdik::RandomChainsDesc desc;
  desc.count = 3000;
  desc.seed = 5;
  desc.min_joints = 3;
  desc.max_joints = 12;
  desc.degenerate = false;
  const ChainSet a = crowdik::RandomChains(desc);
  const ChainSet b = crowdik::RandomChains(desc);
  REQUIRE(a.chains.size() == desc.count);
  REQUIRE(a.joints.size() == b.joints.size());
  REQUIRE(a.limits.size() == b.limits.size());
  REQUIRE(std::memcmp(a.chains.data(), b.chains.data(), a.chains.size() * sizeof(Chain)) == 0);
  REQUIRE(std::memcmp(a.joints.data(), b.joints.data(), a.joints.size() * sizeof(Joint)) == 0);
  REQUIRE(std::memcmp(a.limits.data(), b.limits.data(), a.limits.size() * sizeof(JointLimit)) == 0);

  desc.seed = 6;
  const ChainSet other = crowdik::RandomChains(desc);
  REQUIRE_FALSE(SameBits(other.joints[0].position_ws, a.joints[0].position_ws));

  std::uint32_t offset = 0;
  std::size_t poles = 0, limited = 0, oriented = 0, mid_effector = 0, partial_ik = 0, zero_ik = 0,
              unreachable = 0;
  for (const Chain& c : a.chains) {
    REQUIRE(c.joint_offset == offset);
    REQUIRE(c.joint_count >= desc.min_joints);
    REQUIRE(c.joint_count <= desc.max_joints);
    offset += c.joint_count;
    poles += c.pole_weight > 0.0f;
    oriented += c.orientation_weight > 0.0f;
    mid_effector += c.effector + 1 < c.joint_count;
    partial_ik += c.ik_weight > 0.0f && c.ik_weight < 1.0f;
    zero_ik += c.ik_weight == 0.0f;
    unreachable +=
        glm::length(c.target_position_ws - InputOf(a, c)[0].position_ws) > InputReach(a, c);
    const Joint* in = InputOf(a, c);
    limited += std::any_of(in, in + c.joint_count,
                           [](const Joint& j) { return j.limit != CROWDIK_NO_LIMIT; });
  }
  REQUIRE(offset == a.joints.size());
  const auto fraction = [&](std::size_t n) { return double(n) / double(desc.count); };
  CHECK(fraction(poles) == Approx(0.4).margin(0.05));
  CHECK(fraction(oriented) == Approx(0.3).margin(0.05));
  CHECK(fraction(mid_effector) == Approx(0.3).margin(0.05));
  CHECK(fraction(partial_ik) == Approx(0.2).margin(0.05));
  CHECK(fraction(zero_ik) == Approx(0.05).margin(0.02));
  CHECK(fraction(unreachable) == Approx(0.3).margin(0.05));
  CHECK(fraction(limited) == Approx(0.3).margin(0.05));  // half the joints of 30 % of chains

  std::vector<JointPose> poses(a.joints.size());
  std::vector<ChainStatus> statuses(a.chains.size());
  REQUIRE_FALSE(crowdik::ValidateBatch(a.Batch(), {poses, statuses}));
  const Output out = SolveSet(a);
  for (std::size_t c = 0; c < a.chains.size(); ++c) {
    INFO("chain " << c);
    REQUIRE_FALSE(IsFlagged(out.statuses[c], CROWDIK_STATUS_INVALID));
  }
}

// ---- Properties over random batches -----------------------------------------------------------

TEST_CASE("Bone lengths are kept and the root stays fixed", "[properties]") {
  for (const BatchKind kind : kBatchKinds) {
    INFO(Describe(kind));
    const Solved s = SolveRandom(kind);
    Violations lengths, roots;
    double worst_relative = 0.0;
    for (std::size_t ci = 0; ci < s.set.chains.size(); ++ci) {
      const Chain& c = s.set.chains[ci];
      const Joint* in = InputOf(s.set, c);
      const JointPose* o = OutputOf(s.out, c);
      if (c.joint_count > 0 && !SameBits(o[0].position_ws, in[0].position_ws))
        roots.Add("chain ", ci, ": root ", Str(in[0].position_ws), " -> ", Str(o[0].position_ws));
      if (IsFlagged(s.out.statuses[ci], CROWDIK_STATUS_INVALID)) continue;
      for (std::uint32_t i = 0; i + 1 < c.joint_count; ++i) {
        const float in_length = glm::length(in[i + 1].position_ws - in[i].position_ws);
        const float out_length = glm::length(o[i + 1].position_ws - o[i].position_ws);
        const float error = std::abs(out_length - in_length);
        if (in_length > 0.0f) worst_relative = std::max(worst_relative, double(error / in_length));
        // 1e-5 relative, plus 8 float steps of the joints' world coordinates (up to ~25 m,
        // where one step is 2e-6 m): a length is a difference of two rounded positions, so a
        // 5 cm bone 8 m from the origin already changes by 6e-5 relative (measured, seed 12).
        const float scale =
            std::max({glm::length(o[i].position_ws), glm::length(in[i].position_ws), 1.0f});
        if (error > 1e-5f * in_length + 8.0f * std::numeric_limits<float>::epsilon() * scale)
          lengths.Add("chain ", ci, " bone ", i, " (effector ", c.effector, "): ", in_length,
                      " -> ", out_length);
      }
    }
    WARN(Describe(kind) << ": worst relative bone length change " << worst_relative);
    REQUIRE_NONE(roots);
    REQUIRE_NONE(lengths);
  }
}

namespace {

// Reached fractions over the chains of a batch whose targets some pose reaches: within reach,
// and not nearer the root than 2 x longest bone - reach (no pose gets there).
struct ReachStats {
  std::size_t attempts = 0, reached = 0, iterations = 0, dead_zone = 0;
  std::size_t limb_attempts = 0, limb_reached = 0;  // chains of at most 8 joints
  double Fraction() const { return double(reached) / double(attempts); }
  double LimbFraction() const { return double(limb_reached) / double(limb_attempts); }
  double MeanIterations() const { return double(iterations) / double(reached); }
};

ReachStats MeasureReach(const ChainSet& set, const Output& out, Violations& status) {
  ReachStats r;
  for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
    const Chain& c = set.chains[ci];
    const Joint* in = InputOf(set, c);
    const ChainStatus& st = out.statuses[ci];
    const float distance =
        glm::length(OutputOf(out, c)[c.effector].position_ws - c.target_position_ws);
    if (std::abs(distance - st.distance) > 1e-6f * std::max(1.0f, distance))
      status.Add("chain ", ci, ": status distance ", st.distance, ", measured ", distance);
    if (IsFlagged(st, CROWDIK_STATUS_REACHED) != (st.distance <= c.tolerance))
      status.Add("chain ", ci, ": REACHED ", IsFlagged(st, CROWDIK_STATUS_REACHED), " at distance ",
                 st.distance, ", tolerance ", c.tolerance);
    const float reach = InputReach(set, c);
    const float root_distance = glm::length(c.target_position_ws - in[0].position_ws);
    if (root_distance > reach) continue;
    float longest = 0.0f;
    for (std::uint32_t i = 0; i < c.effector; ++i)
      longest = std::max(longest, glm::length(in[i + 1].position_ws - in[i].position_ws));
    if (root_distance < 2.0f * longest - reach) {
      ++r.dead_zone;
      continue;
    }
    const bool reached = IsFlagged(st, CROWDIK_STATUS_REACHED);
    ++r.attempts;
    r.reached += reached;
    if (reached) r.iterations += st.iterations;
    if (c.joint_count <= 8) {
      ++r.limb_attempts;
      r.limb_reached += reached;
    }
  }
  return r;
}

}  // namespace

TEST_CASE("Plain chains reach reachable targets", "[properties]") {
  crowdik::RandomChainsDesc desc;
  desc.count = 4000;
  desc.seed = 21;
  desc.features = false;
  desc.degenerate = false;
  ChainSet set = crowdik::RandomChains(desc);
  Violations status;
  const ReachStats at_cap = MeasureReach(set, SolveSet(set), status);
  for (Chain& c : set.chains) c.max_iterations = 256;
  const ReachStats at_256 = MeasureReach(set, SolveSet(set), status);
  WARN("plain chains, " << at_cap.attempts << " reachable targets (" << at_cap.dead_zone
                        << " in the unreachable core skipped): reached " << at_cap.Fraction()
                        << " at the chains' caps (8/16/32), " << at_cap.LimbFraction()
                        << " of chains of <= 8 joints, mean iterations " << at_cap.MeanIterations()
                        << "; at 256 iterations reached " << at_256.Fraction()
                        << ", mean iterations " << at_256.MeanIterations());
  REQUIRE_NONE(status);
  // Measured (seed 21): 0.63 overall, because chains of up to 64 joints bent at random need
  // many FABRIK iterations to straighten toward targets at 0.7 to 0.9 x reach (a textbook
  // double-precision FABRIK reaches the same 0.63); 0.96 for chains of <= 8 joints; 1.0 at
  // 256 iterations.
  REQUIRE(at_cap.Fraction() >= 0.6);
  REQUIRE(at_cap.LimbFraction() >= 0.95);
  REQUIRE(at_256.Fraction() >= 0.99);

  // With features the pull of orientation targets and limits may stop short: report only.
  const Solved featured = SolveRandom({true, false, 22}, 4000);
  std::size_t f_attempts = 0, f_reached = 0;
  for (std::size_t ci = 0; ci < featured.set.chains.size(); ++ci) {
    const ChainStatus& st = featured.out.statuses[ci];
    if (IsFlagged(st, CROWDIK_STATUS_UNREACHABLE)) continue;
    ++f_attempts;
    f_reached += IsFlagged(st, CROWDIK_STATUS_REACHED);
  }
  WARN("chains with features: " << f_reached << " of " << f_attempts
                                << " targets within reach reached ("
                                << double(f_reached) / double(f_attempts) << ")");
}

// The inner radius of docs/ALGORITHM.md "Setup": the longest bone less the others.
float InnerRadius(const ChainSet& set, const Chain& c) {
  const Joint* in = InputOf(set, c);
  float longest = 0.0f;
  for (std::uint32_t i = 0; i < c.effector; ++i)
    longest = std::max(longest, glm::length(in[i + 1].position_ws - in[i].position_ws));
  return longest - (InputReach(set, c) - longest);
}

TEST_CASE("Unreachable targets stretch the chain straight toward them", "[properties]") {
  for (const BatchKind kind : kBatchKinds) {
    INFO(Describe(kind));
    const Solved s = SolveRandom(kind);
    Violations flags, straight;
    std::size_t checked = 0;
    for (std::size_t ci = 0; ci < s.set.chains.size(); ++ci) {
      const Chain& c = s.set.chains[ci];
      const ChainStatus& st = s.out.statuses[ci];
      if (IsFlagged(st, CROWDIK_STATUS_INVALID)) continue;
      const Joint* in = InputOf(s.set, c);
      const JointPose* o = OutputOf(s.out, c);
      const glm::vec3 to_target = c.target_position_ws - in[0].position_ws;
      const bool unreachable = glm::length(to_target) > InputReach(s.set, c);
      // Outside the reachable shell and not within tolerance of the target. Rounding may put
      // a target within 1e-5 of either radius on the other side.
      const float distance = glm::length(to_target);
      const bool near_edge = std::abs(distance - InputReach(s.set, c)) <= 1e-5f * distance ||
                             std::abs(distance - InnerRadius(s.set, c)) <= 1e-5f * distance;
      const bool outside = distance > InputReach(s.set, c) || distance < InnerRadius(s.set, c);
      const bool flag_expected = outside && !IsFlagged(st, CROWDIK_STATUS_REACHED);
      if (!near_edge && flag_expected != IsFlagged(st, CROWDIK_STATUS_UNREACHABLE))
        flags.Add("chain ", ci, ": target at ", glm::length(to_target), ", reach ",
                  InputReach(s.set, c), ", flags ", st.flags);
      if (!unreachable || c.ik_weight != 1.0f) continue;
      if (st.iterations != 0)
        flags.Add("chain ", ci, ": unreachable, ", st.iterations, " iterations");
      if (std::any_of(in, in + c.effector,
                      [&](const Joint& j) { return HasDirectionLimit(s.set, j); }))
        continue;
      ++checked;
      const glm::vec3 toward = glm::normalize(to_target);
      for (std::uint32_t i = 0; i < c.effector; ++i) {
        const glm::vec3 bone = o[i + 1].position_ws - o[i].position_ws;
        if (glm::length(in[i + 1].position_ws - in[i].position_ws) == 0.0f) continue;
        const float off = glm::length(glm::normalize(bone) - toward);
        if (!(off <= 1e-4f))
          straight.Add("chain ", ci, " bone ", i, ": direction ", Str(glm::normalize(bone)),
                       ", toward target ", Str(toward));
      }
    }
    REQUIRE(checked > 100);
    REQUIRE_NONE(flags);
    REQUIRE_NONE(straight);
  }
}

TEST_CASE("IK weight 0 returns the input pose bitwise", "[properties]") {
  for (const BatchKind kind : kBatchKinds) {
    INFO(Describe(kind));
    crowdik::RandomChainsDesc desc;
    desc.seed = kind.seed;
    desc.features = kind.features;
    desc.degenerate = kind.degenerate;
    ChainSet set = crowdik::RandomChains(desc);
    for (Chain& c : set.chains) c.ik_weight = 0.0f;
    const Output out = SolveSet(set);
    Violations violations;
    for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
      const Chain& c = set.chains[ci];
      for (std::uint32_t i = 0; i < c.joint_count; ++i)
        if (!IsInputPose(OutputOf(out, c)[i], InputOf(set, c)[i]))
          violations.Add("chain ", ci, " joint ", i, " moved");
    }
    REQUIRE_NONE(violations);
  }
}

TEST_CASE("Joints past the effector move rigidly with it", "[properties]") {
  const Solved s = SolveRandom({true, true, 31});
  Violations violations;
  std::size_t tails = 0;
  for (std::size_t ci = 0; ci < s.set.chains.size(); ++ci) {
    const Chain& c = s.set.chains[ci];
    if (IsFlagged(s.out.statuses[ci], CROWDIK_STATUS_INVALID) || c.effector + 1 == c.joint_count)
      continue;
    ++tails;
    const Joint* in = InputOf(s.set, c);
    const JointPose* o = OutputOf(s.out, c);
    const std::uint32_t e = c.effector;
    const glm::quat move = o[e].rotation_ws * glm::conjugate(in[e].rotation_ws);
    for (std::uint32_t j = e + 1; j < c.joint_count; ++j) {
      const glm::vec3 in_offset = in[j].position_ws - in[e].position_ws;
      const glm::vec3 out_offset = o[j].position_ws - o[e].position_ws;
      const float length = glm::length(in_offset);
      const float tolerance = 1e-5f * length + 1e-5f;
      const bool kept = std::abs(glm::length(out_offset) - length) <= tolerance;
      const bool rotated = glm::length(out_offset - move * in_offset) <= 2.0f * tolerance;
      const bool turned = QuatDifference(o[j].rotation_ws, move * in[j].rotation_ws) <= 1e-5f;
      if (!kept || !rotated || !turned)
        violations.Add("chain ", ci, " joint ", j, " (effector ", e, "): offset ", Str(in_offset),
                       " -> ", Str(out_offset), ", expected ", Str(move * in_offset),
                       ", rotation off by ",
                       QuatDifference(o[j].rotation_ws, move * in[j].rotation_ws));
    }
  }
  REQUIRE(tails > 300);
  REQUIRE_NONE(violations);
}

TEST_CASE("Two threads give bitwise the output of one", "[properties][threads]") {
  const Solved s = SolveRandom({true, true, 51}, 3000);
  for (const unsigned threads : {2u, 3u, 0u}) {
    INFO("threads " << threads);
    const Output other = SolveSet(s.set, threads);
    REQUIRE(std::memcmp(other.poses.data(), s.out.poses.data(),
                        s.out.poses.size() * sizeof(JointPose)) == 0);
    REQUIRE(std::memcmp(other.statuses.data(), s.out.statuses.data(),
                        s.out.statuses.size() * sizeof(ChainStatus)) == 0);
  }
}
