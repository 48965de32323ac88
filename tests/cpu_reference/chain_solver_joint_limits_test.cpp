// Joint limits in the CPU reference solver: hinges and cones in random frames, the clamp to the
// nearer end of a hinge's range, full-turn, half-turn and zero-width ranges, cones turned back.
#include "chain_test_support.h"

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace {

float AngleBetween(glm::vec3 a, glm::vec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// Chains of 4 joints whose joints 0..2 get a hinge or a cone with probability 2/3 each, in random
// parent frames (random input rotations and root parent rotation), with targets from 0.3 to 1.3
// x reach. `HingeRange` keeps each hinge's range in angles as built, for the check.
struct HingeRange {
  float min_angle, max_angle;
};

ChainSet LimitedChains(bool hinges, std::vector<HingeRange>& ranges, std::vector<float>& cones) {
  TestRng rng(hinges ? 101 : 102);
  ChainSet set;
  for (int k = 0; k < 600; ++k) {
    const std::vector<glm::vec3> p = BentPositions(rng, 4, rng.Direction() * 2.0f);
    ChainSet one = OneChain(p, {});
    Chain& c = one.chains[0];
    const glm::vec3 toward = rng.Direction();
    c.target_position_ws = p[0] + toward * (InputReach(one, c) * rng.Range(0.3f, 1.3f));
    c.root_parent_rotation_ws = rng.Rotation();
    c.max_iterations = 32;
    for (Joint& j : one.joints) j.rotation_ws = rng.Rotation();
    for (std::uint32_t i = 0; i < 3; ++i) {
      if (rng.Range(0, 3) < 1) continue;
      const glm::vec3 axis = rng.Direction();
      one.joints[i].limit = static_cast<std::uint32_t>(one.limits.size());
      if (hinges) {
        const glm::vec3 reference = glm::normalize(glm::cross(axis, rng.Direction()));
        // Up to 210 degrees wide, so that both branches of the range test are used.
        const HingeRange r{-rng.Range(0.0f, 60.0f) * kDegree, rng.Range(30.0f, 150.0f) * kDegree};
        one.limits.push_back(crowdik::HingeLimit(axis, reference, r.min_angle, r.max_angle));
        ranges.push_back(r);
      } else {
        const float half_angle = rng.Range(15.0f, 80.0f) * kDegree;
        one.limits.push_back(crowdik::ConeLimit(axis, half_angle));
        cones.push_back(half_angle);
      }
    }
    set.Append(one);
  }
  return set;
}

// The frame joint i's limit is stated in, rebuilt from the output pose (docs/ALGORITHM.md "Joint
// limits"): root_parent_rotation_ws for the root, else the swing of bone i-1 from its input to
// its output direction times joint i-1's input rotation.
glm::quat ParentFrame(const Chain& c, const Joint* in, const JointPose* o, std::uint32_t i) {
  if (i == 0) return c.root_parent_rotation_ws;
  const glm::vec3 in_dir = glm::normalize(in[i].position_ws - in[i - 1].position_ws);
  const glm::vec3 out_dir = glm::normalize(o[i].position_ws - o[i - 1].position_ws);
  return Swing(in_dir, out_dir) * in[i - 1].rotation_ws;
}

void CheckLimitedChains(bool hinges) {
  std::vector<HingeRange> ranges;
  std::vector<float> cones;
  const ChainSet set = LimitedChains(hinges, ranges, cones);
  const Output out = SolveSet(set);
  Violations violations;
  std::size_t limited = 0, joints_checked = 0;
  for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
    const Chain& c = set.chains[ci];
    const ChainStatus& st = out.statuses[ci];
    // Limits act in ForwardReach and StretchToward: an unsolved input pose need not obey them.
    if (st.iterations == 0 && !IsFlagged(st, CROWDIK_STATUS_UNREACHABLE)) {
      violations.Add("chain ", ci, ": not solved, flags ", st.flags);
      continue;
    }
    limited += IsFlagged(st, CROWDIK_STATUS_LIMITED);
    const Joint* in = InputOf(set, c);
    const JointPose* o = OutputOf(out, c);
    for (std::uint32_t i = 0; i < c.effector; ++i) {
      if (in[i].limit == CROWDIK_NO_LIMIT) continue;
      ++joints_checked;
      const JointLimit& l = set.limits[in[i].limit];
      const glm::quat frame = ParentFrame(c, in, o, i);
      const glm::vec3 u = glm::normalize(o[i + 1].position_ws - o[i].position_ws);
      const glm::vec3 axis = frame * l.axis_ls;
      if (hinges) {
        // The bend angle from the reference, signed by the side of the hinge's positive
        // rotation; the bend plane itself is free (docs/ALGORITHM.md, "Joint limits").
        const glm::vec3 ref = frame * l.reference_ls;
        const glm::vec3 positive = glm::cross(axis, ref);
        const glm::vec3 across = u - ref * glm::dot(u, ref);
        const float sign = glm::dot(across, positive) < 0.0f ? -1.0f : 1.0f;
        const float angle = std::atan2(sign * glm::length(across), glm::dot(u, ref));
        const HingeRange& r = ranges[in[i].limit];
        if (!(angle >= r.min_angle - 1e-4f) || !(angle <= r.max_angle + 1e-4f))
          violations.Add("chain ", ci, " joint ", i, ": bend ", angle / kDegree, " deg, range [",
                         r.min_angle / kDegree, ", ", r.max_angle / kDegree, "]");
      } else {
        const float angle = AngleBetween(u, axis);
        if (!(angle <= cones[in[i].limit] + 1e-4f))
          violations.Add("chain ", ci, " joint ", i, ": ", angle / kDegree,
                         " deg from the cone axis, half angle ", cones[in[i].limit] / kDegree);
      }
    }
  }
  WARN((hinges ? "hinges: " : "cones: ")
       << joints_checked << " limited joints checked, " << limited << " of " << set.chains.size()
       << " chains flagged LIMITED");
  REQUIRE_NONE(violations);
  REQUIRE(limited > set.chains.size() / 5);  // the limits did have to clamp
}

}  // namespace

TEST_CASE("Hinge limits are respected", "[properties][limits]") { CheckLimitedChains(true); }

TEST_CASE("Cone limits are respected", "[properties][limits]") { CheckLimitedChains(false); }

namespace {

// Angle from b to a, in (-pi, pi].
float WrappedDifference(float a, float b) {
  const float two_pi = 2.0f * std::numbers::pi_v<float>;
  float d = std::fmod(a - b, two_pi);
  if (d > std::numbers::pi_v<float>) d -= two_pi;
  if (d <= -std::numbers::pi_v<float>) d += two_pi;
  return d;
}

}  // namespace

TEST_CASE("A hinge clamps to the nearer end of its range", "[limits]") {
  // One bone with a hinge at the root: FABRIK points it at the target, the hinge measures the
  // bend from its reference (signed by the side of its axis, in whatever plane the bone is) and
  // clamps it to the nearer end, staying in that plane.
  TestRng rng(103);
  std::size_t clamped = 0;
  for (int k = 0; k < 300; ++k) {
    INFO("chain " << k);
    const glm::vec3 root = rng.Direction();
    const glm::vec3 tip = root + rng.Direction() * 0.4f;
    const glm::vec3 target_direction = rng.Direction();
    ChainSet set = OneChain({root, tip}, root + target_direction * rng.Range(0.1f, 1.0f));
    Chain& c = set.chains[0];
    c.root_parent_rotation_ws = rng.Rotation();
    const glm::vec3 axis = rng.Direction();
    const glm::vec3 reference = glm::normalize(glm::cross(axis, rng.Direction()));
    const float min_angle = -rng.Range(0.0f, 90.0f) * kDegree;
    const float max_angle = rng.Range(0.0f, 150.0f) * kDegree;
    set.limits.push_back(crowdik::HingeLimit(axis, reference, min_angle, max_angle));
    set.joints[0].limit = 0;
    const Output out = SolveSet(set);

    const glm::vec3 axis_ws = c.root_parent_rotation_ws * axis;
    const glm::vec3 ref_ws = c.root_parent_rotation_ws * reference;
    const glm::vec3 positive_ws = glm::cross(axis_ws, ref_ws);
    const glm::vec3 toward = glm::normalize(c.target_position_ws - root);
    const glm::vec3 across = toward - ref_ws * glm::dot(toward, ref_ws);
    const float sign = glm::dot(across, positive_ws) < 0.0f ? -1.0f : 1.0f;
    const glm::vec3 side_ws = glm::normalize(across) * sign;  // the bend plane's positive side
    float angle = std::atan2(sign * glm::length(across), glm::dot(toward, ref_ws));
    if (angle < min_angle || angle > max_angle) {
      ++clamped;
      angle = std::abs(WrappedDifference(angle, min_angle)) <=
                      std::abs(WrappedDifference(angle, max_angle))
                  ? min_angle
                  : max_angle;
    }
    const glm::vec3 expected = ref_ws * std::cos(angle) + side_ws * std::sin(angle);
    const glm::vec3 u = glm::normalize(out.poses[1].position_ws - root);
    INFO("bone " << Str(u) << ", expected " << Str(expected));
    REQUIRE(glm::length(u - expected) <= 1e-4f);
  }
  REQUIRE(clamped > 50);
}

TEST_CASE("FullTurnHinge constrains nothing", "[edge][limits]") {
  const float pi = std::numbers::pi_v<float>;
  for (const auto& [lo, hi] :
       {std::pair{0.0f, 2.0f * pi}, std::pair{-pi, pi}, std::pair{-0.1f, 2.0f * pi - 0.1f}}) {
    CAPTURE(lo, hi);
    // In the z = 0 plane about the z axis: every in-plane target is allowed.
    ChainSet set = OneChain({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {0.3f, 1.5f, 0.0f});
    set.limits.push_back(crowdik::HingeLimit({0, 0, 1}, {1, 0, 0}, lo, hi));
    set.joints[1].limit = 0;
    const Output out = SolveSet(set);
    CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_REACHED));
    CHECK_FALSE(IsFlagged(out.statuses[0], CROWDIK_STATUS_LIMITED));
  }
}

TEST_CASE("TwistLimitOfHalfTurn is a valid limit", "[edge][limits]") {
  const float pi = std::numbers::pi_v<float>;
  ChainSet set = OneChain({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {1.0f, 1.0f, 0.0f});
  set.limits.push_back(crowdik::TwistLimit(crowdik::JointLimit{}, -pi, pi));
  set.joints[1].limit = 0;
  const Output out = SolveSet(set);
  CHECK_FALSE(IsFlagged(out.statuses[0], CROWDIK_STATUS_INVALID));
  CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_REACHED));
}

// ---- Cases found from outside (issue "Wrong answers found from outside") ---------------------

namespace {

// The signed bend of bone direction u from the hinge's reference in the frame `frame`, as
// CheckLimitedChains measures it.
float HingeBend(const JointLimit& l, glm::quat frame, glm::vec3 u) {
  const glm::vec3 axis = frame * l.axis_ls;
  const glm::vec3 ref = frame * l.reference_ls;
  const glm::vec3 across = u - ref * glm::dot(u, ref);
  const float sign = glm::dot(across, glm::cross(axis, ref)) < 0.0f ? -1.0f : 1.0f;
  return std::atan2(sign * glm::length(across), glm::dot(u, ref));
}

}  // namespace

TEST_CASE("A zero-width or tiny hinge range locks the joint", "[edge][limits]") {
  SECTION("a 3-joint chain at [90, 90] degrees and just wider") {
    for (const float width : {0.0f, 1e-8f, 1e-6f, 1e-3f}) {
      CAPTURE(width);
      ChainSet set = OneChain({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {1.2f, 0.3f, 0.4f});
      set.limits.push_back(
          crowdik::HingeLimit({0, 0, 1}, {1, 0, 0}, 90.0f * kDegree, 90.0f * kDegree + width));
      set.joints[1].limit = 0;
      const Output out = SolveSet(set);
      const glm::vec3 u = glm::normalize(out.poses[2].position_ws - out.poses[1].position_ws);
      const glm::quat frame = ParentFrame(set.chains[0], set.joints.data(), out.poses.data(), 1);
      const float bend = HingeBend(set.limits[0], frame, u);
      CHECK(bend >= 90.0f * kDegree - 1e-4f);
      CHECK(bend <= 90.0f * kDegree + width + 1e-4f);
      CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_LIMITED));
      RequireSoundPose(set, out, 0);
    }
  }
  SECTION("random chains with zero and tiny ranges") {
    TestRng rng(111);
    ChainSet set;
    std::vector<std::pair<float, float>> ranges;
    for (int k = 0; k < 2000; ++k) {
      ChainSet one = OneChain(BentPositions(rng, 2 + k % 5, rng.Direction()), rng.Direction());
      one.chains[0].root_parent_rotation_ws = rng.Rotation();
      for (std::uint32_t i = 0; i + 1 < one.chains[0].joint_count; ++i) {
        const glm::vec3 axis = rng.Direction();
        const glm::vec3 reference = glm::normalize(glm::cross(axis, rng.Direction()));
        const float lo = rng.Range(-170.0f, 170.0f) * kDegree;
        const float widths[] = {0.0f, 1e-9f, 1e-7f, 1e-5f, 1e-3f};
        const float hi = lo + widths[static_cast<int>(rng.Range(0.0f, 4.999f))];
        one.joints[i].limit = static_cast<std::uint32_t>(one.limits.size());
        one.limits.push_back(crowdik::HingeLimit(axis, reference, lo, hi));
        ranges.emplace_back(lo, hi);
      }
      set.Append(one);
    }
    const Output out = SolveSet(set);
    Violations violations;
    std::size_t checked = 0;
    for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
      const Chain& c = set.chains[ci];
      const ChainStatus& st = out.statuses[ci];
      // Limits act in ForwardReach and StretchToward: an unsolved input pose need not obey them.
      if (st.iterations == 0 && !IsFlagged(st, CROWDIK_STATUS_UNREACHABLE)) continue;
      const Joint* in = InputOf(set, c);
      const JointPose* o = OutputOf(out, c);
      for (std::uint32_t i = 0; i < c.effector; ++i) {
        const auto [lo, hi] = ranges[in[i].limit];
        const glm::vec3 u = glm::normalize(o[i + 1].position_ws - o[i].position_ws);
        const float bend = HingeBend(set.limits[in[i].limit], ParentFrame(c, in, o, i), u);
        ++checked;
        if (!(bend >= lo - 1e-4f && bend <= hi + 1e-4f))
          violations.Add("chain ", ci, " joint ", i, ": bend ", bend / kDegree, " deg, range [",
                         lo / kDegree, ", ", hi / kDegree, "]");
      }
    }
    WARN("zero and tiny hinge ranges: " << checked << " joints checked");
    REQUIRE_NONE(violations);
  }
}

TEST_CASE("A cone keeps the bone's length and angle for a direction opposite its axis",
          "[edge][limits]") {
  const glm::vec3 axis = glm::normalize(glm::vec3(1, 1, 1));
  for (const float degrees : {10.0f, 38.0f, 100.0f, 170.0f}) {
    CAPTURE(degrees);
    // One 1 m bone along the axis; the target exactly opposite, inside the reach.
    ChainSet set = OneChain({{0, 0, 0}, axis}, -axis * 0.5f);
    set.limits.push_back(crowdik::ConeLimit(axis, degrees * kDegree));
    set.joints[0].limit = 0;
    const Output out = SolveSet(set);
    const glm::vec3 bone = out.poses[1].position_ws - out.poses[0].position_ws;
    CHECK(glm::length(bone) == Approx(1.0f).margin(1e-5));
    CHECK(AngleBetween(bone, axis) <= degrees * kDegree + 1e-5f);
    CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_LIMITED));
  }
}

TEST_CASE("A million limited chains with parents turned up to half a turn keep every limit",
          "[properties][limits]") {
  // crowdik::LimitedChains: hinges and cones of every width down to zero, a twist range on
  // every limited joint, the effector's own limit, bones turned by the solve up to and
  // including half a turn. Each limit is measured in the frame ALGORITHM.md defines from the
  // output pose (crowdik::MeasureLimitExcess). In slices, to keep the memory small; a quarter of
  // the chains in the sanitizer run.
  constexpr double kResolution = 1e-5;  // radians
  const auto slice = static_cast<std::uint32_t>(Scaled(100000));
  crowdik::LimitExcess total;
  std::size_t limited = 0, chains = 0;
  for (std::uint64_t s = 0; s < 10; ++s) {
    const ChainSet set = crowdik::LimitedChains(slice, 20261225 + s);
    const Output out = SolveSet(set, 2);
    const crowdik::LimitExcess e =
        crowdik::MeasureLimitExcess(set, out.poses, out.statuses, kResolution);
    chains += set.chains.size();
    for (const ChainStatus& st : out.statuses) limited += IsFlagged(st, CROWDIK_STATUS_LIMITED);
    total.hinges += e.hinges, total.cones += e.cones, total.twists += e.twists;
    total.unmoved_chains += e.unmoved_chains, total.undefined_twists += e.undefined_twists;
    total.hinge = std::max(total.hinge, e.hinge), total.cone = std::max(total.cone, e.cone);
    total.twist = std::max(total.twist, e.twist);
    total.over += e.over;
    for (const std::string& x : e.examples)
      if (total.examples.size() < 8) total.examples.push_back(x);
  }
  WARN(chains << " chains (" << limited << " LIMITED, " << total.unmoved_chains
              << " not moved): " << total.hinges << " hinges, " << total.cones << " cones, "
              << total.twists << " twists checked (" << total.undefined_twists
              << " twists near a half-turn swing left out); largest excess: hinge " << total.hinge
              << ", cone " << total.cone << ", twist " << total.twist << " rad");
  for (const std::string& x : total.examples) UNSCOPED_INFO(x);
  CHECK(total.over == 0);
  CHECK(total.hinges > chains);
  CHECK(total.cones > chains);
  CHECK(total.twists > 2 * chains);
  CHECK(limited > chains / 2);
}

TEST_CASE("ZeroWidthCone holds its bone on the axis", "[edge][limits]") {
  // A bone 2.3e-4 rad off the cone's axis: its cosine rounds to 1, so only the sine test sees
  // it (docs/ALGORITHM.md, "Joint limits").
  // (The bone's y and the cone's cosine both round to 1: the cosine test admitted it.)
  const glm::vec3 axis(0.0f, 1.0f, 0.0f);
  for (const float half_angle : {0.0f, 1e-5f, 1e-4f}) {
    CAPTURE(half_angle);
    const glm::vec3 bone = glm::normalize(glm::vec3(2.3e-4f, 1.0f, 0.0f));
    ChainSet set = OneChain({{0, 0, 0}, bone}, bone * 2.0f);  // beyond reach: stretched
    set.limits.push_back(crowdik::ConeLimit(axis, half_angle));
    set.joints[0].limit = 0;
    const Output out = SolveSet(set);
    const glm::dvec3 u = glm::normalize(glm::dvec3(out.poses[1].position_ws));
    const double angle =
        std::atan2(glm::length(glm::cross(u, glm::dvec3(axis))), glm::dot(u, glm::dvec3(axis)));
    CHECK(angle <= half_angle + 1e-6);
    CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_LIMITED));
  }
}

namespace {

// Joint i's twist about its bone in `frame` (ALGORITHM.md, ClampTwist), in radians.
double TwistIn(glm::quat frame, glm::quat q, glm::vec3 bone) {
  const glm::dquat local = glm::conjugate(glm::dquat(frame)) * glm::dquat(q);
  const glm::dvec3 a = glm::conjugate(glm::dquat(frame)) * glm::normalize(glm::dvec3(bone));
  double h = glm::dot(glm::dvec3(local.x, local.y, local.z), a), w = local.w;
  if (w < 0.0) h = -h, w = -w;
  return 2.0 * std::atan2(h, w);
}

}  // namespace

TEST_CASE("A twist limit holds without an orientation target", "[limits]") {
  // The thigh's case: a joint whose input is twisted 60 degrees about its bone relative to its
  // parent, a twist range of +-30 degrees, no orientation pull. The twist comes out at 30.
  const glm::quat parent = glm::angleAxis(0.4f, glm::normalize(glm::vec3(1, 1, 0)));
  for (const float degrees : {60.0f, -60.0f, 20.0f}) {
    CAPTURE(degrees);
    const glm::vec3 bone = parent * glm::vec3(0, -1, 0);
    ChainSet set = OneChain({{0, 0, 0}, bone * 0.4f, bone * 0.8f},
                            bone * 0.7f + parent * glm::vec3(0, 0, 0.2f));
    set.chains[0].root_parent_rotation_ws = parent;
    set.joints[0].rotation_ws = parent * glm::angleAxis(degrees * kDegree, glm::vec3(0, -1, 0));
    set.limits.push_back(crowdik::TwistLimit(JointLimit{}, -30.0f * kDegree, 30.0f * kDegree));
    set.joints[0].limit = 0;
    const Output out = SolveSet(set);
    const double twist = TwistIn(parent, out.poses[0].rotation_ws,
                                 out.poses[1].position_ws - out.poses[0].position_ws);
    const double expected = std::clamp(degrees, -30.0f, 30.0f) * double{kDegree};
    CHECK(twist == Approx(expected).margin(1e-5));
    CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_LIMITED) == (std::abs(degrees) > 30.0f));
  }
}

TEST_CASE("An effector's limit bounds the bone after it", "[limits]") {
  // A 3-joint chain whose effector (joint 1) is turned by its orientation target so that the
  // bone after it would stand 90 degrees off its parent's; a 10-degree cone and a +-5 degree
  // twist on the effector keep it within both.
  ChainSet set = OneChain({{0, 0, 0}, {0, 1, 0}, {0, 2, 0}}, {0.3f, 0.9f, 0.0f});
  Chain& c = set.chains[0];
  c.effector = 1;
  c.target_rotation_ws =
      glm::angleAxis(1.5707964f, glm::vec3(0, 0, 1)) * glm::angleAxis(0.5f, glm::vec3(0, 1, 0));
  c.orientation_weight = 1.0f;
  set.joints[1].orientation_weight = 1.0f;
  set.limits.push_back(crowdik::TwistLimit(crowdik::ConeLimit({0, 1, 0}, 10.0f * kDegree),
                                           -5.0f * kDegree, 5.0f * kDegree));
  set.joints[1].limit = 0;
  const Output out = SolveSet(set);
  const glm::vec3 parent_bone = out.poses[1].position_ws - out.poses[0].position_ws;
  const glm::vec3 tail = out.poses[2].position_ws - out.poses[1].position_ws;
  const glm::quat frame = Swing({0, 1, 0}, glm::normalize(parent_bone));
  const glm::vec3 axis = frame * glm::vec3(0, 1, 0);
  CHECK(AngleBetween(tail, axis) <= 10.0f * kDegree + 1e-5f);
  CHECK(std::abs(TwistIn(frame, out.poses[1].rotation_ws, tail)) <= 5.0 * kDegree + 1e-5);
  CHECK(glm::length(tail) == Approx(1.0f).margin(1e-5));
  CHECK(IsFlagged(out.statuses[0], CROWDIK_STATUS_LIMITED));
}
