// The full-body humanoid solve of the CPU reference, following docs/ALGORITHM.md "Humanoids"
// step by step: AnimatedPose, GroundFeet, DropPelvis, ClampStep, SoftenReach, the legs, PullSubBase
// and the spine, CarryUnsolved, the arms, CarryUnsolved again. Every chain is solved by the chain
// solver (chain_solver.cpp). shaders/humanoid_solver.comp is the same, operation for operation.
// Grounding after FinalIK's Grounder and Unreal's Foot Placement: feet to the ground with the
// animation's lift kept, the pelvis following the feet, offsets speed-limited.
#include <crowdik/humanoid_solver.h>

#include "animated_pose.h"
#include "fabrik_math.h"
#include "parallel.h"
#include "terrain.h"
#include "validate.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <new>

namespace crowdik {

using namespace detail;

namespace {

bool FiniteUnit(glm::quat q) { return Finite(q) && Unit(q); }

// One humanoid's working set: its pose as the stages move it.
struct Body {
  const HumanoidBatch& batch;
  const Rig& rig;
  const RigInfo& info;
  const TerrainGrid grid;
  const Humanoid& h;
  const glm::quat* local;        // rig.joints.size()
  const HumanoidTarget* target;  // rig.chains.size()
  const GroundState& state_in;
  GroundState state_out{};
  std::uint32_t flags = 0;
  Vec3 p[CROWDIK_MAX_RIG_JOINTS];
  Quat q[CROWDIK_MAX_RIG_JOINTS];
  Vec3 leg_target[CROWDIK_MAX_LEGS];
  Quat leg_rotation[CROWDIK_MAX_LEGS];
  float leg_lift[CROWDIK_MAX_LEGS] = {};  // GroundFeet's lift: 0 for a planted foot

  Body(const HumanoidBatch& b, std::size_t index)
      : batch(b),
        rig(*b.rig),
        info(b.rig->info),
        grid(b.terrain->Grid()),
        h(b.humanoids[index]),
        local(b.locals.data() + index * b.rig->joints.size()),
        target(b.targets.data() + index * b.rig->chains.size()),
        state_in(b.states[index]) {}

  // Rotations are used normalised (ALGORITHM.md, "AnimatedPose", and AnimatedPose below):
  // validation accepts |q|^2 within 1e-3 of 1, and an unnormalised rotation would scale the
  // offsets it turns.
  Quat Local(std::uint32_t j) const { return QuatNormalize(ToQuat(local[j])); }
  Quat RootRotation() const { return QuatNormalize(ToQuat(h.root_rotation_ws)); }
};

bool ValidateHumanoid(const Body& s) {
  const Humanoid& h = s.h;
  if (!Coordinate(h.root_position_ws) || !FiniteUnit(h.root_rotation_ws)) return false;
  if (!Finite(h.scale) || !(h.scale > 0.0f) || h.scale > 1e3f) return false;
  if (!Weight(h.ground_weight)) return false;
  for (std::uint32_t leg = 0; leg < s.info.leg_count; ++leg)
    if (!Finite(h.floor_y[leg]) || std::abs(h.floor_y[leg]) > 1e9f) return false;
  if (!Finite(h.dt) || h.dt < 0.0f || h.dt > 1.0f) return false;
  for (std::uint32_t j = 0; j < s.info.joint_count; ++j)
    if (!FiniteUnit(s.local[j])) return false;
  for (std::uint32_t c = 0; c < s.info.chain_count; ++c) {
    const HumanoidTarget& t = s.target[c];
    if (!Coordinate(t.position_ws) || !Weight(t.weight) || !FiniteUnit(t.rotation_ws) ||
        !Weight(t.rotation_weight))
      return false;
  }
  if (!Finite(s.state_in.pelvis_offset) || std::abs(s.state_in.pelvis_offset) > 1e6f) return false;
  for (float o : s.state_in.foot_offset)
    if (!Finite(o) || std::abs(o) > 1e6f) return false;
  for (std::uint32_t leg = 0; leg < CROWDIK_MAX_LEGS; ++leg) {
    const float x = s.state_in.foot_tilt_x[leg], z = s.state_in.foot_tilt_z[leg];
    if (!(x * x + z * z <= 1.0f)) return false;
  }
  return true;
}

void AnimatedPose(Body& s) { detail::AnimatedPose(s.rig, s.h, s.local, s.p, s.q); }

}  // namespace

namespace {

float Height(Body& s, float x, float z) {
  const Cell c = TerrainCell(s.grid, s.batch.terrain->heights, x, z);
  if (c.outside) s.flags |= CROWDIK_HUMANOID_OFF_TERRAIN;
  return CellHeight(s.grid, c);
}

// The speed limit on an offset between frames (none on the first frame, dt == 0).
float LimitChange(const Body& s, float offset, float previous) {
  if (!(s.h.dt > 0.0f)) return offset;
  const float step = s.info.max_offset_speed * s.h.scale * s.h.dt;
  return Min(Max(offset, previous - step), previous + step);
}

// The speed limit on a sole's tilt between frames: its (x, z) moves at most max_tilt_speed * dt
// toward the wanted normal's. Returns the normal the sole takes and keeps its tilt in the new
// state; `held` tells whether the limit changed it.
Vec3 LimitTilt(Body& s, std::uint32_t leg, Vec3 normal, bool& held) {
  held = false;
  if (s.h.dt > 0.0f) {
    const float step = s.info.max_tilt_speed * s.h.dt;
    const float px = s.state_in.foot_tilt_x[leg], pz = s.state_in.foot_tilt_z[leg];
    const float dx = normal.x - px, dz = normal.z - pz;
    const float len = std::sqrt(dx * dx + dz * dz);
    if (len > step) {
      const float k = step / len;
      const float nx = px + dx * k, nz = pz + dz * k;
      normal = Vec3(nx, std::sqrt(Max(1.0f - (nx * nx + nz * nz), 0.0f)), nz);
      held = true;
    }
  }
  s.state_out.foot_tilt_x[leg] = normal.x;
  s.state_out.foot_tilt_z[leg] = normal.z;
  return normal;
}

void GroundFeet(Body& s) {
  const Vec3 up(0.0f, 1.0f, 0.0f);
  for (std::uint32_t leg = 0; leg < s.info.leg_count; ++leg) {
    const RigChain& chain = s.rig.chains[leg];
    const Vec3 t = s.target[leg].position_ws;
    const Quat foot = s.q[chain.joint[chain.effector]];
    const Vec3 heel_ls = chain.heel_ls * s.h.scale;
    const Vec3 toe_ls = chain.toe_ls * s.h.scale;
    // The animation's lift: its lowest sole point above the floor it was made on.
    const Vec3 heel_animated = QuatRotate(foot, heel_ls);
    const Vec3 toe_animated = QuatRotate(foot, toe_ls);
    // A foot within 1 mm of its floor is planted: rounding must not make it "lifted".
    float lift = (t.y - s.h.floor_y[leg]) + Min(heel_animated.y, toe_animated.y);
    if (!(lift > 1e-3f * s.h.scale)) lift = 0.0f;
    // The sole turns toward the ground it stands on, at most max_ankle_angle from up: the
    // flattest of the ground under heel, ankle and toe (a foot at a step edge stands on a tread,
    // not on the riser between).
    const std::span<const float> heights = s.batch.terrain->heights;
    Vec3 normal = CellNormal(s.grid, TerrainCell(s.grid, heights, t.x, t.z));
    const Vec3 under_heel = CellNormal(
        s.grid, TerrainCell(s.grid, heights, t.x + heel_animated.x, t.z + heel_animated.z));
    const Vec3 under_toe = CellNormal(
        s.grid, TerrainCell(s.grid, heights, t.x + toe_animated.x, t.z + toe_animated.z));
    if (under_heel.y > normal.y) normal = under_heel;
    if (under_toe.y > normal.y) normal = under_toe;
    if (normal.y < s.info.max_ankle_cos) {
      const Vec3 across = SafeNormalize(Vec3(normal.x, 0.0f, normal.z), Vec3(1.0f, 0.0f, 0.0f));
      normal = Vec3(across.x * s.info.max_ankle_sin, s.info.max_ankle_cos,
                    across.z * s.info.max_ankle_sin);
    }
    // A lifted foot tilts less the higher it is: over a kink in the ground, the flattest normal
    // would turn a swinging foot at once.
    if (lift > 0.0f) {
      const float tilt = Max(1.0f - lift / (s.info.tilt_fade_height * s.h.scale), 0.0f);
      // Written per component, the x and z without an added 0: 0 + (-0) would turn the sign of
      // a level ground's -0, and a kernel compiler may fold the addition away (the new ground
      // state keeps these bits).
      normal = SafeNormalize(
          Vec3(normal.x * tilt, 1.0f + (normal.y - 1.0f) * tilt, normal.z * tilt), up);
    }
    bool tilt_held = false;
    normal = LimitTilt(s, leg, normal, tilt_held);
    const Quat grounded = QuatMul(SwingBetween(up, normal), foot);
    // The ankle as low as it can be with neither sole point below the ground, plus the lift.
    const Vec3 heel = QuatRotate(grounded, heel_ls);
    const Vec3 toe = QuatRotate(grounded, toe_ls);
    const float on_heel = Height(s, t.x + heel.x, t.z + heel.z) - heel.y;
    const float on_toe = Height(s, t.x + toe.x, t.z + toe.z) - toe.y;
    float offset = Max(on_heel, on_toe) + lift - t.y;
    // Every foot is slowed: a planted one whose ground jumped or turned, and a lifted one held
    // below its ground, are flagged until they are there.
    const float limited = LimitChange(s, offset, s.state_in.foot_offset[leg]);
    if ((lift == 0.0f && (limited != offset || tilt_held)) || limited < offset - lift)
      s.flags |= CROWDIK_HUMANOID_FOOT_OFF_GROUND;
    offset = limited;
    s.state_out.foot_offset[leg] = offset;
    s.leg_target[leg] = Vec3(t.x, t.y + offset, t.z);
    s.leg_rotation[leg] = grounded;
    s.leg_lift[leg] = lift;
  }
}

// The sum of the chain's bone lengths up to its effector, in the body's pose.
float Reach(const Body& s, const RigChain& chain) {
  float reach = 0.0f;
  for (std::uint32_t k = 0; k < chain.effector; ++k)
    reach = reach + Length3(s.p[chain.joint[k + 1]] - s.p[chain.joint[k]]);
  return reach;
}

// A vote keeps its leg half a percent inside soft_reach, so that rounding never softens it.
constexpr float kVoteReach = 0.995f;

// How high a leg would put the pelvis: a lifted foot as high as its leg still reaches its target
// (inside soft_reach), a planted one where its leg is as extended as the animation has it, or
// lower where that does not reach.
float PelvisVote(const Body& s, std::uint32_t leg) {
  const float offset = s.state_out.foot_offset[leg];
  const RigChain& chain = s.rig.chains[leg];
  const Vec3 to = s.target[leg].position_ws - s.p[chain.joint[0]];
  const float reach = kVoteReach * (s.info.soft_reach * Reach(s, chain));
  const float across = to.x * to.x + to.z * to.z;
  const float room = to.y + std::sqrt(Max(reach * reach - across, 0.0f));
  return offset + (s.leg_lift[leg] == 0.0f ? Min(room, 0.0f) : room);
}

void DropPelvis(Body& s) {
  // A rig without legs: 0.
  float drop = 0.0f, lowest = 0.0f;
  bool planted = s.info.leg_count == 0;
  for (std::uint32_t leg = 0; leg < s.info.leg_count; ++leg) {
    const float vote = PelvisVote(s, leg), offset = s.state_out.foot_offset[leg];
    drop = leg == 0 ? vote : Min(drop, vote);
    lowest = leg == 0 ? offset : Min(lowest, offset);
    planted = planted || s.leg_lift[leg] == 0.0f;
  }
  // With no foot planted (a run's flight) the pelvis follows the lower foot.
  if (!planted) drop = lowest;
  drop = Min(Max(drop, -(s.info.max_pelvis_drop * s.h.scale)), s.info.max_step * s.h.scale) *
         s.h.ground_weight;
  // Rising at half the speed limit: the hips climb a step over its single support, not at
  // once (a stance leg straightened in a few frames swings its knee by centimetres a frame).
  const float previous = s.state_in.pelvis_offset;
  drop = LimitChange(s, drop, previous);
  if (s.h.dt > 0.0f)
    drop = Min(drop, previous + 0.5f * (s.info.max_offset_speed * s.h.scale * s.h.dt));
  s.state_out.pelvis_offset = drop;
  for (std::uint32_t j = 0; j < s.info.joint_count; ++j) s.p[j].y = s.p[j].y + drop;
}

void ClampStep(Body& s) {
  const float bound = s.state_out.pelvis_offset + s.info.max_step * s.h.scale;
  for (std::uint32_t leg = 0; leg < s.info.leg_count; ++leg) {
    if (!(s.state_out.foot_offset[leg] > bound)) continue;
    s.flags |= CROWDIK_HUMANOID_STEP_TOO_HIGH;
    s.state_out.foot_offset[leg] = bound;
    s.leg_target[leg].y = s.target[leg].position_ws.y + bound;
  }
}

void SoftenReach(Body& s) {
  for (std::uint32_t leg = 0; leg < s.info.leg_count; ++leg) {
    const RigChain& chain = s.rig.chains[leg];
    const Vec3 hip = s.p[chain.joint[0]];
    const float reach = Reach(s, chain);
    const float start = s.info.soft_reach * reach;
    const Vec3 to = s.leg_target[leg] - hip;
    const float d = Length3(to);
    if (!(d > start) || !(start < reach)) continue;
    const float w = reach - start, u = d - start;
    const float soft = reach - w * w / (w + u);
    s.leg_target[leg] = hip + to * (soft / d);
    s.flags |= CROWDIK_HUMANOID_FOOT_UNREACHED;
  }
}

// Solves rig chain c of the body toward a target with the chain solver, and writes the
// result back into the body's pose.
ChainStatus SolveRigChain(Body& s, std::uint32_t c, Vec3 target, Quat rotation,
                          float orientation_weight, float ik_weight) {
  const RigChain& rc = s.rig.chains[c];
  // A chain with IK weight 0 keeps its pose: it is not solved (so not flagged either).
  if (!(ik_weight > 0.0f)) return {0u, 0u, Length3(s.p[rc.joint[rc.effector]] - target)};
  // The chain's joints in storage left uninitialised, so that only the rig chain's joints are
  // written: an array of Joint would first write every slot's defaults, on every chain solved.
  // The byte array's storage holds the Joint array implicitly (Joint is an aggregate).
  alignas(Joint) std::byte joint_storage[CROWDIK_MAX_RIG_CHAIN_JOINTS * sizeof(Joint)];
  Joint* const joints = std::launder(reinterpret_cast<Joint*>(joint_storage));
  for (std::uint32_t k = 0; k < rc.joint_count; ++k)
    joints[k] = {s.p[rc.joint[k]], ToGlm(s.q[rc.joint[k]]), k == rc.effector ? 1.0f : 0.0f,
                 rc.limit[k]};
  Chain chain{};
  chain.joint_count = rc.joint_count;
  chain.effector = rc.effector;
  chain.max_iterations = rc.max_iterations;
  chain.target_position_ws = target;
  chain.tolerance = rc.tolerance * s.h.scale;
  chain.target_rotation_ws = ToGlm(rotation);
  chain.orientation_weight = orientation_weight;
  chain.pole_direction_ws = QuatRotate(s.RootRotation(), rc.pole_ms);
  chain.pole_weight = rc.pole_weight;
  chain.root_parent_rotation_ws = ToGlm(s.q[s.rig.joints[rc.joint[0]].parent]);
  chain.ik_weight = ik_weight;
  JointPose poses[CROWDIK_MAX_RIG_CHAIN_JOINTS];
  ChainStatus status{};
  const ChainBatch batch{{&chain, 1}, {joints, rc.joint_count}, s.rig.limits};
  cpu::SolveChains(batch, {{poses, rc.joint_count}, {&status, 1}}, 0, 1);
  if ((status.flags & CROWDIK_STATUS_INVALID) == 0)
    for (std::uint32_t k = 0; k < rc.joint_count; ++k) {
      s.p[rc.joint[k]] = poses[k].position_ws;
      s.q[rc.joint[k]] = ToQuat(poses[k].rotation_ws);
    }
  return status;
}

// FootOnGround: a planted leg's sole, after its solve, within 1 mm (at scale 1) of the ground.
void FootOnGround(Body& s, std::uint32_t leg) {
  if (s.leg_lift[leg] != 0.0f) return;
  const RigChain& chain = s.rig.chains[leg];
  const std::uint32_t foot = chain.joint[chain.effector];
  const Vec3 heel = s.p[foot] + QuatRotate(s.q[foot], chain.heel_ls * s.h.scale);
  const Vec3 toe = s.p[foot] + QuatRotate(s.q[foot], chain.toe_ls * s.h.scale);
  const float gap = Min(heel.y - Height(s, heel.x, heel.z), toe.y - Height(s, toe.x, toe.z));
  if (!(std::abs(gap) <= 1e-3f * s.h.scale)) s.flags |= CROWDIK_HUMANOID_FOOT_OFF_GROUND;
}

// The sub-base target: the weighted centroid of where the trunk has it (weight 1) and where
// each arm asks for it (its own weight), an arm asking for the shortfall of its reach.
Vec3 PullSubBase(const Body& s) {
  const Vec3 base = s.p[s.info.sub_base];
  Vec3 pull(0.0f);
  float total = 1.0f;
  for (std::uint32_t c = 0; c < s.info.chain_count; ++c) {
    const RigChain& rc = s.rig.chains[c];
    const float w = rc.weight * s.target[c].weight;
    if (rc.role != CROWDIK_ROLE_ARM || !(w > 0.0f)) continue;
    const float reach = Reach(s, rc);
    const Vec3 to_target = Vec3(s.target[c].position_ws) - s.p[rc.joint[0]];
    const float distance = Length3(to_target);
    if (distance > reach && distance > kTiny)
      pull = pull + to_target * ((distance - reach) / distance * w);
    total = total + w;
  }
  return base + pull / total;
}

// Forward kinematics from the animation for the joints whose chain is not solved yet (none,
// or an arm's while `arms_solved` is false), in rig order so that parents come first.
void CarryUnsolved(Body& s, bool arms_solved) {
  for (std::uint32_t j = 1; j < s.info.joint_count; ++j) {
    const RigJoint& joint = s.rig.joints[j];
    if (joint.chain != CROWDIK_NO_CHAIN &&
        (arms_solved || s.rig.chains[joint.chain].role != CROWDIK_ROLE_ARM))
      continue;
    s.q[j] = QuatMul(s.q[joint.parent], s.Local(j));
    s.p[j] = s.p[joint.parent] + QuatRotate(s.q[joint.parent], joint.offset_ls * s.h.scale);
  }
}

void SolveHumanoid(const HumanoidBatch& batch, const HumanoidOutput& output, std::size_t index) {
  Body s(batch, index);
  const std::uint32_t joints = s.info.joint_count, chains = s.info.chain_count;
  JointPose* poses = output.poses.data() + index * joints;
  ChainStatus* chain_status = output.chain_statuses.data() + index * chains;
  HumanoidStatus& status = output.statuses[index];
  if (!ValidateHumanoid(s)) {
    for (std::uint32_t j = 0; j < joints; ++j) poses[j] = {glm::vec3(0.0f), glm::quat(1, 0, 0, 0)};
    for (std::uint32_t c = 0; c < chains; ++c) chain_status[c] = {0u, CROWDIK_STATUS_INVALID, 0.0f};
    status = {CROWDIK_HUMANOID_INVALID, s.state_in};
    return;
  }
  AnimatedPose(s);
  GroundFeet(s);
  DropPelvis(s);
  ClampStep(s);
  SoftenReach(s);
  // The chains in rig order: legs, spine, arms (whose roots the spine moved: carried first).
  bool arms_carried = false;
  for (std::uint32_t c = 0; c < chains; ++c) {
    const std::uint32_t role = s.rig.chains[c].role;
    if (role == CROWDIK_ROLE_ARM && !arms_carried) {
      CarryUnsolved(s, false);
      arms_carried = true;
    }
    const HumanoidTarget& target = s.target[c];
    Vec3 position = target.position_ws;
    Quat rotation = QuatNormalize(ToQuat(target.rotation_ws));
    float orientation_weight = target.rotation_weight;
    float ik_weight = target.weight;
    if (role == CROWDIK_ROLE_LEG) {
      position = s.leg_target[c];
      rotation = s.leg_rotation[c];
      orientation_weight = 1.0f;
    } else if (role == CROWDIK_ROLE_SPINE) {
      position = PullSubBase(s);
      rotation = kIdentity;
      orientation_weight = 0.0f;
      ik_weight = 1.0f;
    }
    chain_status[c] = SolveRigChain(s, c, position, rotation, orientation_weight, ik_weight);
    if (role == CROWDIK_ROLE_LEG && ik_weight > 0.0f) {
      if ((chain_status[c].flags & CROWDIK_STATUS_REACHED) == 0)
        s.flags |= CROWDIK_HUMANOID_FOOT_UNREACHED;
      FootOnGround(s, c);
    }
  }
  CarryUnsolved(s, true);
  for (std::uint32_t j = 0; j < joints; ++j) poses[j] = {s.p[j], ToGlm(s.q[j])};
  status = {s.flags, s.state_out};
}

}  // namespace

namespace cpu {

Error SolveHumanoids(const HumanoidBatch& batch, const HumanoidOutput& output,
                     unsigned thread_count) {
  if (Error error = ValidateHumanoidBatch(batch, output)) return error;
  ParallelFor(batch.humanoids.size(), thread_count, [&](std::size_t first, std::size_t count) {
    for (std::size_t i = first; i < first + count; ++i) SolveHumanoid(batch, output, i);
  });
  return {};
}

Error SolveHumanoids(HumanoidSession& session, const HumanoidFrame& frame,
                     const HumanoidOutput& output, unsigned thread_count) {
  if (Error error = SolveHumanoids(session.Batch(frame), output, thread_count)) return error;
  return session.Advance(output.statuses);
}

}  // namespace cpu

}  // namespace crowdik
