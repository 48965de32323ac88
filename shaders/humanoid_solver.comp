#version 450
// The full-body humanoid solve: one invocation solves one humanoid for one frame, following
// docs/ALGORITHM.md "Humanoids" with the stage names and float operations of
// cpu_reference/src/humanoid_solver.cpp. Each chain goes through the chain solver's stages
// (chain_solver.glsl), fed from the body's pose through the accessors below.
//
// The kernel is specialised for one rig (layout.h, CROWDIK_SPEC_*): the rig arrives as
// specialisation constants, so every loop over its joints, chains and legs has a constant trip
// count and is unrolled ([[unroll]]), and every index into the per-joint arrays is a constant.
// llvmpipe then keeps those arrays in registers; a run-time index would make each access a
// gather over the SIMD lanes (docs/ALGORITHM.md, "Kernels"). The chains are solved through
// one call site each (main), since a loop over chains holding the iteration loop cannot unroll.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Built twice (shaders/CMakeLists.txt): with CROWDIK_INT64 1, the outputs are stored 8 words at a
// time as a u64vec4 (Records below); with 0, for devices without shaderInt64, 4 as a uvec4.
#if CROWDIK_INT64
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#endif

#include "crowdik/layout.h"
#include "fabrik_math.glsl"
#include "rig_constants.glsl"

layout(local_size_x_id = 0) in;
// false: the pipeline for humanoids whose arm targets all have IK weight 0 (the host sends no
// other here). Their arms are not solved either way (SolveRigChain, PullSubBase), but llvmpipe
// runs the code of an `if` under a mask even when no lane takes it, so the arms' FABRIK cost a
// group as much as a solve; here it is compiled out, with the same bits (what it saves:
// docs/PERFORMANCE.md).
layout(constant_id = CROWDIK_SPEC_ARM_IK) const bool kArmIk = true;

#define CROWDIK_UNROLL [[unroll]]
#define CROWDIK_MAX_READ_WORDS (CROWDIK_MAX_RIG_CHAINS * 9u)  // a humanoid's targets
#include "texel_words.glsl"

// The inputs, read as texels (texel_words.glsl). Terrain sample i is stored with its neighbour
// in x, (h[i], h[i + 1]), two samples to a texel, so that a cell is two reads
// (HumanoidSolver::SetTerrain writes them). A local rotation is one texel; the humanoid, its
// targets and its ground state are read by ReadTexels and ReadWord.
layout(binding = CROWDIK_TEXEL_BINDING + 0) uniform usamplerBuffer height_pair_texels;
layout(binding = CROWDIK_TEXEL_BINDING + 1) uniform usamplerBuffer humanoid_texels;
layout(binding = CROWDIK_TEXEL_BINDING + 2) uniform usamplerBuffer local_texels;
layout(binding = CROWDIK_TEXEL_BINDING + 3) uniform usamplerBuffer target_texels;
layout(binding = CROWDIK_TEXEL_BINDING + 4) uniform usamplerBuffer state_texels;
// The order of the humanoids, four indices to a texel: invocation x solves humanoid
// order[order_first + x] (HumanoidSolver puts those for each pipeline together and sorts them
// by their last frame's iterations, so that the 8 humanoids of a SIMD group, which runs each
// chain until its slowest lane is done, tend to finish together).
layout(binding = CROWDIK_TEXEL_BINDING + 6) uniform usamplerBuffer order_texels;
// The outputs of humanoid h, one record (CROWDIK_HUMANOID_RECORD_WORDS, layout.h) at record h:
// its poses, its chain statuses and its status, word after word, padded to a whole number of
// 8 words, which HumanoidSolver::Solve copies out into the caller's three arrays. llvmpipe
// stores a vector in one loop over the SIMD lanes, whatever its component count, so the record
// is written 8 words to a store (4 with 32-bit words only): for the 22-joint rig 24 store loops,
// where 8-byte pairs into three arrays would take 99 (docs/PERFORMANCE.md).
#if CROWDIK_INT64
layout(std430, binding = 5) writeonly buffer Records { u64vec4 record_blocks[]; };
#define CROWDIK_BLOCK_WORDS 8u
#else
layout(std430, binding = 5) writeonly buffer Records { uvec4 record_blocks[]; };
#define CROWDIK_BLOCK_WORDS 4u
#endif

// Humanoid h's iterations per chain, a byte each (CROWDIK_HUMANOID_COST_WORDS, layout.h).
layout(std430, binding = 7) writeonly buffer Costs { uvec2 costs[]; };

// This dispatch solves the humanoids order[order_first .. order_first + order_count) of the
// buffers, on the terrain whose grid (TerrainGrid) comes here rather than as constants: one
// pipeline per rig serves every terrain.
layout(push_constant) uniform Dispatch {
  uint order_first, order_count;
  float terrain_origin_x, terrain_origin_y, terrain_origin_z;
  float terrain_cell;
  uint terrain_samples_x, terrain_samples_z;
};

#define CROWDIK_CHAIN_CAPACITY CROWDIK_MAX_RIG_CHAIN_JOINTS

vec3 V3(float a[3]) { return vec3(a[0], a[1], a[2]); }
vec4 Q4(float a[4]) { return vec4(a[0], a[1], a[2], a[3]); }

#include "humanoid_rig.glsl"

// The chain being solved: copied from the body's pose, since the solve overwrites p and q.
vec3 chain_in_p[CROWDIK_MAX_RIG_CHAIN_JOINTS];
vec4 chain_in_q[CROWDIK_MAX_RIG_CHAIN_JOINTS];
uint chain_effector;
uint chain_rig;  // index of the rig chain
vec3 InputPosition(uint i) { return chain_in_p[i]; }
vec4 RawInputRotation(uint i) { return chain_in_q[i]; }
float InputOrientationWeight(uint i) { return i == chain_effector ? 1.0 : 0.0; }
uint LimitIndex(uint i) { return rig_chains[chain_rig].limit[i]; }
JointLimit JointLimitOf(uint i) { return rig_limits[LimitIndex(i)]; }

#include "chain_solver.glsl"

// The body: one humanoid's working set (Body in the CPU reference).
uint humanoid;  // its index in this dispatch
Humanoid h;
uint flags_out;
GroundState state_in;
GroundState state_out;
vec3 bp[CROWDIK_MAX_RIG_JOINTS];
vec4 bq[CROWDIK_MAX_RIG_JOINTS];
vec3 leg_target[CROWDIK_MAX_LEGS];
vec4 leg_rotation[CROWDIK_MAX_LEGS];
float leg_lift[CROWDIK_MAX_LEGS];  // GroundFeet's lift: 0 for a planted foot

// The humanoid's inputs, each read from its buffer once (every buffer access is a loop over
// the SIMD lanes on llvmpipe) into arrays that the unrolled loops index by constants.
vec4 local_in[CROWDIK_MAX_RIG_JOINTS];
HumanoidTarget target_in[CROWDIK_MAX_RIG_CHAINS];
void ReadInputs() {
  ReadTexels(humanoid_texels, humanoid * 14u, 14u);
  h = Humanoid(float[3](ReadFloat(0u), ReadFloat(1u), ReadFloat(2u)), ReadFloat(3u), float[4](ReadFloat(4u), ReadFloat(5u), ReadFloat(6u), ReadFloat(7u)),
               float[4](ReadFloat(8u), ReadFloat(9u), ReadFloat(10u), ReadFloat(11u)), ReadFloat(12u), ReadFloat(13u));
  ReadTexels(state_texels, humanoid * 13u, 13u);
  state_in = GroundState(ReadFloat(0u), float[4](ReadFloat(1u), ReadFloat(2u), ReadFloat(3u), ReadFloat(4u)),
                         float[4](ReadFloat(5u), ReadFloat(6u), ReadFloat(7u), ReadFloat(8u)),
                         float[4](ReadFloat(9u), ReadFloat(10u), ReadFloat(11u), ReadFloat(12u)));
  CROWDIK_UNROLL for (uint j = 0u; j < info.joint_count; ++j)
    local_in[j] = uintBitsToFloat(texelFetch(local_texels, int(humanoid * info.joint_count + j)));
  uint words = info.chain_count * 9u;
  ReadTexels(target_texels, humanoid * words, words);
  CROWDIK_UNROLL for (uint c = 0u; c < info.chain_count; ++c) {
    uint b = c * 9u;
    target_in[c] = HumanoidTarget(float[3](ReadFloat(b), ReadFloat(b + 1u), ReadFloat(b + 2u)), ReadFloat(b + 3u),
                                  float[4](ReadFloat(b + 4u), ReadFloat(b + 5u), ReadFloat(b + 6u), ReadFloat(b + 7u)),
                                  ReadFloat(b + 8u));
  }
}

vec4 Local(uint j) { return local_in[j]; }
// Rotations are used normalised (docs/ALGORITHM.md, "AnimatedPose").
vec4 LocalRotation(uint j) { return QuatNormalize(Local(j)); }
vec4 RootRotation() { return QuatNormalize(Q4(h.root_rotation_ws)); }
HumanoidTarget Target(uint c) { return target_in[c]; }

bool FiniteUnit(vec4 q) { return Finite(q) && Unit(q); }

// Every value is checked (no early exit: a loop leaving early would not unroll).
bool ValidateHumanoid() {
  bool valid = Coordinate(V3(h.root_position_ws)) && FiniteUnit(Q4(h.root_rotation_ws)) &&
               Finite(h.scale) && h.scale > 0.0 && h.scale <= 1e3 && Weight(h.ground_weight) &&
               Finite(h.dt) && h.dt >= 0.0 && h.dt <= 1.0;
  CROWDIK_UNROLL for (uint leg = 0u; leg < info.leg_count; ++leg)
    valid = valid && Finite(h.floor_y[leg]) && abs(h.floor_y[leg]) <= 1e9;
  CROWDIK_UNROLL for (uint j = 0u; j < info.joint_count; ++j)
    valid = valid && FiniteUnit(Local(j));
  CROWDIK_UNROLL for (uint c = 0u; c < info.chain_count; ++c) {
    HumanoidTarget t = Target(c);
    valid = valid && Coordinate(V3(t.position_ws)) && Weight(t.weight) &&
            FiniteUnit(Q4(t.rotation_ws)) && Weight(t.rotation_weight);
  }
  valid = valid && Finite(state_in.pelvis_offset) && abs(state_in.pelvis_offset) <= 1e6;
  CROWDIK_UNROLL for (uint k = 0u; k < CROWDIK_MAX_LEGS; ++k) {
    precise float tilt = state_in.foot_tilt_x[k] * state_in.foot_tilt_x[k] +
                         state_in.foot_tilt_z[k] * state_in.foot_tilt_z[k];
    valid = valid && Finite(state_in.foot_offset[k]) && abs(state_in.foot_offset[k]) <= 1e6 &&
            tilt <= 1.0;
  }
  return valid;
}

void AnimatedPose() {
  CROWDIK_UNROLL for (uint j = 0u; j < info.joint_count; ++j) {
    RigJoint joint = rig_joints[j];
    if (joint.parent == CROWDIK_NO_PARENT) {
      bp[j] = V3(h.root_position_ws);
      bq[j] = QuatMul(RootRotation(), LocalRotation(j));
    } else {
      bq[j] = QuatMul(bq[joint.parent], LocalRotation(j));
      precise vec3 offset = V3(joint.offset_ls) * h.scale;
      precise vec3 placed = bp[joint.parent] + QuatRotate(bq[joint.parent], offset);
      bp[j] = placed;
    }
  }
}

// Reach of cpu_reference/src/humanoid_solver.cpp: the chain's bone lengths up to its effector.
float Reach(RigChain chain) {
  precise float reach = 0.0;
  CROWDIK_UNROLL for (uint k = 0u; k < chain.effector; ++k)
    reach = reach + Length3(bp[chain.joint[k + 1u]] - bp[chain.joint[k]]);
  return reach;
}

#include "humanoid_ground.glsl"

void SoftenReach() {
  CROWDIK_UNROLL for (uint leg = 0u; leg < info.leg_count; ++leg) {
    RigChain chain = rig_chains[leg];
    vec3 hip = bp[chain.joint[0]];
    float reach = Reach(chain);
    precise float start = info.soft_reach * reach;
    precise vec3 to = leg_target[leg] - hip;
    float d = Length3(to);
    if (d > start && start < reach) {
      precise float w = reach - start;
      precise float u = d - start;
      precise float soft = reach - w * w / (w + u);
      precise vec3 softened = hip + to * (soft / d);
      leg_target[leg] = softened;
      flags_out |= CROWDIK_HUMANOID_FOOT_UNREACHED;
    }
  }
}

ChainStatus SolveRigChain(uint c, vec3 target, vec4 rotation, float orientation_weight,
                          float ik_weight) {
  RigChain rc = rig_chains[c];
  if (!(ik_weight > 0.0)) return ChainStatus(0u, 0u, Length3(bp[rc.joint[rc.effector]] - target));
  CROWDIK_UNROLL for (uint k = 0u; k < rc.joint_count; ++k) {
    chain_in_p[k] = bp[rc.joint[k]];
    chain_in_q[k] = bq[rc.joint[k]];
  }
  chain_effector = rc.effector;
  chain_rig = c;
  chain.joint_offset = 0u;
  chain.joint_count = rc.joint_count;
  chain.effector = rc.effector;
  chain.max_iterations = rc.max_iterations;
  chain.target_position_ws = float[3](target.x, target.y, target.z);
  precise float tolerance = rc.tolerance * h.scale;
  chain.tolerance = tolerance;
  chain.target_rotation_ws = float[4](rotation.x, rotation.y, rotation.z, rotation.w);
  chain.orientation_weight = orientation_weight;
  vec3 pole = QuatRotate(RootRotation(), V3(rc.pole_ms));
  chain.pole_direction_ws = float[3](pole.x, pole.y, pole.z);
  chain.pole_weight = rc.pole_weight;
  vec4 parent = bq[rig_joints[rc.joint[0]].parent];
  chain.root_parent_rotation_ws = float[4](parent.x, parent.y, parent.z, parent.w);
  chain.ik_weight = ik_weight;
  ChainStatus status = SolveChain();
  if ((status.flags & CROWDIK_STATUS_INVALID) == 0u)
    CROWDIK_UNROLL for (uint k = 0u; k < rc.joint_count; ++k) {
      bp[rc.joint[k]] = p[k];
      bq[rc.joint[k]] = q[k];
    }
  return status;
}

vec3 PullSubBase() {
  vec3 base = bp[info.sub_base];
  precise vec3 pull = vec3(0.0);
  precise float total = 1.0;
  CROWDIK_UNROLL for (uint c = 0u; c < info.chain_count; ++c) {
    RigChain rc = rig_chains[c];
    if (rc.role == CROWDIK_ROLE_ARM) {
      HumanoidTarget target = Target(c);
      precise float w = kArmIk ? rc.weight * target.weight : 0.0;
      if (w > 0.0) {
        float arm_reach = Reach(rc);
        precise vec3 to_target = V3(target.position_ws) - bp[rc.joint[0]];
        float distance = Length3(to_target);
        if (distance > arm_reach && distance > kTiny) {
          precise float share = (distance - arm_reach) / distance * w;
          pull = pull + to_target * share;
        }
        total = total + w;
      }
    }
  }
  precise vec3 result = base + pull / total;
  return result;
}

void CarryUnsolved(bool arms_solved) {
  CROWDIK_UNROLL for (uint j = 1u; j < info.joint_count; ++j) {
    RigJoint joint = rig_joints[j];
    if (joint.chain == CROWDIK_NO_CHAIN ||
        (!arms_solved && rig_chains[joint.chain].role == CROWDIK_ROLE_ARM)) {
      bq[j] = QuatMul(bq[joint.parent], LocalRotation(j));
      precise vec3 offset = V3(joint.offset_ls) * h.scale;
      precise vec3 placed = bp[joint.parent] + QuatRotate(bq[joint.parent], offset);
      bp[j] = placed;
    }
  }
}

// One chain of the rig, in rig order: legs, spine, arms (the arms' parents carried first).
bool arms_carried;
// FootOnGround of the CPU reference: a planted leg's sole, after its solve, within 1 mm (at
// scale 1) of the ground.
void FootOnGround(uint leg) {
  if (leg_lift[leg] != 0.0) return;
  RigChain chain = rig_chains[leg];
  uint foot = chain.joint[chain.effector];
  precise vec3 heel = bp[foot] + QuatRotate(bq[foot], V3(chain.heel_ls) * h.scale);
  precise vec3 toe = bp[foot] + QuatRotate(bq[foot], V3(chain.toe_ls) * h.scale);
  precise float heel_gap = heel.y - Height(heel.x, heel.z);
  precise float toe_gap = toe.y - Height(toe.x, toe.z);
  precise float bound = 1e-3 * h.scale;
  if (!(abs(Min(heel_gap, toe_gap)) <= bound)) flags_out |= CROWDIK_HUMANOID_FOOT_OFF_GROUND;
}

ChainStatus chain_status[CROWDIK_MAX_RIG_CHAINS];
void SolveChainOfRig(uint c) {
  uint role = rig_chains[c].role;
  if (role == CROWDIK_ROLE_ARM && !arms_carried) {
    CarryUnsolved(false);
    arms_carried = true;
  }
  HumanoidTarget target = Target(c);
  vec3 position = V3(target.position_ws);
  vec4 rotation = QuatNormalize(Q4(target.rotation_ws));
  float orientation_weight = target.rotation_weight;
  float ik_weight = role == CROWDIK_ROLE_ARM && !kArmIk ? 0.0 : target.weight;
  if (role == CROWDIK_ROLE_LEG) {
    position = leg_target[c];
    rotation = leg_rotation[c];
    orientation_weight = 1.0;
  } else if (role == CROWDIK_ROLE_SPINE) {
    position = PullSubBase();
    rotation = kIdentity;
    orientation_weight = 0.0;
    ik_weight = 1.0;
  }
  ChainStatus status = SolveRigChain(c, position, rotation, orientation_weight, ik_weight);
  chain_status[c] = status;
  if (role == CROWDIK_ROLE_LEG && ik_weight > 0.0) {
    if ((status.flags & CROWDIK_STATUS_REACHED) == 0u) flags_out |= CROWDIK_HUMANOID_FOOT_UNREACHED;
    FootOnGround(c);
  }
}

#include "humanoid_record.glsl"

void main() {
  uint x = gl_GlobalInvocationID.x;
  if (x >= order_count) return;
  x += order_first;
  humanoid = texelFetch(order_texels, int(x >> 2u))[x & 3u];
  LoadRig();
  grid = TerrainGrid(float[3](terrain_origin_x, terrain_origin_y, terrain_origin_z), terrain_cell,
                     terrain_samples_x, terrain_samples_z);
  ReadInputs();
  const float[CROWDIK_MAX_LEGS] zeros = float[CROWDIK_MAX_LEGS](0.0, 0.0, 0.0, 0.0);
  state_out = GroundState(0.0, zeros, zeros, zeros);
  flags_out = 0u;
  bool valid = ValidateHumanoid();
  if (valid) {
    AnimatedPose();
    GroundFeet();
    DropPelvis();
    ClampStep();
    SoftenReach();
    // One call site per chain: each is compiled for its own chain's constant shape.
    arms_carried = false;
    if (0u < info.chain_count) SolveChainOfRig(0u);
    if (1u < info.chain_count) SolveChainOfRig(1u);
    if (2u < info.chain_count) SolveChainOfRig(2u);
    if (3u < info.chain_count) SolveChainOfRig(3u);
    if (4u < info.chain_count) SolveChainOfRig(4u);
    if (5u < info.chain_count) SolveChainOfRig(5u);
    if (6u < info.chain_count) SolveChainOfRig(6u);
    if (7u < info.chain_count) SolveChainOfRig(7u);
    CarryUnsolved(true);
  }
  // Every output written once; an invalid humanoid's selected here, not on a path of its own.
  CROWDIK_UNROLL for (uint j = 0u; j < info.joint_count; ++j) {
    if (!valid) {
      bp[j] = vec3(0.0);
      bq[j] = kIdentity;
    }
  }
  CROWDIK_UNROLL for (uint c = 0u; c < info.chain_count; ++c) {
    if (!valid) chain_status[c] = ChainStatus(0u, CROWDIK_STATUS_INVALID, 0.0);
  }
  if (!valid) {
    flags_out = CROWDIK_HUMANOID_INVALID;
    state_out = state_in;
  }
  uvec2 cost = uvec2(0u);
  CROWDIK_UNROLL for (uint c = 0u; c < info.chain_count; ++c) {
    uint byte = min(chain_status[c].iterations, 255u) << (8u * (c & 3u));
    if (c < 4u) cost.x |= byte; else cost.y |= byte;
  }
  costs[humanoid] = cost;
  uint blocks = CROWDIK_HUMANOID_RECORD_WORDS(info.joint_count, info.chain_count) / CROWDIK_BLOCK_WORDS;
  CROWDIK_UNROLL for (uint b = 0u; b < blocks; ++b) {
    uint f = b * CROWDIK_BLOCK_WORDS;
#if CROWDIK_INT64
    record_blocks[humanoid * blocks + b] =
        u64vec4(packUint2x32(uvec2(RecordWord(f), RecordWord(f + 1u))), packUint2x32(uvec2(RecordWord(f + 2u), RecordWord(f + 3u))),
                packUint2x32(uvec2(RecordWord(f + 4u), RecordWord(f + 5u))), packUint2x32(uvec2(RecordWord(f + 6u), RecordWord(f + 7u))));
#else
    record_blocks[humanoid * blocks + b] = uvec4(RecordWord(f), RecordWord(f + 1u), RecordWord(f + 2u), RecordWord(f + 3u));
#endif
  }
}
