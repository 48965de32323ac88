// Seeded batches of chains (crowdik/scenarios.h).
//
// The same description and seed give the same batch on every machine: every random number comes
// from splitmix64 and becomes a float by exact integer steps, and poses are built with + - * /
// and sqrt only, which IEEE 754 rounds the same everywhere. Only the limit builders
// (HingeLimit, ConeLimit, TwistLimit) evaluate std::cos/std::sin, whose last bit may differ
// between C libraries.
#include <crowdik/scenarios.h>

#include "fabrik_math.h"
#include "rng.h"

#include <algorithm>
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

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// One of the tiny widths, or uniform in (0, most).
float LimitWidth(Rng& rng, float most) {
  constexpr float kTinyWidths[] = {0.0f, 1e-6f, 1e-5f, 1e-4f, 1e-3f};
  if (rng.Chance(0.25f)) return kTinyWidths[rng.Between(0, 4)];
  return rng.Range(0.0f, most);
}

glm::vec3 AxisDirection(Rng& rng) {
  glm::vec3 d(0.0f);
  d[static_cast<int>(rng.Between(0, 2))] = rng.Chance(0.5f) ? 1.0f : -1.0f;
  return d;
}

JointLimit AnyLimit(Rng& rng) {
  JointLimit limit{};
  const glm::vec3 axis = rng.OnSphere();
  if (rng.Chance(0.5f)) {
    const glm::vec3 reference = glm::normalize(glm::cross(axis, rng.OnSphere()));
    const float lo = rng.Range(-kPi, kPi);
    limit = HingeLimit(axis, reference, lo, lo + LimitWidth(rng, 2.0f * kPi));
  } else {
    limit = ConeLimit(axis, LimitWidth(rng, kPi));
  }
  const bool zero = rng.Chance(0.25f);
  const float lo = zero ? 0.0f : -rng.Range(0.0f, kPi);
  const float hi = zero ? 0.0f : rng.Range(0.0f, kPi);
  return TwistLimit(limit, lo, hi);
}

}  // namespace

ChainSet LimitedChains(std::uint32_t count, std::uint64_t seed) {
  ChainSet set;
  for (std::uint32_t k = 0; k < count; ++k) {
    Rng rng = ChainRng(seed, k);
    const std::uint32_t n = rng.Between(3, 6);
    const auto first = static_cast<std::uint32_t>(set.joints.size());
    Chain c = PlainChain(rng, first, n);
    c.effector = rng.Chance(0.5f) ? n - 1 : n - 2;
    c.max_iterations = rng.Between(1, 16);
    c.root_parent_rotation_ws = rng.Rotation();
    const bool straight = rng.Chance(0.25f);
    const glm::vec3 line = AxisDirection(rng);
    glm::vec3 at = rng.InCube();
    float reach = 0.0f;
    for (std::uint32_t i = 0; i < n; ++i) {
      set.joints.push_back(
          {at, rng.Rotation(), rng.Chance(0.5f) ? rng.Unit() : 0.0f, CROWDIK_NO_LIMIT});
      const float length = rng.Range(0.2f, 1.0f);
      if (i < c.effector) reach += length;
      at += (straight ? line : rng.OnSphere()) * length;
    }
    const glm::vec3 root = set.joints[first].position_ws;
    const float pick = rng.Unit();
    if (straight)
      c.target_position_ws = root - line * (reach * rng.Range(0.3f, 1.5f));
    else if (pick < 0.4f)  // behind the first bone
      c.target_position_ws = root - glm::normalize(set.joints[first + 1].position_ws - root) *
                                        (reach * rng.Range(0.3f, 1.5f));
    else
      c.target_position_ws = root + rng.InBall() * (reach * 1.3f);
    if (rng.Chance(0.5f)) {
      c.target_rotation_ws = rng.Rotation();
      c.orientation_weight = rng.Chance(0.5f) ? 1.0f : rng.Unit();
    }
    if (rng.Chance(0.5f)) {
      c.pole_direction_ws = rng.OnSphere();
      c.pole_weight = rng.Chance(0.5f) ? 1.0f : rng.Unit();
    }
    const std::uint32_t limited = c.effector + 1 < n ? c.effector + 1 : c.effector;
    for (std::uint32_t i = 0; i < limited; ++i) {
      set.joints[first + i].limit = static_cast<std::uint32_t>(set.limits.size());
      set.limits.push_back(AnyLimit(rng));
    }
    set.chains.push_back(c);
  }
  return set;
}

namespace {

using detail::Quat;
using detail::Vec3;

glm::dquat Dquat(Quat q) { return glm::dquat(q.w, q.x, q.y, q.z); }

// How far `angle` lies outside the arc from `lo` counterclockwise by `width` (both radians).
double OutsideArc(double angle, double lo, double width) {
  const double turn = 2.0 * std::numbers::pi;
  double d = std::fmod(angle - lo, turn);
  if (d < 0.0) d += turn;
  return d <= width ? 0.0 : std::min(d - width, turn - d);
}

struct LimitMeasure {
  LimitExcess& out;
  double resolution;
  std::size_t chain = 0;
  std::uint32_t joint = 0;

  // `allowance`: rounding of this measure beyond `resolution`.
  void Record(const char* kind, double excess, double& worst, double allowance = 0.0) {
    worst = std::max(worst, excess);
    if (!(excess <= resolution + allowance)) {
      ++out.over;
      if (out.examples.size() < 8)
        out.examples.push_back("chain " + std::to_string(chain) + " joint " +
                               std::to_string(joint) + ": " + kind + " exceeded by " +
                               std::to_string(excess) + " rad");
    }
  }

  // u: the bone's output direction; frame: the limit's parent frame.
  void Hinge(const JointLimit& l, glm::dvec3 u, glm::dquat frame) {
    const glm::dvec3 axis = frame * glm::dvec3(l.axis_ls);
    const glm::dvec3 ref = frame * glm::dvec3(l.reference_ls);
    const glm::dvec3 positive = glm::normalize(glm::cross(axis, ref));
    const double x = glm::dot(u, ref);
    const glm::dvec3 across = u - ref * x;
    const double bend = glm::length(across);
    const double lo = std::atan2(double{l.hinge_min_sin}, double{l.hinge_min_cos});
    const double hi = std::atan2(double{l.hinge_max_sin}, double{l.hinge_max_cos});
    const bool locked = l.hinge_min_cos == l.hinge_max_cos && l.hinge_min_sin == l.hinge_max_sin;
    double width =
        locked ? 0.0 : std::fmod(hi - lo + 4.0 * std::numbers::pi, 2.0 * std::numbers::pi);
    const double side = bend > 0.0 ? glm::dot(across, positive) / bend : 0.0;
    const double angle = std::atan2(side >= 0.0 ? bend : -bend, x);
    double excess = OutsideArc(angle, lo, width);
    // Where the spec's sign is rounding's: a bend of less than 1e-4 (taken as none) or one
    // within 1e-4 of the hinge's axis.
    if (bend < 2e-4 || std::abs(side) < 1e-4)
      excess = std::min(
          {excess, OutsideArc(-angle, lo, width), OutsideArc(std::atan2(0.0, x), lo, width)});
    ++out.hinges;
    Record("hinge", excess, out.hinge);
  }

  void Cone(const JointLimit& l, glm::dvec3 u, glm::dquat frame) {
    const glm::dvec3 axis = frame * glm::dvec3(l.axis_ls);
    const double angle = std::atan2(glm::length(glm::cross(u, axis)), glm::dot(u, axis));
    ++out.cones;
    Record("cone", angle - std::atan2(double{l.cone_sin}, double{l.cone_cos}), out.cone);
  }

  void Twist(const JointLimit& l, glm::dvec3 u, glm::dquat frame, glm::dquat q) {
    const glm::dquat local = glm::conjugate(frame) * q;
    const glm::dvec3 a = glm::conjugate(frame) * u;
    double h = glm::dot(glm::dvec3(local.x, local.y, local.z), a), w = local.w;
    if (w < 0.0) h = -h, w = -w;
    const double length = std::sqrt(h * h + w * w);
    if (length < 2e-3) {
      ++out.undefined_twists;
      return;
    }
    const double angle = 2.0 * std::atan2(h, w);
    const double lo = 2.0 * std::atan2(double{l.twist_min_half_sin}, double{l.twist_min_half_cos});
    const double hi = 2.0 * std::atan2(double{l.twist_max_half_sin}, double{l.twist_max_half_cos});
    ++out.twists;
    // The twist's own rounding grows as the swing nears a half turn (1 / length).
    Record("twist", std::max(lo - angle, angle - hi), out.twist, 4e-6 / length);
  }
};

}  // namespace

LimitExcess MeasureLimitExcess(const ChainSet& set, const std::vector<JointPose>& poses,
                               const std::vector<ChainStatus>& statuses, double resolution) {
  using namespace detail;
  LimitExcess out;
  LimitMeasure m{out, resolution};
  for (std::size_t ci = 0; ci < set.chains.size(); ++ci) {
    const Chain& c = set.chains[ci];
    if ((statuses[ci].flags & CROWDIK_STATUS_INVALID) != 0) continue;
    assert(c.ik_weight == 1.0f);
    const Joint* in = set.joints.data() + c.joint_offset;
    const JointPose* o = poses.data() + c.joint_offset;
    float reach = 0.0f;
    for (std::uint32_t i = 0; i < c.effector; ++i)
      reach = reach + Length3(in[i + 1].position_ws - in[i].position_ws);
    if (statuses[ci].iterations == 0 &&
        !(Length3(c.target_position_ws - in[0].position_ws) > reach)) {
      ++out.unmoved_chains;
      continue;
    }
    m.chain = ci;
    for (std::uint32_t i = 0; i + 1 < c.joint_count && i <= c.effector; ++i) {
      if (in[i].limit == CROWDIK_NO_LIMIT) continue;
      const JointLimit& l = set.limits[in[i].limit];
      if (!(Length3(in[i + 1].position_ws - in[i].position_ws) > kTiny)) continue;
      // ParentFrame, with the solvers' operations on the output positions.
      Quat frame = QuatNormalize(ToQuat(c.root_parent_rotation_ws));
      if (i > 0) {
        const Vec3 bone_in = in[i].position_ws - in[i - 1].position_ws;
        const Quat parent = QuatNormalize(ToQuat(in[i - 1].rotation_ws));
        frame = parent;
        if (Length3(bone_in) > kTiny) {
          const Vec3 input_dir = SafeNormalize(bone_in, Vec3(0.0f));
          const Vec3 d = SafeNormalize(o[i].position_ws - o[i - 1].position_ws, input_dir);
          frame = QuatMul(SwingBetween(input_dir, d), parent);
        }
      }
      m.joint = i;
      const glm::dquat f = Dquat(frame);
      const glm::dvec3 u =
          glm::normalize(glm::dvec3(o[i + 1].position_ws) - glm::dvec3(o[i].position_ws));
      if ((l.type & CROWDIK_LIMIT_HINGE) != 0) m.Hinge(l, u, f);
      if ((l.type & CROWDIK_LIMIT_CONE) != 0) m.Cone(l, u, f);
      if ((l.type & CROWDIK_LIMIT_TWIST) != 0) m.Twist(l, u, f, glm::dquat(o[i].rotation_ws));
    }
  }
  return out;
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
