// The humanoid kernel's rig (humanoid_solver.comp), built from the specialisation constants
// (layout.h, CROWDIK_SPEC_*; rig_constants.glsl) into the same records as the CPU reference's
// Rig. Kernel only: the CPU reads its Rig directly. Included after rig_constants.glsl, with V3.

// The rig, from the specialisation constants: the same records as the CPU reference's Rig.
RigInfo info;
RigJoint rig_joints[CROWDIK_MAX_RIG_JOINTS];
RigChain rig_chains[CROWDIK_MAX_RIG_CHAINS];
const uint limit_count = CROWDIK_MAX_RIG_LIMITS;  // the rig's own count is checked at creation
JointLimit rig_limits[CROWDIK_MAX_RIG_LIMITS];

float F(uint bits) { return uintBitsToFloat(bits); }
// Words per record of the rig arrays (layout.h checks the totals against the C++ sizes).
const uint kJointWords = CROWDIK_SPEC_RIG_JOINTS_WORDS / CROWDIK_MAX_RIG_JOINTS;
const uint kChainWords = CROWDIK_SPEC_RIG_CHAINS_WORDS / CROWDIK_MAX_RIG_CHAINS;
const uint kLimitWords = CROWDIK_SPEC_RIG_LIMITS_WORDS / CROWDIK_MAX_RIG_LIMITS;

void LoadRig() {
  LoadRigWords();
  uint w[CROWDIK_SPEC_RIG_INFO_WORDS] = rig_info_words;
  info = RigInfo(w[0], w[1], w[2], w[3], F(w[4]), F(w[5]), F(w[6]), F(w[7]), F(w[8]), F(w[9]),
                 F(w[10]), F(w[11]));
  CROWDIK_UNROLL for (uint j = 0u; j < info.joint_count; ++j) {
    uint k = j * kJointWords;
    rig_joints[j].parent = rig_joints_words[k];
    rig_joints[j].offset_ls = float[3](F(rig_joints_words[k + 1u]), F(rig_joints_words[k + 2u]),
                                       F(rig_joints_words[k + 3u]));
    rig_joints[j].chain = rig_joints_words[k + 4u];
  }
  CROWDIK_UNROLL for (uint c = 0u; c < info.chain_count; ++c) {
    uint k = c * kChainWords;
    RigChain chain;
    chain.role = rig_chains_words[k];
    chain.joint_count = rig_chains_words[k + 1u];
    chain.effector = rig_chains_words[k + 2u];
    chain.max_iterations = rig_chains_words[k + 3u];
    chain.tolerance = F(rig_chains_words[k + 4u]);
    chain.weight = F(rig_chains_words[k + 5u]);
    chain.pole_weight = F(rig_chains_words[k + 6u]);
    CROWDIK_UNROLL for (uint a = 0u; a < 3u; ++a) {
      chain.pole_ms[a] = F(rig_chains_words[k + 7u + a]);
      chain.heel_ls[a] = F(rig_chains_words[k + 10u + a]);
      chain.toe_ls[a] = F(rig_chains_words[k + 13u + a]);
    }
    CROWDIK_UNROLL for (uint i = 0u; i < CROWDIK_MAX_RIG_CHAIN_JOINTS; ++i) {
      chain.joint[i] = rig_chains_words[k + 16u + i];
      chain.limit[i] = rig_chains_words[k + 32u + i];
    }
    rig_chains[c] = chain;
  }
  // Only the limits that some chain joint refers to are used; the compiler drops the others.
  CROWDIK_UNROLL for (uint l = 0u; l < CROWDIK_MAX_RIG_LIMITS; ++l) {
    uint b = l * kLimitWords;
    rig_limits[l].type = rig_limits_words[b];
    rig_limits[l].axis_ls = float[3](F(rig_limits_words[b + 1u]), F(rig_limits_words[b + 2u]),
                                     F(rig_limits_words[b + 3u]));
    rig_limits[l].reference_ls = float[3](F(rig_limits_words[b + 4u]), F(rig_limits_words[b + 5u]),
                                          F(rig_limits_words[b + 6u]));
    rig_limits[l].hinge_min_cos = F(rig_limits_words[b + 7u]);
    rig_limits[l].hinge_min_sin = F(rig_limits_words[b + 8u]);
    rig_limits[l].hinge_max_cos = F(rig_limits_words[b + 9u]);
    rig_limits[l].hinge_max_sin = F(rig_limits_words[b + 10u]);
    rig_limits[l].cone_cos = F(rig_limits_words[b + 11u]);
    rig_limits[l].cone_sin = F(rig_limits_words[b + 12u]);
    rig_limits[l].twist_min_half_cos = F(rig_limits_words[b + 13u]);
    rig_limits[l].twist_min_half_sin = F(rig_limits_words[b + 14u]);
    rig_limits[l].twist_max_half_cos = F(rig_limits_words[b + 15u]);
    rig_limits[l].twist_max_half_sin = F(rig_limits_words[b + 16u]);
  }
}
