#version 450
// The FABRIK chain solver kernel (Aristidou & Lasenby 2011): one invocation solves one chain.
// It follows docs/ALGORITHM.md step by step, with the stage names and the floating-point
// operations of cpu_reference/src/chain_solver.cpp; read the two side by side.
//
// Built twice (shaders/CMakeLists.txt). The generic build (CROWDIK_SHAPED 0) solves chains of
// any shape read from the buffers. The shaped build (CROWDIK_SHAPED 1) is specialised for one
// shape, a joint count and an effector given as specialisation constants: every loop over the
// chain's joints is unrolled and every index into the per-joint arrays is a constant, which
// llvmpipe keeps in registers rather than in per-lane memory (docs/ALGORITHM.md, "Kernels").
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#if CROWDIK_INT64
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#endif

#include "crowdik/layout.h"
#include "fabrik_math.glsl"

layout(local_size_x_id = 0) in;

layout(std430, binding = 0) readonly buffer Chains { Chain chains[]; };
layout(std430, binding = 1) readonly buffer Joints { Joint joints[]; };
layout(std430, binding = 2) readonly buffer Limits { JointLimit limits[]; };
// Outputs of the generic build; between the dispatches of a long solve they also hold an
// unfinished chain's progress.
layout(std430, binding = 3) buffer Poses { JointPose poses[]; };
layout(std430, binding = 4) buffer Statuses { ChainStatus statuses[]; };
// The chunk's chains by shape: the host sorts their indices so that each dispatch solves a run
// of chains of one shape.
layout(std430, binding = 5) readonly buffer Order { uint order[]; };

// This dispatch solves chains[order[order_first + x]] for x in [0, order_count); chain
// joint_offset values are relative to the whole batch, the joint buffers hold the batch's
// joints from joint_base on; joint limit indices are too, the limit buffer holds the batch's
// limits from limit_base on (at least every one the chunk's joints index below limit_count,
// the batch's count). It runs the iteration loop up to iteration_end: a long solve takes
// several dispatches (layout.h, CROWDIK_LOOP_TRIP_BUDGET), the first with iteration_begin 0,
// each next one resuming the chains the previous one left unfinished.
layout(push_constant) uniform Dispatch {
  uint order_first;
  uint order_count;
  uint joint_base;
  uint limit_count;
  uint iteration_begin;
  uint iteration_end;
  uint record_first;  // the shaped build: this run's first record, in blocks
  uint limit_base;
};

vec3 V3(float a[3]) { return vec3(a[0], a[1], a[2]); }
vec4 Q4(float a[4]) { return vec4(a[0], a[1], a[2], a[3]); }

uint first_joint;  // this chain's root in the joint buffers
#if CROWDIK_SHAPED
layout(constant_id = 1) const uint kShapeJoints = 2u;
layout(constant_id = 2) const uint kShapeEffector = 1u;
#define CROWDIK_UNROLL [[unroll]]
#define CROWDIK_CHAIN_CAPACITY CROWDIK_MAX_SHAPE_JOINTS
#define CROWDIK_MAX_READ_WORDS (CROWDIK_MAX_SHAPE_JOINTS * 9u)  // a chain's joints
#include "texel_words.glsl"
// The chain, its joints and their limits, each read once, as texels (texel_words.glsl), into
// records that the unrolled loops index by constants.
layout(binding = CROWDIK_TEXEL_BINDING + 0) uniform usamplerBuffer chain_texels;
layout(binding = CROWDIK_TEXEL_BINDING + 1) uniform usamplerBuffer joint_texels;
layout(binding = CROWDIK_TEXEL_BINDING + 2) uniform usamplerBuffer limit_texels;
// The shaped build's outputs: the chain at position x of this dispatch's run has one record,
// CROWDIK_CHAIN_RECORD_WORDS(kShapeJoints) words at block record_first + x * kRecordBlocks (its
// poses, 7 words each, then its ChainStatus, padded to whole blocks), which ChainSolver::Solve
// copies out; between the dispatches of a long solve it holds the chain's progress. llvmpipe
// stores a vector in one loop over the SIMD lanes whatever its component count, so a block is
// 8 words (4 with 32-bit words only): 4 store loops for a chain of 4 joints, not 31 (7 words a
// joint and 3 a status, one loop each).
#if CROWDIK_INT64
layout(std430, binding = 6) buffer Records { u64vec4 record_blocks[]; };
#define CROWDIK_BLOCK_WORDS 8u
uint RecordBlockWord(uint block, uint w) {
  uvec2 pair = unpackUint2x32(record_blocks[block][w / 2u]);
  return pair[w % 2u];
}
#else
layout(std430, binding = 6) buffer Records { uvec4 record_blocks[]; };
#define CROWDIK_BLOCK_WORDS 4u
uint RecordBlockWord(uint block, uint w) { return record_blocks[block][w]; }
#endif
const uint kRecordBlocks = CROWDIK_CHAIN_RECORD_WORDS(kShapeJoints) / CROWDIK_BLOCK_WORDS;
uint record;  // this chain's first block
uint RecordWordIn(uint f) { return RecordBlockWord(record + f / CROWDIK_BLOCK_WORDS, f % CROWDIK_BLOCK_WORDS); }
Joint joint_in[CROWDIK_CHAIN_CAPACITY];
JointLimit limit_in[CROWDIK_CHAIN_CAPACITY];
void ReadJoints() {
  ReadTexels(joint_texels, first_joint * 9u, kShapeJoints * 9u);
  CROWDIK_UNROLL for (uint i = 0u; i < kShapeJoints; ++i) {
    uint b = 9u * i;
    joint_in[i] = Joint(float[3](ReadFloat(b), ReadFloat(b + 1u), ReadFloat(b + 2u)),
                        float[4](ReadFloat(b + 3u), ReadFloat(b + 4u), ReadFloat(b + 5u), ReadFloat(b + 6u)), ReadFloat(b + 7u),
                        ReadWord(b + 8u));
  }
  // Every joint's limit record is read; a joint without one reads record 0 (the buffer holds
  // at least one), which is never used.
  CROWDIK_UNROLL for (uint i = 0u; i < kShapeJoints; ++i) {
    uint limit = joint_in[i].limit < limit_count ? joint_in[i].limit - limit_base : 0u;
    ReadTexels(limit_texels, limit * 17u, 17u);
    limit_in[i] = JointLimit(ReadWord(0u), float[3](ReadFloat(1u), ReadFloat(2u), ReadFloat(3u)),
                             float[3](ReadFloat(4u), ReadFloat(5u), ReadFloat(6u)), ReadFloat(7u), ReadFloat(8u), ReadFloat(9u), ReadFloat(10u),
                             ReadFloat(11u), ReadFloat(12u), ReadFloat(13u), ReadFloat(14u), ReadFloat(15u), ReadFloat(16u));
  }
}
vec3 InputPosition(uint i) { return V3(joint_in[i].position_ws); }
vec4 RawInputRotation(uint i) { return Q4(joint_in[i].rotation_ws); }
float InputOrientationWeight(uint i) { return joint_in[i].orientation_weight; }
uint LimitIndex(uint i) { return joint_in[i].limit; }
JointLimit JointLimitOf(uint i) { return limit_in[i]; }
#else
vec3 InputPosition(uint i) { return V3(joints[first_joint + i].position_ws); }
vec4 RawInputRotation(uint i) { return Q4(joints[first_joint + i].rotation_ws); }
float InputOrientationWeight(uint i) { return joints[first_joint + i].orientation_weight; }
uint LimitIndex(uint i) { return joints[first_joint + i].limit; }
JointLimit JointLimitOf(uint i) { return limits[LimitIndex(i) - limit_base]; }
// The chain's shape comes from a buffer: no loop over its joints can be unrolled.
#define CROWDIK_UNROLL
#define CROWDIK_CHAIN_CAPACITY CROWDIK_MAX_JOINTS
#endif

#include "chain_solver.glsl"

#if CROWDIK_SHAPED
void ReadChain(uint index) {
  ReadTexels(chain_texels, index * 22u, 22u);
  chain = Chain(ReadWord(0u), ReadWord(1u), ReadWord(2u), ReadWord(3u),
                float[3](ReadFloat(4u), ReadFloat(5u), ReadFloat(6u)), ReadFloat(7u), float[4](ReadFloat(8u), ReadFloat(9u), ReadFloat(10u), ReadFloat(11u)),
                ReadFloat(12u), float[3](ReadFloat(13u), ReadFloat(14u), ReadFloat(15u)), ReadFloat(16u),
                float[4](ReadFloat(17u), ReadFloat(18u), ReadFloat(19u), ReadFloat(20u)), ReadFloat(21u));
}
#endif

#if CROWDIK_SHAPED
// Word f of the chain's record: joint f / 7's position then rotation, then the status. f is a
// constant once the loop that asks is unrolled: no run-time index into p or q.
uint RecordWord(uint f, ChainStatus status) {
  if (f < 7u * kShapeJoints) {
    uint i = f / 7u, k = f % 7u;
    return floatBitsToUint(k < 3u ? p[i][k] : q[i][k - 3u]);
  }
  f -= 7u * kShapeJoints;
  return f == 0u ? status.iterations : f == 1u ? status.flags : f == 2u ? floatBitsToUint(status.distance) : 0u;
}
ChainStatus Progress(uint index) {
  uint f = 7u * kShapeJoints;
  return ChainStatus(RecordWordIn(f), RecordWordIn(f + 1u), uintBitsToFloat(RecordWordIn(f + 2u)));
}
vec3 ProgressPosition(uint i) {
  return vec3(uintBitsToFloat(RecordWordIn(7u * i)), uintBitsToFloat(RecordWordIn(7u * i + 1u)),
              uintBitsToFloat(RecordWordIn(7u * i + 2u)));
}
void StoreOutputs(uint index, ChainStatus status) {
  CROWDIK_UNROLL for (uint b = 0u; b < kRecordBlocks; ++b) {
    uint f = b * CROWDIK_BLOCK_WORDS;
#if CROWDIK_INT64
    record_blocks[record + b] =
        u64vec4(packUint2x32(uvec2(RecordWord(f, status), RecordWord(f + 1u, status))),
                packUint2x32(uvec2(RecordWord(f + 2u, status), RecordWord(f + 3u, status))),
                packUint2x32(uvec2(RecordWord(f + 4u, status), RecordWord(f + 5u, status))),
                packUint2x32(uvec2(RecordWord(f + 6u, status), RecordWord(f + 7u, status))));
#else
    record_blocks[record + b] = uvec4(RecordWord(f, status), RecordWord(f + 1u, status),
                                      RecordWord(f + 2u, status), RecordWord(f + 3u, status));
#endif
  }
}
#else
ChainStatus Progress(uint index) { return statuses[index]; }
vec3 ProgressPosition(uint i) { return V3(poses[first_joint + i].position_ws); }
void StoreOutputs(uint index, ChainStatus status) {
  statuses[index] = status;
  for (uint i = 0u; i < n; ++i) {
    uint k = first_joint + i;
    poses[k].position_ws[0] = p[i].x;
    poses[k].position_ws[1] = p[i].y;
    poses[k].position_ws[2] = p[i].z;
    poses[k].rotation_ws[0] = q[i].x;
    poses[k].rotation_ws[1] = q[i].y;
    poses[k].rotation_ws[2] = q[i].z;
    poses[k].rotation_ws[3] = q[i].w;
  }
}
#endif

// An unfinished chain's progress between two dispatches: its iteration count and `limited` in
// its status (flagged IN_PROGRESS), its positions in its poses (rotations left identity).
// Floats are stored exactly, so the resumed solve computes the bits of one that never stopped.
void LoadProgress(ChainStatus progress) {
  iterations = progress.iterations;
  limited = (progress.flags & CROWDIK_STATUS_LIMITED) != 0u;
  CROWDIK_UNROLL for (uint i = 0u; i < n; ++i) p[i] = ProgressPosition(i);
}

void main() {
  if (gl_GlobalInvocationID.x >= order_count) return;
  uint index = order[order_first + gl_GlobalInvocationID.x];
#if CROWDIK_SHAPED
  record = record_first + gl_GlobalInvocationID.x * kRecordBlocks;
#endif
  bool resume = iteration_begin > 0u;
  ChainStatus progress = ChainStatus(0u, 0u, 0.0);
  if (resume) {
    progress = Progress(index);
    // Finished by an earlier dispatch of this solve.
    if ((progress.flags & CROWDIK_STATUS_IN_PROGRESS) == 0u) return;
  }
#if CROWDIK_SHAPED
  ReadChain(index);
  first_joint = chain.joint_offset - joint_base;
  // The host puts only chains of this shape here.
  chain.joint_count = kShapeJoints;
  chain.effector = kShapeEffector;
  ReadJoints();
#else
  chain = chains[index];
  first_joint = chain.joint_offset - joint_base;
#endif
  // Each output is written once, at the end, whichever way the solve went.
  ChainStatus status;
  if (!StartChain()) {
    status = ChainStatus(0u, CROWDIK_STATUS_INVALID, 0.0);
    CROWDIK_UNROLL for (uint i = 0u; i < n; ++i) {
      p[i] = InputPosition(i);
      q[i] = RawInputRotation(i);
    }
  } else {
    if (resume) LoadProgress(progress);
    bool finished = (!resume && StretchIfBeyondReach()) || IterateUntil(iteration_end);
    if (finished) {
      status = FinishChain();
    } else {
      uint flags = CROWDIK_STATUS_IN_PROGRESS | (limited ? CROWDIK_STATUS_LIMITED : 0u);
      status = ChainStatus(iterations, flags, 0.0);
      CROWDIK_UNROLL for (uint i = 0u; i < n; ++i) q[i] = kIdentity;
    }
  }
  StoreOutputs(index, status);
}
