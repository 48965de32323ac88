// Seeded batches of chains (crowdik/scenarios.h).
//
// The same description and seed give the same batch on every machine: every random number comes
// from splitmix64 and becomes a float by exact integer steps, and poses are built with + - * /
// and sqrt only, which IEEE 754 rounds the same everywhere. Only the limit builders
// (HingeLimit, ConeLimit, TwistLimit) evaluate std::cos/std::sin, whose last bit may differ
// between C libraries.
#include <crowdik/scenarios.h>

#include "rng.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace crowdik {

namespace {

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;
constexpr glm::vec3 kUp{0.0f, 1.0f, 0.0f};

using detail::Mix64;
using detail::Rng;

// Powers of ten as exact float literals: the generator uses no pow.
constexpr float kDecades[] = {1e-3f, 1e-2f, 1e-1f, 1e0f, 1e1f, 1e2f,
                              1e3f,  1e4f,  1e5f,  1e6f, 1e7f, 1e8f};

// Log-uniform in [10^lo, 10^(hi+1)), decades counted from 1e-3 (0) to 1e8 (11).
float Decades(Rng& rng, std::uint32_t lo, std::uint32_t hi) {
  return kDecades[rng.Between(lo, hi)] * rng.Range(1.0f, 10.0f);
}

// One generator per chain, so that chain c is the same whatever desc.count is: a smaller batch
// is a prefix of a larger one, and a failing chain can be rebuilt alone.
Rng ChainRng(std::uint64_t seed, std::uint32_t c) { return Rng(Mix64(seed) ^ Mix64(c)); }

// The shortest rotation taking +Y onto the unit vector d.
glm::quat ArcFromUp(glm::vec3 d) {
  if (d.y < -0.999999f) return glm::quat(0.0f, 1.0f, 0.0f, 0.0f);  // half a turn about +X
  return glm::normalize(glm::quat(1.0f + d.y, d.z, 0.0f, -d.x));   // (1 + Y.d, Y x d)
}

enum class Degenerate {
  kNone,
  kZeroLengthBone,
  kTargetAtRoot,
  kTargetAtFullReach,
  kStraightOnLine,
  kStraightOnLineWithPole,
  kPoleParallel,
  kNonFinite,
  kBadJointCount,
  kBadEffector,
  kBadLimitIndex,
  kNonUnitRotation,
  kCount,
};

Degenerate DrawDegenerate(Rng& rng, bool enabled) {
  if (!enabled || !rng.Chance(0.05f)) return Degenerate::kNone;
  return static_cast<Degenerate>(
      rng.Between(1, static_cast<std::uint32_t>(Degenerate::kCount) - 1));
}

std::uint32_t DrawJointCount(Rng& rng, const RandomChainsDesc& desc, Degenerate kind) {
  // More than CROWDIK_MAX_JOINTS would make ValidateBatch refuse the whole batch.
  if (kind == Degenerate::kBadJointCount) return 1u;
  return rng.Between(desc.min_joints, desc.max_joints);
}

// Bone i runs from joint i to joint i+1.
struct Limb {
  std::vector<float> length;
  std::vector<glm::vec3> direction;
};

// A limb with a random bend: each bone's direction is the previous one's, perturbed.
Limb BentLimb(Rng& rng, std::uint32_t joint_count) {
  Limb limb;
  const float bend = rng.Range(0.2f, 0.9f);  // < 1: a perturbed direction never cancels out
  glm::vec3 d = rng.OnSphere();
  for (std::uint32_t i = 0; i + 1 < joint_count; ++i) {
    limb.length.push_back(rng.Range(0.05f, 0.6f));
    limb.direction.push_back(d);
    d = glm::normalize(d + rng.InBall() * bend);
  }
  return limb;
}

Limb StraightLimb(Rng& rng, std::uint32_t joint_count) {
  Limb limb;
  const glm::vec3 d = rng.OnSphere();
  for (std::uint32_t i = 0; i + 1 < joint_count; ++i) {
    limb.length.push_back(rng.Range(0.05f, 0.6f));
    limb.direction.push_back(d);
  }
  return limb;
}

// Wide batches: every bone's length log-uniform from 1e-3 to 1e2 m.
void WidenBones(Rng& rng, Limb& limb) {
  for (float& length : limb.length)
    if (length > 0.0f) length = Decades(rng, 0, 4);
}

// Appends the limb's joints: positions from the root along the bones, each rotation the arc
// from +Y to its bone (the last joint takes its parent's) times a random twist about +Y.
void AddJoints(ChainSet& set, Rng& rng, const Limb& limb, glm::vec3 root) {
  glm::vec3 position = root;
  glm::vec3 d = limb.direction.empty() ? kUp : limb.direction[0];
  for (std::size_t i = 0; i <= limb.length.size(); ++i) {
    if (i < limb.direction.size()) d = limb.direction[i];
    const glm::quat rotation = glm::normalize(ArcFromUp(d) * rng.TwistAboutUp());
    set.joints.push_back({position, rotation, 0.0f, CROWDIK_NO_LIMIT});
    if (i < limb.length.size()) position = position + d * limb.length[i];
  }
}

// Plain FABRIK settings, with the tip as effector (joint_count 1 gets effector 0, invalid).
Chain PlainChain(Rng& rng, std::uint32_t joint_offset, std::uint32_t joint_count) {
  Chain c{};
  c.joint_offset = joint_offset;
  c.joint_count = joint_count;
  c.effector = joint_count - 1;
  const float pick = rng.Unit();
  c.max_iterations = pick < 0.1f ? 8u : pick < 0.2f ? 32u : 16u;
  c.tolerance = rng.Chance(0.2f) ? 1e-3f : 1e-4f;
  c.target_rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  c.pole_direction_ws = glm::vec3(0.0f, 0.0f, 1.0f);
  c.root_parent_rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  c.ik_weight = 1.0f;
  return c;
}

Joint* JointsOf(ChainSet& set, const Chain& c) { return set.joints.data() + c.joint_offset; }
const Joint* JointsOf(const ChainSet& set, const Chain& c) {
  return set.joints.data() + c.joint_offset;
}

// Sum of the bone lengths up to the effector, as the solver computes it.
float Reach(const ChainSet& set, const Chain& c) {
  const Joint* j = JointsOf(set, c);
  float reach = 0.0f;
  for (std::uint32_t i = 0; i < c.effector; ++i) {
    const glm::vec3 bone = j[i + 1].position_ws - j[i].position_ws;
    reach = reach + std::sqrt(bone.x * bone.x + bone.y * bone.y + bone.z * bone.z);
  }
  return reach;
}

// 70 % within 0.9 x reach of the root (a reachable distance), 30 % at 1.1 to 2 x reach.
void PlaceTarget(ChainSet& set, Rng& rng, Chain& c) {
  const glm::vec3 root = JointsOf(set, c)[0].position_ws;
  const float reach = Reach(set, c);
  if (rng.Chance(0.7f)) {
    c.target_position_ws = root + rng.InBall() * (0.9f * reach);
    return;
  }
  const glm::vec3 direction = rng.OnSphere();
  c.target_position_ws = root + direction * (reach * rng.Range(1.1f, 2.0f));
}

void MaybeMidChainEffector(Rng& rng, Chain& c) {
  if (c.joint_count >= 3 && rng.Chance(0.3f)) c.effector = rng.Between(1, c.joint_count - 2);
}

void MaybeAddPole(Rng& rng, Chain& c) {
  if (!rng.Chance(0.4f)) return;
  // Any length will do: the solver only uses the pole's direction.
  const glm::vec3 direction = rng.OnSphere();
  c.pole_direction_ws = direction * rng.Range(0.5f, 2.0f);
  c.pole_weight = rng.Chance(0.5f) ? 1.0f : rng.Range(0.1f, 1.0f);
}

// A limit for a bone whose input direction in its parent's frame is `bone_ls`, centred on the
// input pose (the input pose satisfies it): a hinge about an axis perpendicular to the bone
// with the bone at angle 0 of an elbow-like range, or a cone about the bone; some with twist.
JointLimit RandomLimit(Rng& rng, glm::vec3 bone_ls, bool wide) {
  JointLimit limit{};
  if (rng.Chance(0.5f)) {
    glm::vec3 axis{};
    for (;;) {
      axis = glm::cross(bone_ls, rng.OnSphere());
      if (glm::dot(axis, axis) > 0.01f) break;
    }
    const float min_angle = -rng.Range(0.0f, 30.0f) * kDegree;
    float max_angle = rng.Range(60.0f, 150.0f) * kDegree;
    // Zero-width, tiny (locked by HingeLimit) and just-wide-enough ranges.
    if (wide && rng.Chance(0.2f)) {
      const float width = rng.Range(0.0f, 2e-5f);
      max_angle = min_angle + (rng.Chance(0.5f) ? width : 0.0f);
    }
    limit = HingeLimit(glm::normalize(axis), bone_ls, min_angle, max_angle);
  } else {
    limit = ConeLimit(bone_ls, rng.Range(20.0f, 90.0f) * kDegree);
  }
  if (rng.Chance(0.3f)) {
    const float min_angle = -rng.Range(10.0f, 90.0f) * kDegree;
    const float max_angle = rng.Range(10.0f, 90.0f) * kDegree;
    limit = TwistLimit(limit, min_angle, max_angle);
  }
  return limit;
}

// About half the joints before the effector get a limit. The parent frame of joint i is the
// input rotation of joint i-1 (no swing yet), root_parent_rotation_ws for the root.
void MaybeAddLimits(ChainSet& set, Rng& rng, const Chain& c, bool wide) {
  if (!rng.Chance(0.3f)) return;
  Joint* j = JointsOf(set, c);
  for (std::uint32_t i = 0; i < c.effector; ++i) {
    const glm::vec3 bone = j[i + 1].position_ws - j[i].position_ws;
    if (!rng.Chance(0.5f) || glm::dot(bone, bone) == 0.0f) continue;
    const glm::quat frame = i == 0 ? c.root_parent_rotation_ws : j[i - 1].rotation_ws;
    const glm::vec3 bone_ls = glm::normalize(glm::conjugate(frame) * glm::normalize(bone));
    j[i].limit = static_cast<std::uint32_t>(set.limits.size());
    set.limits.push_back(RandomLimit(rng, bone_ls, wide));
  }
}

void MaybeAddOrientationTarget(ChainSet& set, Rng& rng, Chain& c) {
  if (!rng.Chance(0.3f)) return;
  c.target_rotation_ws = rng.Rotation();
  c.orientation_weight = rng.Chance(0.5f) ? 1.0f : rng.Range(0.1f, 1.0f);
  Joint* j = JointsOf(set, c);
  for (std::uint32_t i = 0; i < c.effector; ++i)
    j[i].orientation_weight = rng.Chance(0.5f) ? rng.Unit() : 0.0f;
  j[c.effector].orientation_weight = 1.0f;
}

void DrawIkWeight(Rng& rng, Chain& c) {
  const float pick = rng.Unit();
  c.ik_weight = pick < 0.2f ? rng.Range(0.05f, 0.95f) : pick < 0.25f ? 0.0f : 1.0f;
}

// Wide batches: iteration caps up to the maximum, 2 % at the maximum with tolerance 0 (they run
// every iteration), tolerances relative to the chain's size, and 10 % of the chains with every
// rotation scaled to |q|^2 = 1 +- 0.0009, inside the accepted 1e-3.
void WidenSettings(ChainSet& set, Rng& rng, Chain& c) {
  const float pick = rng.Unit();
  if (pick < 0.02f) {
    c.max_iterations = CROWDIK_MAX_ITERATIONS;
    c.tolerance = 0.0f;
  } else if (pick < 0.2f) {
    c.max_iterations = rng.Between(0, CROWDIK_MAX_ITERATIONS);
  }
  c.tolerance = c.tolerance * Reach(set, c);
  if (!rng.Chance(0.1f)) return;
  const float scale = std::sqrt(rng.Chance(0.5f) ? 1.0009f : 0.9991f);
  Joint* j = JointsOf(set, c);
  for (std::uint32_t i = 0; i < c.joint_count; ++i) j[i].rotation_ws = j[i].rotation_ws * scale;
  c.target_rotation_ws = c.target_rotation_ws * scale;
  c.root_parent_rotation_ws = c.root_parent_rotation_ws * scale;
}

// Straight limbs (kStraightOnLine*): a target on their own line, inside reach.
void TargetOnLine(ChainSet& set, Rng& rng, Chain& c, bool with_pole) {
  const Joint* j = JointsOf(set, c);
  const glm::vec3 root = j[0].position_ws;
  const glm::vec3 line = glm::normalize(j[1].position_ws - root);
  c.target_position_ws = root + line * (Reach(set, c) * rng.Range(0.2f, 0.9f));
  c.pole_weight = with_pole ? 1.0f : 0.0f;
  if (with_pole) c.pole_direction_ws = rng.OnSphere();
}

// A pole along the root-to-target line, pointing either way: it defines no bending plane.
void PoleParallel(ChainSet& set, Rng& rng, Chain& c) {
  const glm::vec3 to_target = c.target_position_ws - JointsOf(set, c)[0].position_ws;
  c.pole_direction_ws = to_target * (rng.Chance(0.5f) ? 2.0f : -0.5f);
  c.pole_weight = 1.0f;
}

// NaN or +Inf in one input field: a joint position or rotation, the target, a weight, the
// tolerance.
void PutNonFinite(ChainSet& set, Rng& rng, Chain& c) {
  const float bad = rng.Chance(0.5f) ? std::numeric_limits<float>::quiet_NaN()
                                     : std::numeric_limits<float>::infinity();
  Joint& joint = JointsOf(set, c)[rng.Between(0, c.joint_count - 1)];
  switch (rng.Between(0, 7)) {
    case 0:
      joint.position_ws[static_cast<int>(rng.Between(0, 2))] = bad;
      break;
    case 1:
      joint.rotation_ws[static_cast<int>(rng.Between(0, 3))] = bad;
      break;
    case 2:
      c.target_position_ws[static_cast<int>(rng.Between(0, 2))] = bad;
      break;
    case 3:
      joint.orientation_weight = bad;
      break;
    case 4:
      c.orientation_weight = bad;
      break;
    case 5:
      c.pole_weight = bad;
      break;
    case 6:
      c.ik_weight = bad;
      break;
    default:
      c.tolerance = bad;
      break;
  }
}

void BadEffector(Rng& rng, Chain& c) {
  c.effector = rng.Chance(0.5f) ? 0u : rng.Between(c.joint_count, c.joint_count + 3);
}

// An index no batch reaches: later chains still append limits, so limits.size() now would not
// stay out of range.
void BadLimitIndex(ChainSet& set, Rng& rng, const Chain& c) {
  JointsOf(set, c)[rng.Between(0, c.joint_count - 1)].limit = CROWDIK_NO_LIMIT - 1;
}

void NonUnitRotation(ChainSet& set, Rng& rng, const Chain& c) {
  Joint& joint = JointsOf(set, c)[rng.Between(0, c.joint_count - 1)];
  joint.rotation_ws = joint.rotation_ws * (rng.Chance(0.5f) ? rng.Range(1.1f, 2.0f) : 0.5f);
}

// Degenerate cases that keep the pose and change the settings, applied last.
void ApplyDegenerate(ChainSet& set, Rng& rng, Chain& c, Degenerate kind) {
  switch (kind) {
    case Degenerate::kTargetAtRoot:
      c.target_position_ws = JointsOf(set, c)[0].position_ws;
      break;
    case Degenerate::kTargetAtFullReach:
      c.target_position_ws = JointsOf(set, c)[0].position_ws + rng.OnSphere() * Reach(set, c);
      break;
    case Degenerate::kStraightOnLine:
      TargetOnLine(set, rng, c, false);
      break;
    case Degenerate::kStraightOnLineWithPole:
      TargetOnLine(set, rng, c, true);
      break;
    case Degenerate::kPoleParallel:
      PoleParallel(set, rng, c);
      break;
    case Degenerate::kNonFinite:
      PutNonFinite(set, rng, c);
      break;
    case Degenerate::kBadEffector:
      BadEffector(rng, c);
      break;
    case Degenerate::kBadLimitIndex:
      BadLimitIndex(set, rng, c);
      break;
    case Degenerate::kNonUnitRotation:
      NonUnitRotation(set, rng, c);
      break;
    default:
      break;  // the others are built into the pose or the joint count
  }
}

void AddChain(ChainSet& set, Rng& rng, const RandomChainsDesc& desc) {
  const Degenerate kind = DrawDegenerate(rng, desc.degenerate);
  const std::uint32_t joint_count = DrawJointCount(rng, desc, kind);
  const bool straight =
      kind == Degenerate::kStraightOnLine || kind == Degenerate::kStraightOnLineWithPole;
  Limb limb = straight ? StraightLimb(rng, joint_count) : BentLimb(rng, joint_count);
  if (kind == Degenerate::kZeroLengthBone) limb.length[rng.Between(0, joint_count - 2)] = 0.0f;

  if (desc.wide) WidenBones(rng, limb);
  Chain c = PlainChain(rng, static_cast<std::uint32_t>(set.joints.size()), joint_count);
  const glm::vec3 root = rng.InCube() * (desc.wide ? Decades(rng, 3, 11) * 0.98f : 5.0f);
  AddJoints(set, rng, limb, root);
  if (desc.features) {
    MaybeMidChainEffector(rng, c);
    MaybeAddPole(rng, c);
    MaybeAddLimits(set, rng, c, desc.wide);
    MaybeAddOrientationTarget(set, rng, c);
    DrawIkWeight(rng, c);
  }
  PlaceTarget(set, rng, c);
  if (desc.wide) WidenSettings(set, rng, c);
  ApplyDegenerate(set, rng, c, kind);
  set.chains.push_back(c);
}

}  // namespace

void ChainSet::Append(const ChainSet& other) {
  const auto joint_base = static_cast<std::uint32_t>(joints.size());
  const auto limit_base = static_cast<std::uint32_t>(limits.size());
  for (Chain c : other.chains) {
    c.joint_offset += joint_base;
    chains.push_back(c);
  }
  for (Joint j : other.joints) {
    if (j.limit < other.limits.size()) j.limit += limit_base;
    joints.push_back(j);
  }
  limits.insert(limits.end(), other.limits.begin(), other.limits.end());
}

ChainSet HalfTurnChains(std::uint32_t count, std::uint64_t seed) {
  ChainSet set;
  for (std::uint32_t k = 0; k < count; ++k) {
    Rng rng = ChainRng(seed, k);
    const glm::vec3 root = rng.InCube() * 5.0f;
    const glm::vec3 d = rng.OnSphere();
    const float length = rng.Range(0.2f, 2.0f);
    // Off straight behind by atan(t), t up to tan 1 degree; every tenth exactly behind.
    const glm::vec3 side = glm::normalize(glm::cross(d, rng.OnSphere()));
    const float t = k % 10 == 0 ? 0.0f : rng.Range(0.0f, 0.017455065f);
    const glm::vec3 toward = glm::normalize(-d + side * t);
    const std::uint32_t first = static_cast<std::uint32_t>(set.joints.size());
    set.joints.push_back({root, rng.Rotation(), 0.0f, CROWDIK_NO_LIMIT});
    set.joints.push_back({root + d * length, rng.Rotation(), 0.0f, CROWDIK_NO_LIMIT});
    Chain c = PlainChain(rng, first, 2);
    c.target_position_ws = root + toward * length;
    set.chains.push_back(c);
  }
  return set;
}

ChainSet RandomChains(const RandomChainsDesc& desc) {
  assert(2 <= desc.min_joints && desc.min_joints <= desc.max_joints &&
         desc.max_joints <= CROWDIK_MAX_JOINTS);
  ChainSet set;
  set.chains.reserve(desc.count);
  for (std::uint32_t c = 0; c < desc.count; ++c) {
    Rng rng = ChainRng(desc.seed, c);
    AddChain(set, rng, desc);
  }
  return set;
}

}  // namespace crowdik
