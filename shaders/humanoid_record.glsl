// The humanoid kernel's output record (humanoid_solver.comp, Records): the body's poses, its
// chains' statuses and its status, word by word. Kernel only: the CPU reference writes the
// caller's three arrays directly. Included after the body's globals, before main.

// Word f of the humanoid's record (CROWDIK_HUMANOID_RECORD_WORDS): 7 per joint (position, then
// rotation), 3 per chain (ChainStatus), 14 for the HumanoidStatus, then zeros. f is a constant
// once the loop that asks is unrolled, so this picks one value without a run-time index.
uint RecordWord(uint f) {
  uint poses = 7u * info.joint_count, chains = 3u * info.chain_count;
  if (f < poses) {
    uint j = f / 7u, k = f % 7u;
    return floatBitsToUint(k < 3u ? bp[j][k] : bq[j][k - 3u]);
  }
  f -= poses;
  if (f < chains) {
    ChainStatus status = chain_status[f / 3u];
    uint k = f % 3u;
    return k == 0u ? status.iterations : k == 1u ? status.flags : floatBitsToUint(status.distance);
  }
  f -= chains;
  if (f == 0u) return flags_out;
  if (f == 1u) return floatBitsToUint(state_out.pelvis_offset);
  if (f < 2u + CROWDIK_MAX_LEGS) return floatBitsToUint(state_out.foot_offset[f - 2u]);
  if (f < 2u + 2u * CROWDIK_MAX_LEGS) return floatBitsToUint(state_out.foot_tilt_x[f - 2u - CROWDIK_MAX_LEGS]);
  if (f < 2u + 3u * CROWDIK_MAX_LEGS) return floatBitsToUint(state_out.foot_tilt_z[f - 2u - 2u * CROWDIK_MAX_LEGS]);
  return 0u;
}
