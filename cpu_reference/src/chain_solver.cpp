// The CPU reference FABRIK solver (Aristidou & Lasenby 2011), following docs/ALGORITHM.md step
// by step. shaders/chain_solver.comp is the same algorithm with the same stage names; keep the
// two side by side when changing either.
#include <crowdik/chain_solver.h>

#include "fabrik_math.h"
#include "parallel.h"
#include "validate.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace crowdik {

using namespace detail;

namespace {

// AlignToPole's first bend, as a fraction of the chain's reach.
constexpr float kFirstBend = 0.05f;

// The per-chain working set of docs/ALGORITHM.md "Setup". The kernel keeps the same arrays as
// private variables of one invocation.
struct ChainState {
  ChainState(const ChainBatch& b, const Chain& c, const Joint* j)
      : batch(b), chain(c), joint(j), n(c.joint_count), e(c.effector) {}

  const ChainBatch& batch;
  const Chain& chain;
  const Joint* joint;  // joint[0] is the chain's root
  std::uint32_t n, e;
  Vec3 root{}, t{};
  float reach = 0.0f;
  float inner = 0.0f;  // no pose puts the effector nearer the root (when positive)
  bool limited = false;
  bool direction_limits = false;  // some bone has a hinge or cone limit
  bool orientation_pull = false;  // the orientation target pulls some bone
  float bone_length[CROWDIK_MAX_JOINTS];
  Vec3 input_dir[CROWDIK_MAX_JOINTS];
  Vec3 dir[CROWDIK_MAX_JOINTS];  // bone directions of the final pose (Rotations)
  Vec3 p[CROWDIK_MAX_JOINTS];
  Quat q[CROWDIK_MAX_JOINTS];
  Quat q_in[CROWDIK_MAX_JOINTS];          // the input rotations, normalised once in Setup
  Quat target_rotation{}, root_parent{};  // the chain's rotations, normalised once in Setup

  Vec3 InputPosition(std::uint32_t i) const { return joint[i].position_ws; }
  // Every rotation is used normalised (ALGORITHM.md, "Validate"): one accepted as unit within
  // 1e-3 would otherwise scale the bones it turns.
  Quat InputRotation(std::uint32_t i) const { return q_in[i]; }
  const JointLimit* JointLimitOf(std::uint32_t i) const {
    return joint[i].limit == CROWDIK_NO_LIMIT ? nullptr : &batch.limits[joint[i].limit];
  }
};

bool HasDirectionLimit(const ChainState& s, std::uint32_t i) {
  const JointLimit* l = s.JointLimitOf(i);
  return l != nullptr && (l->type & (CROWDIK_LIMIT_HINGE | CROWDIK_LIMIT_CONE)) != 0 &&
         s.bone_length[i] > kTiny;
}

void Setup(ChainState& s) {
  for (std::uint32_t i = 0; i + 1 < s.n; ++i) {
    const Vec3 bone = s.InputPosition(i + 1) - s.InputPosition(i);
    s.bone_length[i] = Length3(bone);
    s.input_dir[i] = SafeNormalize(bone, Vec3(0.0f));
  }
  s.reach = 0.0f;
  float longest = 0.0f;
  for (std::uint32_t i = 0; i < s.e; ++i) {
    s.reach = s.reach + s.bone_length[i];
    longest = Max(longest, s.bone_length[i]);
  }
  s.inner = longest - (s.reach - longest);
  s.direction_limits = false;
  for (std::uint32_t i = 0; i < s.e; ++i)
    s.direction_limits = s.direction_limits || HasDirectionLimit(s, i);
  s.orientation_pull = s.chain.orientation_weight > 0.0f;
  for (std::uint32_t i = 0; i < s.n; ++i) {
    s.p[i] = s.InputPosition(i);
    s.q_in[i] = QuatNormalize(ToQuat(s.joint[i].rotation_ws));
  }
  s.target_rotation = QuatNormalize(ToQuat(s.chain.target_rotation_ws));
  s.root_parent = QuatNormalize(ToQuat(s.chain.root_parent_rotation_ws));
  s.root = s.InputPosition(0);
  s.t = s.chain.target_position_ws;
  s.limited = false;
}

// The frame a limit of joint i is expressed in: the parent's swing rotation to its bone's
// direction from the placed joints, the one Rotations gives it (ALGORITHM.md, "Joint limits").
Quat ParentFrame(const ChainState& s, std::uint32_t i) {
  if (i == 0) return s.root_parent;
  if (s.bone_length[i - 1] > kTiny) {
    const Vec3 d = SafeNormalize(s.p[i] - s.p[i - 1], s.input_dir[i - 1]);
    return QuatMul(SwingBetween(s.input_dir[i - 1], d), s.InputRotation(i - 1));
  }
  return s.InputRotation(i - 1);
}

Vec3 ApplyJointLimit(ChainState& s, std::uint32_t i, Vec3 u) {
  const JointLimit& l = *s.JointLimitOf(i);
  const Quat frame = ParentFrame(s, i);
  const Vec3 axis = QuatRotate(frame, l.axis_ls);
  if ((l.type & CROWDIK_LIMIT_HINGE) != 0) {
    // The bend: the bone's angle from `ref`, positive toward `side`. The plane it bends in is
    // left free (the parent may twist about its bone), so that the chain direction decides it.
    const Vec3 ref = QuatRotate(frame, l.reference_ls);
    const Vec3 positive = Cross3(axis, ref);
    float x = Dot3(u, ref);
    const Vec3 across = u - ref * x;
    const float bend = Length3(across);
    // A bend below 1e-4 is taken as none: its direction would be rounding noise. Otherwise its
    // direction is made exactly perpendicular to ref, so that the result stays unit.
    Vec3 side = positive;
    float y = 0.0f;
    if (bend > 1e-4f) {
      side = SafeNormalize(across - ref * Dot3(across, ref), positive);
      y = bend;
      if (Dot3(side, positive) < 0.0f) {
        side = -side;
        y = -bend;
      }
    }
    const float r = std::sqrt(x * x + y * y);
    if (r <= kTiny) {
      x = l.hinge_min_cos;
      y = l.hinge_min_sin;
      s.limited = true;
    } else {
      x = x / r;
      y = y / r;
      const float mx = l.hinge_min_cos, my = l.hinge_min_sin;
      const float Mx = l.hinge_max_cos, My = l.hinge_max_sin;
      // Equal ends lock the joint (HingeLimit stores a full turn as no hinge at all).
      const bool locked = mx == Mx && my == My;
      const bool after_min = Cross2(mx, my, x, y) >= 0.0f;
      const bool before_max = Cross2(x, y, Mx, My) >= 0.0f;
      const bool inside = !locked && (Cross2(mx, my, Mx, My) >= 0.0f ? (after_min && before_max)
                                                                     : (after_min || before_max));
      if (!inside) {
        const bool nearer_min = mx * x + my * y >= Mx * x + My * y;
        x = nearer_min ? mx : Mx;
        y = nearer_min ? my : My;
        s.limited = true;
      }
    }
    return ref * x + side * y;
  }
  // Cone. The sine test resolves small cones, whose cosine rounds to 1.
  const float c = Dot3(u, axis);
  Vec3 away = u - axis * c;
  if (c < l.cone_cos || (l.cone_cos > 0.0f && Dot3(away, away) > l.cone_sin * l.cone_sin)) {
    // Across the axis twice: for u nearly opposite the axis the first difference is rounding
    // noise that is not perpendicular to it, and the result would not be unit.
    away = away - axis * Dot3(away, axis);
    const Vec3 perp = SafeNormalize(away, AnyPerpendicular(axis));
    s.limited = true;
    return axis * l.cone_cos + perp * l.cone_sin;
  }
  return u;
}

void StretchToward(ChainState& s, Vec3 to_target, float root_distance) {
  const Vec3 toward = to_target / root_distance;
  s.limited = false;
  for (std::uint32_t i = 0; i < s.e; ++i) {
    Vec3 u = toward;
    if (s.direction_limits && HasDirectionLimit(s, i)) u = ApplyJointLimit(s, i, u);
    s.p[i + 1] = s.p[i] + u * s.bone_length[i];
  }
}

void AlignToPole(ChainState& s, float min_bend) {
  Vec3 axis = s.t - s.root;
  const float axis_length = Length3(axis);
  if (axis_length <= kTiny) return;
  axis = axis / axis_length;
  const Vec3 pole = s.chain.pole_direction_ws;
  Vec3 side = pole - axis * Dot3(pole, axis);
  const float side_length = Length3(side);
  if (side_length <= 1e-6f * Length3(pole)) return;
  side = side / side_length;
  const float w = s.chain.pole_weight;
  for (std::uint32_t i = 1; i < s.e; ++i) {
    const Vec3 offset = s.p[i] - s.root;
    const float along = Dot3(offset, axis);
    const Vec3 perp = offset - axis * along;
    float r = Length3(perp);
    Vec3 dir = r > kTiny ? perp / r : side;
    if (w < 1.0f)
      dir = SafeNormalize(dir * (1.0f - w) + side * w, dir);
    else
      dir = side;
    r = std::max(r, min_bend);
    s.p[i] = s.root + axis * along + dir * r;
  }
}

void BackwardReach(ChainState& s, Quat orient) {
  s.p[s.e] = s.t;
  Vec3 next = s.t;  // p[i + 1]
  for (std::uint32_t i = s.e; i-- > 0;) {
    Vec3 dir = SafeNormalize(s.p[i] - next, -s.input_dir[i]);
    if (s.orientation_pull) {
      const float pull = s.chain.orientation_weight * s.joint[i].orientation_weight;
      if (pull > 0.0f) {
        const Vec3 want = -QuatRotate(orient, s.input_dir[i]);
        dir = SafeNormalize(dir * (1.0f - pull) + want * pull, dir);
      }
    }
    const Vec3 placed = next + dir * s.bone_length[i];
    s.p[i] = placed;
    next = placed;
  }
}

void ForwardReach(ChainState& s) {
  s.p[0] = s.root;
  s.limited = false;
  Vec3 previous = s.root;  // p[i]
  for (std::uint32_t i = 0; i < s.e; ++i) {
    Vec3 u = SafeNormalize(s.p[i + 1] - previous, s.input_dir[i]);
    if (s.direction_limits && HasDirectionLimit(s, i)) u = ApplyJointLimit(s, i, u);
    const Vec3 placed = previous + u * s.bone_length[i];
    s.p[i + 1] = placed;
    previous = placed;
  }
}

bool HasTwistLimit(const ChainState& s, std::uint32_t i) {
  const JointLimit* l = s.JointLimitOf(i);
  return l != nullptr && (l->type & CROWDIK_LIMIT_TWIST) != 0;
}

// Bounds joint i's twist about its bone (unit direction b) in its parent frame, whatever
// turned it (ALGORITHM.md, "Rotations").
void ClampTwist(ChainState& s, std::uint32_t i, Vec3 b) {
  const JointLimit& l = *s.JointLimitOf(i);
  const Quat frame = ParentFrame(s, i);
  const Quat local = QuatMul(QuatConjugate(frame), s.q[i]);
  const Vec3 a = QuatRotate(QuatConjugate(frame), b);
  float h = Dot3(Xyz(local), a);
  float w = local.w;
  if (w < 0.0f) {
    h = -h;
    w = -w;
  }
  const float len = std::sqrt(h * h + w * w);
  if (!(len > 1e-3f)) return;  // a swing near a half turn: no twist to speak of
  h = h / len;
  w = w / len;
  float limit_sin = 0.0f, limit_cos = 0.0f;
  // The sine resolves small twists, the cosine those near a full turn.
  if (h > l.twist_max_half_sin || (h > 0.0f && w < l.twist_max_half_cos)) {
    limit_sin = l.twist_max_half_sin;
    limit_cos = l.twist_max_half_cos;
  } else if (h < l.twist_min_half_sin || (h < 0.0f && w < l.twist_min_half_cos)) {
    limit_sin = l.twist_min_half_sin;
    limit_cos = l.twist_min_half_cos;
  } else {
    return;
  }
  s.limited = true;
  s.q[i] = QuatMul(QuatMul(Quat(b * limit_sin, limit_cos), Quat(b * -h, w)), s.q[i]);
}

void PullTwist(ChainState& s, std::uint32_t i, Quat orient) {
  const float pull = s.chain.orientation_weight * s.joint[i].orientation_weight;
  if (!(pull > 0.0f) || !(s.bone_length[i] > kTiny)) return;
  const Vec3 axis = s.dir[i];
  const Quat delta = QuatMul(QuatMul(orient, s.InputRotation(i)), QuatConjugate(s.q[i]));
  Quat twist = QuatNormalize(Quat(axis * Dot3(Xyz(delta), axis), delta.w));
  if (twist.w < 0.0f) twist = -twist;
  twist = QuatNlerp(kIdentity, twist, pull);
  s.q[i] = QuatMul(twist, s.q[i]);
}

// The effector's own limit, on the bone after it (ALGORITHM.md, "Rotations"): ValidateBatch
// refuses one on an effector without that bone.
void LimitEffector(ChainState& s) {
  const std::uint32_t e = s.e;
  if (e + 1 >= s.n || !(s.bone_length[e] > kTiny) || s.JointLimitOf(e) == nullptr) return;
  Vec3 b =
      SafeNormalize(QuatRotate(QuatMul(s.q[e], QuatConjugate(s.InputRotation(e))), s.input_dir[e]),
                    s.input_dir[e]);
  if (HasDirectionLimit(s, e)) {
    const bool was = s.limited;
    s.limited = false;
    const Vec3 u = ApplyJointLimit(s, e, b);
    if (s.limited) {
      s.q[e] = QuatMul(SwingBetween(b, u), s.q[e]);
      b = u;
    }
    s.limited = s.limited || was;
  }
  if (HasTwistLimit(s, e)) ClampTwist(s, e, b);
}

void Rotations(ChainState& s, Quat orient) {
  for (std::uint32_t i = 0; i < s.e; ++i) {
    s.dir[i] = SafeNormalize(s.p[i + 1] - s.p[i], s.input_dir[i]);
    const Quat swing =
        s.bone_length[i] > kTiny ? SwingBetween(s.input_dir[i], s.dir[i]) : kIdentity;
    s.q[i] = QuatMul(swing, s.InputRotation(i));
    PullTwist(s, i, orient);
    if (s.bone_length[i] > kTiny && HasTwistLimit(s, i)) ClampTwist(s, i, s.dir[i]);
  }
  const std::uint32_t e = s.e;
  const Quat carried =
      QuatMul(QuatMul(s.q[e - 1], QuatConjugate(s.InputRotation(e - 1))), s.InputRotation(e));
  const Quat target = s.target_rotation;
  const float pull = s.chain.orientation_weight * s.joint[e].orientation_weight;
  s.q[e] = pull >= 1.0f ? target : pull > 0.0f ? QuatNlerp(carried, target, pull) : carried;
  LimitEffector(s);
}

void CarryTail(ChainState& s) {
  const std::uint32_t e = s.e;
  const Quat move = QuatMul(s.q[e], QuatConjugate(s.InputRotation(e)));
  for (std::uint32_t j = e + 1; j < s.n; ++j) {
    s.p[j] = s.p[e] + QuatRotate(move, s.InputPosition(j) - s.InputPosition(e));
    s.q[j] = QuatMul(move, s.InputRotation(j));
  }
}

void BlendWithInput(const ChainState& s, JointPose* out) {
  const float w = s.chain.ik_weight;
  if (w == 0.0f) {
    for (std::uint32_t i = 0; i < s.n; ++i)
      out[i] = {s.joint[i].position_ws, s.joint[i].rotation_ws};
    return;
  }
  if (w == 1.0f) {
    for (std::uint32_t i = 0; i < s.n; ++i) out[i] = {s.p[i], ToGlm(s.q[i])};
    return;
  }
  Vec3 position = s.InputPosition(0);
  Quat change = kIdentity;
  for (std::uint32_t i = 0; i < s.n; ++i) {
    // The tail past the effector takes the effector's change: it moves as one body.
    if (i <= s.e)
      change = QuatNlerp(kIdentity, QuatMul(s.q[i], QuatConjugate(s.InputRotation(i))), w);
    out[i] = {position, ToGlm(QuatMul(change, s.InputRotation(i)))};
    if (i + 1 < s.n)
      position = position + QuatRotate(change, s.InputPosition(i + 1) - s.InputPosition(i));
  }
}

void SolveChain(const ChainBatch& batch, const ChainOutput& output, std::uint32_t index) {
  const Chain& chain = batch.chains[index];
  ChainStatus& status = output.statuses[index];
  JointPose* out = output.poses.data() + chain.joint_offset;
  const Joint* joint = batch.joints.data() + chain.joint_offset;
  if (!ValidateChain(batch, index)) {
    for (std::uint32_t i = 0; i < chain.joint_count; ++i)
      out[i] = {joint[i].position_ws, joint[i].rotation_ws};
    status = {0u, CROWDIK_STATUS_INVALID, 0.0f};
    return;
  }
  ChainState s(batch, chain, joint);
  Setup(s);
  std::uint32_t flags = 0u;
  std::uint32_t iterations = 0u;
  const Vec3 to_target = s.t - s.root;
  const float root_distance = Length3(to_target);
  const Quat orient = QuatMul(s.target_rotation, QuatConjugate(s.InputRotation(s.e)));
  const bool outside = root_distance > s.reach || root_distance < s.inner;
  if (root_distance > s.reach) {
    StretchToward(s, to_target, root_distance);
  } else {
    for (std::uint32_t k = 0; k < chain.max_iterations; ++k) {
      if (Length3(s.p[s.e] - s.t) <= chain.tolerance) break;
      // The first alignment unfolds a (nearly) straight chain: see ALGORITHM.md, AlignToPole.
      if (chain.pole_weight > 0.0f) AlignToPole(s, k == 0 ? kFirstBend * s.reach : 0.0f);
      BackwardReach(s, orient);
      ForwardReach(s);
      iterations = k + 1;
    }
  }
  Rotations(s, orient);
  CarryTail(s);
  const float distance = Length3(s.p[s.e] - s.t);
  if (distance <= chain.tolerance)
    flags |= CROWDIK_STATUS_REACHED;
  else if (outside)
    flags |= CROWDIK_STATUS_UNREACHABLE;
  if (s.limited) flags |= CROWDIK_STATUS_LIMITED;
  status = {iterations, flags, distance};
  BlendWithInput(s, out);
}

}  // namespace

bool ValidateChain(const ChainBatch& batch, std::uint32_t index) {
  const Chain& c = batch.chains[index];
  if (c.joint_count < 2) return false;  // above CROWDIK_MAX_JOINTS: refused by ValidateBatch
  if (c.effector < 1 || c.effector >= c.joint_count) return false;
  if (c.max_iterations > CROWDIK_MAX_ITERATIONS) return false;
  if (!Coordinate(c.target_position_ws) || !Coordinate(c.pole_direction_ws) ||
      !Finite(c.target_rotation_ws) || !Finite(c.root_parent_rotation_ws) || !Finite(c.tolerance) ||
      !(c.tolerance >= 0.0f))
    return false;
  if (!Weight(c.orientation_weight) || !Weight(c.pole_weight) || !Weight(c.ik_weight)) return false;
  if (!Unit(c.target_rotation_ws) || !Unit(c.root_parent_rotation_ws)) return false;
  if (c.pole_weight > 0.0f && !(Length3(c.pole_direction_ws) > 1e-6f)) return false;
  for (std::uint32_t i = 0; i < c.joint_count; ++i) {
    const Joint& j = batch.joints[c.joint_offset + i];
    if (!Coordinate(j.position_ws) || !Finite(j.rotation_ws) || !Unit(j.rotation_ws) ||
        !Weight(j.orientation_weight))
      return false;
    if (j.limit != CROWDIK_NO_LIMIT &&
        (j.limit >= batch.limits.size() || !ValidLimit(batch.limits[j.limit])))
      return false;
  }
  return true;
}

namespace cpu {

void SolveChains(const ChainBatch& batch, const ChainOutput& output, std::size_t first,
                 std::size_t count) {
  assert(!ValidateBatch(batch, output));
  for (std::size_t c = first; c < first + count; ++c)
    SolveChain(batch, output, static_cast<std::uint32_t>(c));
}

Error Solve(const ChainBatch& batch, const ChainOutput& output, unsigned thread_count) {
  if (Error error = ValidateBatch(batch, output)) return error;
  ParallelFor(batch.chains.size(), thread_count, [&](std::size_t first, std::size_t count) {
    SolveChains(batch, output, first, count);
  });
  return {};
}

}  // namespace cpu

}  // namespace crowdik
