// Tests of the CPU reference solver, crowdik::cpu::Solve: properties over seeded random batches
// (crowdik::RandomChains) and the named degenerate cases of docs/ALGORITHM.md. Expected values
// are computed here with GLM (glm::length, glm::cross, glm::angleAxis) and atan2, independently
// of the solver's helpers in cpu_reference/src/fabrik_math.h.
#include <crowdik/chain_solver.h>
#include <crowdik/scenarios.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include "../test_support.h"
#include <cmath>
#include <cstring>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace crowdik::test;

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

// ---- Solving and comparing ------------------------------------------------------------------

struct Output {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> statuses;
};

Output SolveSet(const ChainSet& set, unsigned thread_count = 1) {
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


bool IsFlagged(const ChainStatus& s, std::uint32_t flag) { return (s.flags & flag) != 0; }

// Sum of the input bone lengths up to the effector, in the order the spec sums them.
float InputReach(const ChainSet& set, const Chain& c) {
  const Joint* in = InputOf(set, c);
  float reach = 0.0f;
  for (std::uint32_t i = 0; i < c.effector; ++i)
    reach = reach + glm::length(in[i + 1].position_ws - in[i].position_ws);
  return reach;
}

bool HasDirectionLimit(const ChainSet& set, const Joint& j) {
  return j.limit != CROWDIK_NO_LIMIT &&
         (set.limits[j.limit].type & (CROWDIK_LIMIT_HINGE | CROWDIK_LIMIT_CONE)) != 0;
}

bool UnitQuat(glm::quat q) { return std::abs(glm::dot(q, q) - 1.0f) <= 1e-3f; }
bool InUnitInterval(float w) { return w >= 0.0f && w <= 1.0f; }  // false for NaN

// What docs/ALGORITHM.md "Validate" rejects, as far as RandomChains and the hand-built cases
// below produce it: bad counts, non-finite floats, weights outside [0, 1], non-unit rotations,
// a pole of zero length, limit indices past the limit array.
bool ShouldBeInvalid(const ChainSet& set, const Chain& c) {
  if (c.joint_count < 2 || c.joint_count > CROWDIK_MAX_JOINTS || c.effector < 1 ||
      c.effector >= c.joint_count || c.max_iterations > CROWDIK_MAX_ITERATIONS)
    return true;
  if (!Finite(c.target_position_ws) || !Finite(c.pole_direction_ws) ||
      !Finite(c.target_rotation_ws) || !Finite(c.root_parent_rotation_ws) ||
      !std::isfinite(c.tolerance) || c.tolerance < 0.0f)
    return true;
  if (!InUnitInterval(c.orientation_weight) || !InUnitInterval(c.pole_weight) ||
      !InUnitInterval(c.ik_weight))
    return true;
  if (!UnitQuat(c.target_rotation_ws) || !UnitQuat(c.root_parent_rotation_ws)) return true;
  if (c.pole_weight > 0.0f && !(glm::length(c.pole_direction_ws) > 1e-6f)) return true;
  const Joint* in = InputOf(set, c);
  for (std::uint32_t i = 0; i < c.joint_count; ++i) {
    if (!Finite(in[i].position_ws) || !Finite(in[i].rotation_ws) || !UnitQuat(in[i].rotation_ws) ||
        !InUnitInterval(in[i].orientation_weight))
      return true;
    if (in[i].limit != CROWDIK_NO_LIMIT && in[i].limit >= set.limits.size()) return true;
  }
  return false;
}

// The shortest rotation from unit a to unit b, by axis and angle.
glm::quat Swing(glm::vec3 a, glm::vec3 b) {
  const glm::vec3 axis = glm::cross(a, b);
  const float s = glm::length(axis);
  if (s == 0.0f) return kIdentity;
  return glm::angleAxis(std::atan2(s, glm::dot(a, b)), axis / s);
}

float AngleBetween(glm::vec3 a, glm::vec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}


std::string Str(glm::vec3 v) {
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

Solved SolveRandom(BatchKind kind, std::uint32_t count = 2000) {
  crowdik::RandomChainsDesc desc;
  desc.count = count;
  desc.seed = kind.seed;
  desc.features = kind.features;
  desc.degenerate = kind.degenerate;
  Solved s{crowdik::RandomChains(desc), {}};
  s.out = SolveSet(s.set);
  return s;
}

std::string Describe(BatchKind kind) {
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
ChainSet OneChain(const std::vector<glm::vec3>& positions, glm::vec3 target) {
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
std::vector<glm::vec3> BentPositions(TestRng& rng, std::size_t joint_count, glm::vec3 root) {
  std::vector<glm::vec3> p{root};
  glm::vec3 d = rng.Direction();
  while (p.size() < joint_count) {
    p.push_back(p.back() + d * rng.Range(0.2f, 0.5f));
    d = glm::normalize(d + rng.Direction() * 0.8f);
  }
  return p;
}

// Checks for hand-built chains: finite output, bone lengths kept, root in place.
void RequireSoundPose(const ChainSet& set, const Output& out, std::size_t chain) {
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

namespace {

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
          violations.Add("chain ", ci, " joint ", i, ": bend ", angle / kDegree,
                         " deg, range [", r.min_angle / kDegree, ", ", r.max_angle / kDegree, "]");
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

TEST_CASE("Orientation weight 0 leaves each rotation swing times input", "[properties]") {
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
      const float difference = QuatDifference(o[i].rotation_ws, expected);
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
    const glm::dvec3 a = glm::normalize(glm::dvec3(in[1].position_ws - in[0].position_ws));
    const glm::dvec3 b = glm::normalize(glm::dvec3(o[1].position_ws - o[0].position_ws));
    const glm::dquat swing = glm::dquat(o[0].rotation_ws) * glm::conjugate(glm::dquat(in[0].rotation_ws));
    const double error = glm::length(swing * a - b);
    near_half_turn += glm::dot(a, b) < std::cos(179.0 * std::numbers::pi / 180.0);
    worst = std::max(worst, error);
    if (!(error <= 1e-5)) violations.Add("chain ", ci, ": swing carries the bone ", error, " off its new direction");
  }
  std::printf("half turns: %zu of %zu bones turned by 179-180 degrees, worst |swing(a) - b| %.3g\n",
              near_half_turn, set.chains.size(), worst);
  CHECK(near_half_turn > 19000);
  REQUIRE_NONE(violations);
}

TEST_CASE("Invalid chains are flagged and leave their neighbours alone", "[properties][invalid]") {
  for (const BatchKind kind : {kBatchKinds[2], kBatchKinds[3]}) {
    INFO(Describe(kind));
    const Solved s = SolveRandom(kind, 3000);
    // The same batch without its invalid chains, joints packed again.
    ChainSet valid_only;
    valid_only.limits = s.set.limits;
    std::vector<std::size_t> kept;
    Violations violations;
    for (std::size_t ci = 0; ci < s.set.chains.size(); ++ci) {
      const Chain& c = s.set.chains[ci];
      const ChainStatus& st = s.out.statuses[ci];
      const bool invalid = ShouldBeInvalid(s.set, c);
      if (invalid != IsFlagged(st, CROWDIK_STATUS_INVALID))
        violations.Add("chain ", ci, ": expected invalid ", invalid, ", flags ", st.flags);
      if (!invalid) {
        Chain moved = c;
        moved.joint_offset = static_cast<std::uint32_t>(valid_only.joints.size());
        valid_only.chains.push_back(moved);
        valid_only.joints.insert(valid_only.joints.end(), InputOf(s.set, c),
                                 InputOf(s.set, c) + c.joint_count);
        kept.push_back(ci);
        continue;
      }
      if (st.flags != CROWDIK_STATUS_INVALID || st.iterations != 0 || !SameBits(st.distance, 0.0f))
        violations.Add("chain ", ci, ": invalid with status ", st.flags, ", ", st.iterations, ", ",
                       st.distance);
      for (std::uint32_t i = 0; i < c.joint_count; ++i)
        if (!IsInputPose(OutputOf(s.out, c)[i], InputOf(s.set, c)[i]))
          violations.Add("chain ", ci, " joint ", i, ": invalid, but moved");
    }
    const std::size_t invalid_count = s.set.chains.size() - kept.size();
    WARN(Describe(kind) << ": " << invalid_count << " invalid chains of " << s.set.chains.size());
    REQUIRE(invalid_count > 30);
    REQUIRE_NONE(violations);

    const Output alone = SolveSet(valid_only);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const Chain& c = s.set.chains[kept[k]];
      const JointPose* with = OutputOf(s.out, c);
      const JointPose* without = OutputOf(alone, valid_only.chains[k]);
      if (!SameBits(s.out.statuses[kept[k]], alone.statuses[k]) ||
          !std::equal(with, with + c.joint_count, without, SamePose))
        violations.Add("chain ", kept[k], ": differs when solved without the invalid chains");
    }
    REQUIRE_NONE(violations);
  }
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

// ---- Named edge cases -------------------------------------------------------------------------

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

namespace {

// A three-chain batch: good neighbours around chain 1, the one under test.
ChainSet Sandwich(const ChainSet& middle) {
  TestRng rng(70);
  ChainSet set = OneChain(BentPositions(rng, 5, {1, 0, 0}), {1.2f, 0.5f, 0.3f});
  set.Append(middle);
  set.Append(OneChain(BentPositions(rng, 6, {-1, 0, 0}), {-1.3f, 0.2f, 0.4f}));
  return set;
}

// Chain 1 of `set` is invalid: flagged, output = input, and chains 0 and 2 solve as they would
// without it.
void RequireInvalidMiddle(const ChainSet& set) {
  const Output out = SolveSet(set);
  const Chain& c = set.chains[1];
  REQUIRE(out.statuses[1].flags == CROWDIK_STATUS_INVALID);
  REQUIRE(out.statuses[1].iterations == 0);
  REQUIRE(SameBits(out.statuses[1].distance, 0.0f));
  for (std::uint32_t i = 0; i < c.joint_count; ++i)
    REQUIRE(IsInputPose(OutputOf(out, c)[i], InputOf(set, c)[i]));
  for (const std::size_t n : {0u, 2u}) {
    INFO("neighbour " << n);
    const Chain& nc = set.chains[n];
    ChainSet alone;
    alone.joints.assign(InputOf(set, nc), InputOf(set, nc) + nc.joint_count);
    alone.chains.push_back(nc);
    alone.chains[0].joint_offset = 0;
    const Output expected = SolveSet(alone);
    REQUIRE(std::equal(expected.poses.begin(), expected.poses.end(), OutputOf(out, nc), SamePose));
    REQUIRE(SameBits(expected.statuses[0], out.statuses[n]));
  }
}

}  // namespace

TEST_CASE("NaNOrInfInput", "[edge][invalid]") {
  TestRng rng(71);
  ChainSet base = OneChain(BentPositions(rng, 4, {0, 0, 0}), {0.3f, 0.4f, 0.2f});
  base.chains[0].pole_weight = 0.5f;
  base.chains[0].orientation_weight = 0.5f;
  base.joints[3].orientation_weight = 1.0f;
  base.joints[1].limit = 0;
  base.limits.push_back(crowdik::ConeLimit({0, 1, 0}, 60.0f * kDegree));
  {
    const ChainSet set = Sandwich(base);
    REQUIRE(SolveSet(set).statuses[1].flags != CROWDIK_STATUS_INVALID);  // valid before
  }
  using Put = std::function<void(ChainSet&, float)>;
  const std::pair<const char*, Put> fields[] = {
      {"root position", [](ChainSet& s, float v) { s.joints[0].position_ws.x = v; }},
      {"joint position", [](ChainSet& s, float v) { s.joints[2].position_ws.y = v; }},
      {"joint rotation", [](ChainSet& s, float v) { s.joints[1].rotation_ws.w = v; }},
      {"effector rotation", [](ChainSet& s, float v) { s.joints[3].rotation_ws.z = v; }},
      {"joint orientation weight",
       [](ChainSet& s, float v) { s.joints[2].orientation_weight = v; }},
      {"target position", [](ChainSet& s, float v) { s.chains[0].target_position_ws.z = v; }},
      {"target rotation", [](ChainSet& s, float v) { s.chains[0].target_rotation_ws.x = v; }},
      {"pole direction", [](ChainSet& s, float v) { s.chains[0].pole_direction_ws.y = v; }},
      {"root parent rotation",
       [](ChainSet& s, float v) { s.chains[0].root_parent_rotation_ws.y = v; }},
      {"tolerance", [](ChainSet& s, float v) { s.chains[0].tolerance = v; }},
      {"orientation weight", [](ChainSet& s, float v) { s.chains[0].orientation_weight = v; }},
      {"pole weight", [](ChainSet& s, float v) { s.chains[0].pole_weight = v; }},
      {"ik weight", [](ChainSet& s, float v) { s.chains[0].ik_weight = v; }},
      {"limit axis", [](ChainSet& s, float v) { s.limits[0].axis_ls.z = v; }},
      {"limit cone angle", [](ChainSet& s, float v) { s.limits[0].cone_sin = v; }},
  };
  for (const auto& [name, put] : fields) {
    for (const float bad : {kNaN, kInf, -kInf}) {
      INFO(name << " = " << bad);
      ChainSet middle = base;
      put(middle, bad);
      RequireInvalidMiddle(Sandwich(middle));
    }
  }
}

TEST_CASE("BadCounts", "[edge][invalid]") {
  TestRng rng(72);
  const auto chain_of = [&](std::size_t joints) {
    return OneChain(BentPositions(rng, joints, {0, 0, 0}), {0.2f, 0.3f, 0.1f});
  };
  SECTION("invalid") {
    std::vector<std::pair<const char*, ChainSet>> cases;
    ChainSet empty = chain_of(2);
    empty.joints.clear();
    empty.chains[0].joint_count = 0;
    empty.chains[0].effector = 0;
    cases.emplace_back("joint_count 0", empty);
    cases.emplace_back("joint_count 1", chain_of(1));
    for (const std::uint32_t effector : {0u, 4u, 5u, 1000u}) {
      ChainSet bad = chain_of(4);
      bad.chains[0].effector = effector;
      cases.emplace_back(effector == 0 ? "effector 0" : "effector >= joint_count", bad);
    }
    ChainSet many = chain_of(4);
    many.chains[0].max_iterations = CROWDIK_MAX_ITERATIONS + 1;
    cases.emplace_back("max_iterations 1025", many);
    for (const auto& [name, middle] : cases) {
      INFO(name);
      RequireInvalidMiddle(Sandwich(middle));
    }
  }
  SECTION("the limits themselves are valid") {
    std::vector<ChainSet> cases{chain_of(2), chain_of(CROWDIK_MAX_JOINTS)};
    ChainSet first = chain_of(4);
    first.chains[0].effector = 1;
    cases.push_back(first);
    ChainSet many = chain_of(4);
    many.chains[0].max_iterations = CROWDIK_MAX_ITERATIONS;
    cases.push_back(many);
    for (const ChainSet& set : cases) {
      INFO("joint_count " << set.chains[0].joint_count << ", effector " << set.chains[0].effector);
      const Output out = SolveSet(set);
      REQUIRE_FALSE(IsFlagged(out.statuses[0], CROWDIK_STATUS_INVALID));
      RequireSoundPose(set, out, 0);
    }
  }
}

TEST_CASE("ValidateBatchRejectsOverlap", "[edge][batch]") {
  TestRng rng(73);
  ChainSet set;
  for (int k = 0; k < 3; ++k) set.Append(OneChain(BentPositions(rng, 3, {}), {0.1f, 0.2f, 0.3f}));
  set.joints.push_back(set.joints.back());  // one joint no chain uses
  const JointPose sentinel{glm::vec3(7.0f), glm::quat(0.0f, 7.0f, 0.0f, 0.0f)};
  std::vector<JointPose> poses(set.joints.size(), sentinel);
  std::vector<ChainStatus> statuses(set.chains.size(), ChainStatus{7, 7, 7.0f});

  REQUIRE_FALSE(crowdik::cpu::Solve(set.Batch(), {poses, statuses}));
  REQUIRE(SamePose(poses.back(), sentinel));  // unreferenced joints are left untouched

  const auto message = [&](const ChainSet& bad, std::vector<JointPose>& p,
                           std::vector<ChainStatus>& s) {
    std::fill(p.begin(), p.end(), sentinel);
    const crowdik::Error refused = crowdik::ValidateBatch(bad.Batch(), {p, s});
    REQUIRE(refused.code == crowdik::ErrorCode::kInvalidInput);
    const crowdik::Error solved = crowdik::cpu::Solve(bad.Batch(), {p, s});
    REQUIRE(solved.code == refused.code);
    REQUIRE(solved.message == refused.message);
    const std::string text = refused.message;
    // Nothing solved.
    REQUIRE(
        std::all_of(p.begin(), p.end(), [&](const JointPose& j) { return SamePose(j, sentinel); }));
    return text;
  };
  SECTION("overlapping chains") {
    ChainSet bad = set;
    bad.chains[1].joint_offset = 2;
    REQUIRE_THAT(message(bad, poses, statuses), Catch::Contains("chain 1"));
  }
  SECTION("a chain before the previous one") {
    ChainSet bad = set;
    bad.chains[2].joint_offset = 0;
    REQUIRE_THAT(message(bad, poses, statuses), Catch::Contains("chain 2"));
  }
  SECTION("a chain longer than CROWDIK_MAX_JOINTS") {
    ChainSet bad;
    bad.Append(OneChain(BentPositions(rng, CROWDIK_MAX_JOINTS + 1, {}), {0.1f, 0.2f, 0.3f}));
    std::vector<JointPose> p(bad.joints.size());
    std::vector<ChainStatus> st(bad.chains.size());
    REQUIRE_THAT(message(bad, p, st), Catch::Contains("chain 0 has 65 joints"));
  }
  SECTION("a chain past the joint array") {
    ChainSet bad = set;
    bad.chains[2].joint_count = 5;
    REQUIRE_THAT(message(bad, poses, statuses), Catch::Contains("chain 2"));
  }
  SECTION("output spans of the wrong size") {
    std::vector<JointPose> short_poses(set.joints.size() - 1);
    REQUIRE_THAT(message(set, short_poses, statuses), Catch::Contains("poses"));
    std::vector<ChainStatus> long_statuses(set.chains.size() + 1);
    REQUIRE_THAT(message(set, poses, long_statuses), Catch::Contains("statuses"));
  }
}

TEST_CASE("FullTurnHinge constrains nothing", "[edge][limits]") {
  const float pi = std::numbers::pi_v<float>;
  for (const auto& [lo, hi] : {std::pair{0.0f, 2.0f * pi}, std::pair{-pi, pi},
                               std::pair{-0.1f, 2.0f * pi - 0.1f}}) {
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
      set.limits.push_back(crowdik::HingeLimit({0, 0, 1}, {1, 0, 0}, 90.0f * kDegree,
                                               90.0f * kDegree + width));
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
    c.target_rotation_ws = glm::normalize(glm::angleAxis(std::numbers::pi_v<float>, rng.Direction()) * r);
    const Output out = SolveSet(set);
    const JointPose* o = out.poses.data();
    const glm::quat move = o[1].rotation_ws * glm::conjugate(set.joints[1].rotation_ws);
    for (std::uint32_t j = 2; j < 4; ++j) {
      const glm::vec3 rigid = o[1].position_ws + move * (set.joints[j].position_ws - set.joints[1].position_ws);
      const float off = glm::length(o[j].position_ws - rigid);
      const float turn = QuatDifference(o[j].rotation_ws, move * set.joints[j].rotation_ws);
      if (!(off <= 1e-4f) || !(turn <= 1e-4f))
        violations.Add("case ", k, " joint ", j, ": ", off, " m from its rigid place, rotation off by ", turn);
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
      REQUIRE_FALSE((IsFlagged(st, CROWDIK_STATUS_REACHED) && IsFlagged(st, CROWDIK_STATUS_UNREACHABLE)));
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
