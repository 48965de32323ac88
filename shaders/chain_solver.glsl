// The stages of the chain solver (docs/ALGORITHM.md), shared by the kernels that solve chains:
// chain_solver.comp (chains read from buffers) and humanoid_solver.comp (chains built from a
// humanoid's pose). Before including this file the includer defines `limit_count` (how many
// limit records there are) and the accessors of the current chain's input joints, i counted
// from the chain's root:
//   vec3 InputPosition(uint i); vec4 RawInputRotation(uint i) (as given, maybe not quite unit);
//   float InputOrientationWeight(uint i); uint LimitIndex(uint i);
//   JointLimit JointLimitOf(uint i) (the record LimitIndex(i) names, when below limit_count);
// and CROWDIK_UNROLL, the attribute of every loop over the chain's joints: `[[unroll]]` where
// the chain's shape is constant (the humanoid kernel, specialised for its rig, and the chain
// kernel's shaped variant), so that every index into the per-joint arrays is a constant; empty
// where it comes from a buffer; and
// CROWDIK_CHAIN_CAPACITY, the most joints a chain of the kernel has (the per-joint arrays'
// size).
// Same stage names and operations as cpu_reference/src/chain_solver.cpp, its twin.

#include "validate.glsl"

// AlignToPole's first bend, as a fraction of the chain's reach.
const float kFirstBend = 0.05;

// The per-chain working set of docs/ALGORITHM.md "Setup" (ChainState in the CPU reference).
Chain chain;
uint n, e;
vec3 root, t;
float reach;
float inner;  // no pose puts the effector nearer the root (when positive)
vec4 target_rotation, root_parent;  // the chain's rotations, normalised once in Setup
bool limited;
bool direction_limits;  // some bone has a hinge or cone limit
bool orientation_pull;  // the orientation target pulls some bone
float bone_length[CROWDIK_CHAIN_CAPACITY];
vec3 input_dir[CROWDIK_CHAIN_CAPACITY];
vec3 dir[CROWDIK_CHAIN_CAPACITY];  // bone directions of the final pose (Rotations)
vec3 p[CROWDIK_CHAIN_CAPACITY];
vec4 q[CROWDIK_CHAIN_CAPACITY];

bool ValidateChain() {
  Chain c = chain;
  if (c.joint_count < 2u) return false;  // above CROWDIK_MAX_JOINTS: refused by the host
  if (c.effector < 1u || c.effector >= c.joint_count) return false;
  if (c.max_iterations > CROWDIK_MAX_ITERATIONS) return false;
  if (!Coordinate(V3(c.target_position_ws)) || !Coordinate(V3(c.pole_direction_ws)) ||
      !Finite(Q4(c.target_rotation_ws)) || !Finite(Q4(c.root_parent_rotation_ws)) ||
      !Finite(c.tolerance) || !(c.tolerance >= 0.0))
    return false;
  if (!Weight(c.orientation_weight) || !Weight(c.pole_weight) || !Weight(c.ik_weight))
    return false;
  if (!Unit(Q4(c.target_rotation_ws)) || !Unit(Q4(c.root_parent_rotation_ws))) return false;
  if (c.pole_weight > 0.0 && !(Length3(V3(c.pole_direction_ws)) > 1e-6)) return false;
  // Every joint is checked (no early exit: a loop leaving early would not unroll).
  bool valid = true;
  CROWDIK_UNROLL for (uint i = 0u; i < c.joint_count; ++i) {
    vec4 rotation = RawInputRotation(i);
    uint limit = LimitIndex(i);
    valid = valid && Coordinate(InputPosition(i)) && Finite(rotation) && Unit(rotation) &&
            Weight(InputOrientationWeight(i)) &&
            (limit == CROWDIK_NO_LIMIT || (limit < limit_count && ValidLimit(JointLimitOf(i))));
  }
  return valid;
}

bool HasDirectionLimit(uint i);

// Every rotation is used normalised (docs/ALGORITHM.md, "Validate").
vec4 InputRotation(uint i) { return QuatNormalize(RawInputRotation(i)); }

void Setup() {
  CROWDIK_UNROLL for (uint i = 0u; i < n - 1u; ++i) {
    precise vec3 bone = InputPosition(i + 1u) - InputPosition(i);
    bone_length[i] = Length3(bone);
    input_dir[i] = SafeNormalize(bone, vec3(0.0));
  }
  precise float sum = 0.0;
  float longest = 0.0;
  CROWDIK_UNROLL for (uint i = 0u; i < e; ++i) {
    sum = sum + bone_length[i];
    longest = Max(longest, bone_length[i]);
  }
  reach = sum;
  precise float others = sum - longest;
  precise float nearest = longest - others;
  inner = nearest;
  direction_limits = false;
  CROWDIK_UNROLL for (uint i = 0u; i < e; ++i) direction_limits = direction_limits || HasDirectionLimit(i);
  orientation_pull = chain.orientation_weight > 0.0;
  CROWDIK_UNROLL for (uint i = 0u; i < n; ++i) {
    p[i] = InputPosition(i);
    q[i] = InputRotation(i);  // read by ParentFrame while iterating, overwritten by Rotations
  }
  target_rotation = QuatNormalize(Q4(chain.target_rotation_ws));
  root_parent = QuatNormalize(Q4(chain.root_parent_rotation_ws));
  root = InputPosition(0u);
  t = V3(chain.target_position_ws);
  limited = false;
}

// The frame a limit of joint i is expressed in: the parent's swing rotation to its bone's
// direction from the placed joints, the one Rotations gives it. `parent` is joint i - 1's
// normalised input rotation.
vec4 ParentFrameOf(uint i, vec4 parent) {
  if (i == 0u) return root_parent;
  if (bone_length[i - 1u] > kTiny) {
    precise vec3 bone = p[i] - p[i - 1u];
    vec3 d = SafeNormalize(bone, input_dir[i - 1u]);
    return QuatMul(SwingBetween(input_dir[i - 1u], d), parent);
  }
  return parent;
}

// While iterating: q holds the normalised input rotations until Rotations (Setup), the same
// values as InputRotation, without normalising again in every iteration.
vec4 ParentFrame(uint i) { return ParentFrameOf(i, i == 0u ? kIdentity : q[i - 1u]); }

vec3 ApplyJointLimitIn(uint i, vec3 u, vec4 frame) {
  JointLimit l = JointLimitOf(i);
  vec3 axis = QuatRotate(frame, V3(l.axis_ls));
  if ((l.type & CROWDIK_LIMIT_HINGE) != 0u) {
    // The bend: the bone's angle from `ref`, positive toward `side`; its plane is left free.
    vec3 ref = QuatRotate(frame, V3(l.reference_ls));
    vec3 positive = Cross3(axis, ref);
    precise float x = Dot3(u, ref);
    precise vec3 across = u - ref * x;
    float bend = Length3(across);
    vec3 side = positive;
    precise float y = 0.0;
    if (bend > 1e-4) {
      precise vec3 square = across - ref * Dot3(across, ref);
      side = SafeNormalize(square, positive);
      y = bend;
      if (Dot3(side, positive) < 0.0) {
        side = -side;
        y = -bend;
      }
    }
    precise float r = sqrt(x * x + y * y);
    if (r <= kTiny) {
      x = l.hinge_min_cos;
      y = l.hinge_min_sin;
      limited = true;
    } else {
      x = x / r;
      y = y / r;
      float mx = l.hinge_min_cos, my = l.hinge_min_sin;
      float Mx = l.hinge_max_cos, My = l.hinge_max_sin;
      bool locked = mx == Mx && my == My;  // equal ends lock the joint
      bool after_min = Cross2(mx, my, x, y) >= 0.0;
      bool before_max = Cross2(x, y, Mx, My) >= 0.0;
      bool inside = !locked && (Cross2(mx, my, Mx, My) >= 0.0 ? (after_min && before_max)
                                                              : (after_min || before_max));
      if (!inside) {
        precise float to_min = mx * x + my * y;
        precise float to_max = Mx * x + My * y;
        bool nearer_min = to_min >= to_max;
        x = nearer_min ? mx : Mx;
        y = nearer_min ? my : My;
        limited = true;
      }
    }
    precise vec3 result = ref * x + side * y;
    return result;
  }
  // Cone. The sine test resolves small cones, whose cosine rounds to 1.
  precise float c = Dot3(u, axis);
  precise vec3 away = u - axis * c;
  precise float sin2 = l.cone_sin * l.cone_sin;
  if (c < l.cone_cos || (l.cone_cos > 0.0 && Dot3(away, away) > sin2)) {
    away = away - axis * Dot3(away, axis);  // across the axis twice: see the CPU reference
    vec3 perp = SafeNormalize(away, AnyPerpendicular(axis));
    limited = true;
    precise vec3 result = axis * l.cone_cos + perp * l.cone_sin;
    return result;
  }
  return u;
}

vec3 ApplyJointLimit(uint i, vec3 u) { return ApplyJointLimitIn(i, u, ParentFrame(i)); }

bool HasDirectionLimit(uint i) {
  uint index = LimitIndex(i);
  return index != CROWDIK_NO_LIMIT &&
         (JointLimitOf(i).type & (CROWDIK_LIMIT_HINGE | CROWDIK_LIMIT_CONE)) != 0u &&
         bone_length[i] > kTiny;
}

void StretchToward(vec3 to_target, float root_distance) {
  precise vec3 toward = to_target / root_distance;
  limited = false;
  CROWDIK_UNROLL for (uint i = 0u; i < e; ++i) {
    vec3 u = toward;
    if (direction_limits && HasDirectionLimit(i)) u = ApplyJointLimit(i, u);
    precise vec3 next = p[i] + u * bone_length[i];
    p[i + 1u] = next;
  }
}

void AlignToPole(float min_bend) {
  precise vec3 axis = t - root;
  float axis_length = Length3(axis);
  if (axis_length <= kTiny) return;
  axis = axis / axis_length;
  vec3 pole = V3(chain.pole_direction_ws);
  precise vec3 side = pole - axis * Dot3(pole, axis);
  float side_length = Length3(side);
  precise float parallel = 1e-6 * Length3(pole);
  if (side_length <= parallel) return;
  side = side / side_length;
  float w = chain.pole_weight;
  CROWDIK_UNROLL for (uint i = 1u; i < e; ++i) {
    precise vec3 offset = p[i] - root;
    float along = Dot3(offset, axis);
    precise vec3 perp = offset - axis * along;
    precise float r = Length3(perp);
    precise vec3 d = r > kTiny ? perp / r : side;
    if (w < 1.0) {
      precise vec3 blend = d * (1.0 - w) + side * w;
      d = SafeNormalize(blend, d);
    } else {
      d = side;
    }
    r = max(r, min_bend);
    precise vec3 placed = root + axis * along + d * r;
    p[i] = placed;
  }
}

void BackwardReach(vec4 orient) {
  p[e] = t;
  vec3 next = t;  // p[i + 1], kept in registers
  CROWDIK_UNROLL for (uint k = 0u; k < e; ++k) {
    uint i = e - 1u - k;  // from the effector's bone back to the root's
    precise vec3 d = SafeNormalize(p[i] - next, -input_dir[i]);
    if (orientation_pull) {
      precise float pull = chain.orientation_weight * InputOrientationWeight(i);
      if (pull > 0.0) {
        vec3 want = -QuatRotate(orient, input_dir[i]);
        precise vec3 blend = d * (1.0 - pull) + want * pull;
        d = SafeNormalize(blend, d);
      }
    }
    precise vec3 placed = next + d * bone_length[i];
    p[i] = placed;
    next = placed;
  }
}

void ForwardReach() {
  p[0] = root;
  limited = false;
  vec3 previous = root;  // p[i], kept in registers
  CROWDIK_UNROLL for (uint i = 0u; i < e; ++i) {
    vec3 u = SafeNormalize(p[i + 1u] - previous, input_dir[i]);
    if (direction_limits && HasDirectionLimit(i)) u = ApplyJointLimit(i, u);
    precise vec3 placed = previous + u * bone_length[i];
    p[i + 1u] = placed;
    previous = placed;
  }
}

bool HasTwistLimit(uint i) {
  return LimitIndex(i) != CROWDIK_NO_LIMIT && (JointLimitOf(i).type & CROWDIK_LIMIT_TWIST) != 0u;
}

// Bounds joint i's twist about its bone (unit direction b) in its parent frame, whatever turned
// it. In Rotations: q[0 .. i) hold output rotations, so the parent's input rotation is read.
void ClampTwist(uint i, vec3 b) {
  JointLimit l = JointLimitOf(i);
  vec4 frame = ParentFrameOf(i, i == 0u ? kIdentity : InputRotation(i - 1u));
  vec4 local = QuatMul(QuatConjugate(frame), q[i]);
  vec3 a = QuatRotate(QuatConjugate(frame), b);
  precise float h = Dot3(local.xyz, a);
  precise float w = local.w;
  if (w < 0.0) {
    h = -h;
    w = -w;
  }
  precise float len = sqrt(h * h + w * w);
  if (!(len > 1e-3)) return;  // a swing near a half turn: no twist to speak of
  h = h / len;
  w = w / len;
  float limit_sin = 0.0, limit_cos = 0.0;
  // The sine resolves small twists, the cosine those near a full turn.
  if (h > l.twist_max_half_sin || (h > 0.0 && w < l.twist_max_half_cos)) {
    limit_sin = l.twist_max_half_sin;
    limit_cos = l.twist_max_half_cos;
  } else if (h < l.twist_min_half_sin || (h < 0.0 && w < l.twist_min_half_cos)) {
    limit_sin = l.twist_min_half_sin;
    limit_cos = l.twist_min_half_cos;
  } else {
    return;
  }
  limited = true;
  precise vec3 to_limit = b * limit_sin;
  precise vec3 back = b * -h;
  q[i] = QuatMul(QuatMul(vec4(to_limit, limit_cos), vec4(back, w)), q[i]);
}

void PullTwist(uint i, vec4 orient) {
  precise float pull = chain.orientation_weight * InputOrientationWeight(i);
  if (!(pull > 0.0) || !(bone_length[i] > kTiny)) return;
  vec3 axis = dir[i];
  vec4 delta = QuatMul(QuatMul(orient, InputRotation(i)), QuatConjugate(q[i]));
  precise vec3 along = axis * Dot3(delta.xyz, axis);
  vec4 twist = QuatNormalize(vec4(along, delta.w));
  if (twist.w < 0.0) twist = -twist;
  twist = QuatNlerp(kIdentity, twist, pull);
  q[i] = QuatMul(twist, q[i]);
}

// The effector's own limit, on the bone after it: the host refuses one on an effector without
// that bone.
void LimitEffector() {
  if (e + 1u >= n || !(bone_length[e] > kTiny) || LimitIndex(e) == CROWDIK_NO_LIMIT) return;
  vec3 b = SafeNormalize(QuatRotate(QuatMul(q[e], QuatConjugate(InputRotation(e))), input_dir[e]),
                         input_dir[e]);
  if (HasDirectionLimit(e)) {
    bool was = limited;
    limited = false;
    vec3 u = ApplyJointLimitIn(e, b, ParentFrameOf(e, InputRotation(e - 1u)));
    if (limited) {
      q[e] = QuatMul(SwingBetween(b, u), q[e]);
      b = u;
    }
    limited = limited || was;
  }
  if (HasTwistLimit(e)) ClampTwist(e, b);
}

void Rotations(vec4 orient) {
  CROWDIK_UNROLL for (uint i = 0u; i < e; ++i) {
    dir[i] = SafeNormalize(p[i + 1u] - p[i], input_dir[i]);
    vec4 swing = bone_length[i] > kTiny ? SwingBetween(input_dir[i], dir[i]) : kIdentity;
    q[i] = QuatMul(swing, InputRotation(i));
    PullTwist(i, orient);
    if (bone_length[i] > kTiny && HasTwistLimit(i)) ClampTwist(i, dir[i]);
  }
  vec4 carried = QuatMul(QuatMul(q[e - 1u], QuatConjugate(InputRotation(e - 1u))),
                         InputRotation(e));
  vec4 target = target_rotation;
  precise float pull = chain.orientation_weight * InputOrientationWeight(e);
  q[e] = pull >= 1.0 ? target : pull > 0.0 ? QuatNlerp(carried, target, pull) : carried;
  LimitEffector();
}

void CarryTail() {
  vec4 move = QuatMul(q[e], QuatConjugate(InputRotation(e)));
  CROWDIK_UNROLL for (uint j = e + 1u; j < n; ++j) {
    precise vec3 offset = InputPosition(j) - InputPosition(e);
    precise vec3 placed = p[e] + QuatRotate(move, offset);
    p[j] = placed;
    q[j] = QuatMul(move, InputRotation(j));
  }
}

void BlendWithInput() {
  float w = chain.ik_weight;
  if (w == 0.0) {
    CROWDIK_UNROLL for (uint i = 0u; i < n; ++i) {
      p[i] = InputPosition(i);
      q[i] = RawInputRotation(i);
    }
    return;
  }
  if (w == 1.0) return;
  precise vec3 position = InputPosition(0u);
  vec4 change = kIdentity;
  CROWDIK_UNROLL for (uint i = 0u; i < n; ++i) {
    // The tail past the effector takes the effector's change: it moves as one body.
    if (i <= e) change = QuatNlerp(kIdentity, QuatMul(q[i], QuatConjugate(InputRotation(i))), w);
    p[i] = position;
    q[i] = QuatMul(change, InputRotation(i));
    if (i + 1u < n) {
      precise vec3 bone = InputPosition(i + 1u) - InputPosition(i);
      position = position + QuatRotate(change, bone);
    }
  }
}

// The solve in three parts, so that a kernel may run the iteration loop over several dispatches
// (chain_solver.comp does, to stay within llvmpipe's loop budget; see layout.h):
// StartChain (Validate, Setup, the reachability test), IterateUntil (the Iterate loop from
// `iterations` on), FinishChain (Rotations, CarryTail, Status, BlendWithInput).
vec4 orient;            // carries the effector's input orientation onto the target
float root_distance;    // root to target
bool outside;           // the target lies outside the shell the effector can reach
uint iterations;        // FABRIK iterations done

// Validates and sets up `chain` (set by the caller, with the accessors pointing at its joints).
// False for an invalid chain, whose p and q are then not written: the caller copies the input.
bool StartChain() {
  n = chain.joint_count;
  e = chain.effector;
  if (!ValidateChain()) return false;
  Setup();
  iterations = 0u;
  precise vec3 to_target = t - root;
  root_distance = Length3(to_target);
  orient = QuatMul(target_rotation, QuatConjugate(InputRotation(e)));
  outside = root_distance > reach || root_distance < inner;
  return true;
}

// Reachability: a target beyond the reach stretches the chain toward it (no iteration).
bool StretchIfBeyondReach() {
  if (!(root_distance > reach)) return false;
  precise vec3 to_target = t - root;
  StretchToward(to_target, root_distance);
  return true;
}

// Iterates from k = iterations up to k = end (exclusive) or the chain's cap. True when the loop
// is over: the target is within tolerance or the cap is reached.
bool IterateUntil(uint end) {
  uint last = min(end, chain.max_iterations);
  for (uint k = iterations; k < last; ++k) {
    if (Length3(p[e] - t) <= chain.tolerance) return true;
    if (chain.pole_weight > 0.0) {
      precise float first_bend = kFirstBend * reach;
      AlignToPole(k == 0u ? first_bend : 0.0);
    }
    BackwardReach(orient);
    ForwardReach();
    iterations = k + 1u;
  }
  return last == chain.max_iterations;
}

// The result: p[0 .. n), q[0 .. n) and the returned status.
ChainStatus FinishChain() {
  Rotations(orient);
  CarryTail();
  float distance = Length3(p[e] - t);
  uint flags = 0u;
  if (distance <= chain.tolerance)
    flags |= CROWDIK_STATUS_REACHED;
  else if (outside)
    flags |= CROWDIK_STATUS_UNREACHABLE;
  if (limited) flags |= CROWDIK_STATUS_LIMITED;
  BlendWithInput();
  return ChainStatus(iterations, flags, distance);
}

// The whole solve in one go (docs/ALGORITHM.md, every step).
ChainStatus SolveChain() {
  if (!StartChain()) return ChainStatus(0u, CROWDIK_STATUS_INVALID, 0.0);
  if (!StretchIfBeyondReach()) IterateUntil(CROWDIK_MAX_ITERATIONS);
  return FinishChain();
}
