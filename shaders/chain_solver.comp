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
layout(std430, binding = 3) writeonly buffer Poses { JointPose poses[]; };
layout(std430, binding = 4) writeonly buffer Statuses { ChainStatus statuses[]; };

// This dispatch solves chains[0 .. chain_count); chain joint_offset values are relative to the
// whole batch, the joint buffers hold the batch's joints from joint_base on.
layout(push_constant) uniform Dispatch {
  uint chain_count;
  uint joint_base;
  uint limit_count;
};

vec3 V3(float a[3]) { return vec3(a[0], a[1], a[2]); }
vec4 Q4(float a[4]) { return vec4(a[0], a[1], a[2], a[3]); }

uint first_joint;  // this chain's root in the joint buffers
vec3 InputPosition(uint i) { return V3(joints[first_joint + i].position_ws); }
vec4 InputRotation(uint i) { return Q4(joints[first_joint + i].rotation_ws); }
float InputOrientationWeight(uint i) { return joints[first_joint + i].orientation_weight; }
uint LimitIndex(uint i) { return joints[first_joint + i].limit; }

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

void main() {
  uint index = gl_GlobalInvocationID.x;
  if (index >= chain_count) return;
  chain = chains[index];
  first_joint = chain.joint_offset - joint_base;
  ChainStatus status = SolveChain();
  statuses[index] = status;
  if ((status.flags & CROWDIK_STATUS_INVALID) != 0u) {
    for (uint i = 0u; i < n; ++i) StorePose(i, InputPosition(i), InputRotation(i));
  } else {
    for (uint i = 0u; i < n; ++i) StorePose(i, p[i], q[i]);
  }
}
