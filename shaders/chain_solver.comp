#version 450
// The FABRIK chain solver kernel (Aristidou & Lasenby 2011): one invocation solves one chain.
// It follows docs/ALGORITHM.md step by step, with the stage names and the floating-point
// operations of cpu_reference/src/chain_solver.cpp; read the two side by side.
#extension GL_GOOGLE_include_directive : require

#include "crowdik/layout.h"
#include "fabrik_math.glsl"

layout(local_size_x_id = 0) in;

layout(std430, binding = 0) readonly buffer Chains { Chain chains[]; };
layout(std430, binding = 1) readonly buffer Joints { Joint joints[]; };
layout(std430, binding = 2) readonly buffer Limits { JointLimit limits[]; };
// Outputs; between the dispatches of a long solve they also hold an unfinished chain's progress.
layout(std430, binding = 3) buffer Poses { JointPose poses[]; };
layout(std430, binding = 4) buffer Statuses { ChainStatus statuses[]; };

// This dispatch solves chains[0 .. chain_count); chain joint_offset values are relative to the
// whole batch, the joint buffers hold the batch's joints from joint_base on. It runs the
// iteration loop up to iteration_end: a long solve takes several dispatches (layout.h,
// CROWDIK_LOOP_TRIP_BUDGET), the first with iteration_begin 0, each next one resuming the
// chains the previous one left unfinished.
layout(push_constant) uniform Dispatch {
  uint chain_count;
  uint joint_base;
  uint limit_count;
  uint iteration_begin;
  uint iteration_end;
};

vec3 V3(float a[3]) { return vec3(a[0], a[1], a[2]); }
vec4 Q4(float a[4]) { return vec4(a[0], a[1], a[2], a[3]); }

uint first_joint;  // this chain's root in the joint buffers
vec3 InputPosition(uint i) { return V3(joints[first_joint + i].position_ws); }
vec4 RawInputRotation(uint i) { return Q4(joints[first_joint + i].rotation_ws); }
float InputOrientationWeight(uint i) { return joints[first_joint + i].orientation_weight; }
uint LimitIndex(uint i) { return joints[first_joint + i].limit; }
JointLimit LimitAt(uint index) { return limits[index]; }
// The chain's shape comes from a buffer: no loop over its joints can be unrolled.
#define CROWDIK_UNROLL
#define CROWDIK_CHAIN_CAPACITY CROWDIK_MAX_JOINTS

#include "chain_stages.glsl"

void StorePose(uint i, vec3 position, vec4 rotation) {
  uint k = first_joint + i;
  poses[k].position_ws[0] = position.x;
  poses[k].position_ws[1] = position.y;
  poses[k].position_ws[2] = position.z;
  poses[k].rotation_ws[0] = rotation.x;
  poses[k].rotation_ws[1] = rotation.y;
  poses[k].rotation_ws[2] = rotation.z;
  poses[k].rotation_ws[3] = rotation.w;
}

// An unfinished chain's progress between two dispatches: its iteration count and `limited` in
// its status (flagged IN_PROGRESS), its positions in its poses. Floats are stored exactly, so
// the resumed solve computes the bits of one that never stopped.
void SaveProgress() {
  uint flags = CROWDIK_STATUS_IN_PROGRESS | (limited ? CROWDIK_STATUS_LIMITED : 0u);
  for (uint i = 0u; i < n; ++i) StorePose(i, p[i], kIdentity);
  statuses[gl_GlobalInvocationID.x] = ChainStatus(iterations, flags, 0.0);
}

void LoadProgress() {
  ChainStatus progress = statuses[gl_GlobalInvocationID.x];
  iterations = progress.iterations;
  limited = (progress.flags & CROWDIK_STATUS_LIMITED) != 0u;
  for (uint i = 0u; i < n; ++i) p[i] = V3(poses[first_joint + i].position_ws);
}

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= chain_count) return;
  bool resume = iteration_begin > 0u;
  // Finished by an earlier dispatch of this solve.
  if (resume && (statuses[index].flags & CROWDIK_STATUS_IN_PROGRESS) == 0u) return;
  chain = chains[index];
  first_joint = chain.joint_offset - joint_base;
  if (!StartChain()) {
    statuses[index] = ChainStatus(0u, CROWDIK_STATUS_INVALID, 0.0);
    for (uint i = 0u; i < n; ++i) StorePose(i, InputPosition(i), RawInputRotation(i));
    return;
  }
  if (resume) LoadProgress();
  bool finished = (!resume && StretchIfBeyondReach()) || IterateUntil(iteration_end);
  if (!finished) {
    SaveProgress();
    return;
  }
  statuses[index] = FinishChain();
  for (uint i = 0u; i < n; ++i) StorePose(i, p[i], q[i]);
}
