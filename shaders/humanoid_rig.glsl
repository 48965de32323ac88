// The humanoid kernel's rig (humanoid_solver.comp), built from the specialisation constants
// (layout.h, CROWDIK_SPEC_*; rig_constants.glsl) into the same records as the CPU reference's
// Rig. Kernel only: the CPU reads its Rig directly. Included after rig_constants.glsl, with V3.

// The rig, from the specialisation constants: the same records as the CPU reference's Rig.
RigInfo info;
RigJoint rig_joints[CROWDIK_MAX_RIG_JOINTS];
RigChain rig_chains[CROWDIK_MAX_RIG_CHAINS];
const uint limit_count = kRigLimitCount;
JointLimit rig_limits[CROWDIK_MAX_RIG_LIMITS];

float F(uint bits) { return uintBitsToFloat(bits); }
// Words per record of the rig arrays (layout.h checks the totals against the C++ sizes).
const uint kJointWords = CROWDIK_SPEC_RIG_JOINTS_WORDS / CROWDIK_MAX_RIG_JOINTS;
const uint kChainWords = CROWDIK_SPEC_RIG_CHAINS_WORDS / CROWDIK_MAX_RIG_CHAINS;
const uint kLimitWords = CROWDIK_SPEC_RIG_LIMITS_WORDS / CROWDIK_MAX_RIG_LIMITS;

// The records from their words, in the order of the C++ structs (layout.h).
RigInfo RigInfoFromWords(uint w[CROWDIK_SPEC_RIG_INFO_WORDS]) {
  return RigInfo(w[0], w[1], w[2], w[3], F(w[4]), F(w[5]), F(w[6]), F(w[7]), F(w[8]), F(w[9]),
                 F(w[10]), F(w[11]));
}
RigJoint RigJointFromWords(uint w[kJointWords]) {
  return RigJoint(w[0], float[3](F(w[1]), F(w[2]), F(w[3])), w[4]);
}
RigChain RigChainFromWords(uint w[kChainWords]) {
  RigChain chain;
  chain.role = w[0];
  chain.joint_count = w[1];
  chain.effector = w[2];
  chain.max_iterations = w[3];
  chain.tolerance = F(w[4]);
  chain.weight = F(w[5]);
  chain.pole_weight = F(w[6]);
  chain.pole_ms = float[3](F(w[7]), F(w[8]), F(w[9]));
  chain.heel_ls = float[3](F(w[10]), F(w[11]), F(w[12]));
  chain.toe_ls = float[3](F(w[13]), F(w[14]), F(w[15]));
  // Only the chain's own joints: the kernel reads no slot past its joint_count.
  CROWDIK_UNROLL for (uint i = 0u; i < chain.joint_count; ++i) {
    chain.joint[i] = w[16u + i];
    chain.limit[i] = w[32u + i];
  }
  return chain;
}
JointLimit JointLimitFromWords(uint w[kLimitWords]) {
  return JointLimit(w[0], float[3](F(w[1]), F(w[2]), F(w[3])), float[3](F(w[4]), F(w[5]), F(w[6])),
                    F(w[7]), F(w[8]), F(w[9]), F(w[10]), F(w[11]), F(w[12]), F(w[13]), F(w[14]),
                    F(w[15]), F(w[16]));
}

// LoadRig(): fills info and the records up to the rig's counts, straight from the constants.
#include "rig_load.glsl"
