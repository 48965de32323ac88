// The humanoid kernel's ground stages (humanoid_solver.comp): the terrain's height under a
// point, the speed limits of a foot's offset and tilt, and GroundFeet, DropPelvis and ClampStep
// of docs/ALGORITHM.md "Humanoids", with the float operations of
// cpu_reference/src/humanoid_solver.cpp. Included after the body's globals (bp, bq, h,
// state_in, state_out, flags_out, leg_target, leg_rotation, leg_lift), the rig and Reach, before
// the chain solves.
// The terrain's grid, from the push constants (main).
TerrainGrid grid;

#include "terrain.glsl"

float Height(float x, float z) {
  if (TerrainCell(x, z)) flags_out |= CROWDIK_HUMANOID_OFF_TERRAIN;
  precise float h0 = c_h00 * (1.0 - c_fx) + c_h10 * c_fx;
  precise float h1 = c_h01 * (1.0 - c_fx) + c_h11 * c_fx;
  precise float y = grid.origin_ws[1] + (h0 * (1.0 - c_fz) + h1 * c_fz);
  return y;
}

float LimitChange(float offset, float previous) {
  if (!(h.dt > 0.0)) return offset;
  precise float step = info.max_offset_speed * h.scale * h.dt;
  precise float low = previous - step;
  precise float high = previous + step;
  return Min(Max(offset, low), high);
}

// LimitTilt of cpu_reference/src/humanoid_solver.cpp.
vec3 LimitTilt(uint leg, vec3 normal, out bool held) {
  held = false;
  if (h.dt > 0.0) {
    precise float step = info.max_tilt_speed * h.dt;
    float px = state_in.foot_tilt_x[leg], pz = state_in.foot_tilt_z[leg];
    precise float dx = normal.x - px;
    precise float dz = normal.z - pz;
    precise float len = sqrt(dx * dx + dz * dz);
    if (len > step) {
      precise float k = step / len;
      precise float nx = px + dx * k;
      precise float nz = pz + dz * k;
      precise float ny = sqrt(Max(1.0 - (nx * nx + nz * nz), 0.0));
      normal = vec3(nx, ny, nz);
      held = true;
    }
  }
  state_out.foot_tilt_x[leg] = normal.x;
  state_out.foot_tilt_z[leg] = normal.z;
  return normal;
}

void GroundFeet() {
  const vec3 up = vec3(0.0, 1.0, 0.0);
  CROWDIK_UNROLL for (uint leg = 0u; leg < info.leg_count; ++leg) {
    RigChain chain = rig_chains[leg];
    vec3 t = V3(Target(leg).position_ws);
    vec4 foot = bq[chain.joint[chain.effector]];
    precise vec3 heel_ls = V3(chain.heel_ls) * h.scale;
    precise vec3 toe_ls = V3(chain.toe_ls) * h.scale;
    vec3 heel_animated = QuatRotate(foot, heel_ls);
    vec3 toe_animated = QuatRotate(foot, toe_ls);
    precise float lift = (t.y - h.floor_y[leg]) + Min(heel_animated.y, toe_animated.y);
    precise float planted_below = 1e-3 * h.scale;
    if (!(lift > planted_below)) lift = 0.0;
    vec3 normal = TerrainNormal(t.x, t.z);
    precise float heel_ax = t.x + heel_animated.x;
    precise float heel_az = t.z + heel_animated.z;
    precise float toe_ax = t.x + toe_animated.x;
    precise float toe_az = t.z + toe_animated.z;
    vec3 under_heel = TerrainNormal(heel_ax, heel_az);
    vec3 under_toe = TerrainNormal(toe_ax, toe_az);
    if (under_heel.y > normal.y) normal = under_heel;
    if (under_toe.y > normal.y) normal = under_toe;
    if (normal.y < info.max_ankle_cos) {
      vec3 across = SafeNormalize(vec3(normal.x, 0.0, normal.z), vec3(1.0, 0.0, 0.0));
      precise float nx = across.x * info.max_ankle_sin;
      precise float nz = across.z * info.max_ankle_sin;
      normal = vec3(nx, info.max_ankle_cos, nz);
    }
    if (lift > 0.0) {
      precise float fade = info.tilt_fade_height * h.scale;
      precise float tilt = Max(1.0 - lift / fade, 0.0);
      precise float tilted_y = 1.0 + (normal.y - 1.0) * tilt;
      precise vec3 tilted = vec3(normal.x * tilt, tilted_y, normal.z * tilt);
      normal = SafeNormalize(tilted, up);
    }
    bool tilt_held;
    normal = LimitTilt(leg, normal, tilt_held);
    vec4 grounded = QuatMul(SwingBetween(up, normal), foot);
    vec3 heel = QuatRotate(grounded, heel_ls);
    vec3 toe = QuatRotate(grounded, toe_ls);
    precise float heel_x = t.x + heel.x;
    precise float heel_z = t.z + heel.z;
    precise float toe_x = t.x + toe.x;
    precise float toe_z = t.z + toe.z;
    precise float on_heel = Height(heel_x, heel_z) - heel.y;
    precise float on_toe = Height(toe_x, toe_z) - toe.y;
    precise float offset = Max(on_heel, on_toe) + lift - t.y;
    float limited = LimitChange(offset, state_in.foot_offset[leg]);
    precise float on_ground = offset - lift;
    if ((lift == 0.0 && (limited != offset || tilt_held)) || limited < on_ground)
      flags_out |= CROWDIK_HUMANOID_FOOT_OFF_GROUND;
    offset = limited;
    state_out.foot_offset[leg] = offset;
    precise float y = t.y + offset;
    leg_target[leg] = vec3(t.x, y, t.z);
    leg_rotation[leg] = grounded;
    leg_lift[leg] = lift;
  }
}

// PelvisVote of the CPU reference: how high a leg would put the pelvis.
float PelvisVote(uint leg) {
  float offset = state_out.foot_offset[leg];
  RigChain chain = rig_chains[leg];
  precise vec3 to = V3(Target(leg).position_ws) - bp[chain.joint[0]];
  precise float reach = 0.995 * (info.soft_reach * Reach(chain));
  precise float across = to.x * to.x + to.z * to.z;
  precise float room = to.y + sqrt(Max(reach * reach - across, 0.0));
  if (leg_lift[leg] == 0.0) room = Min(room, 0.0);
  precise float vote = offset + room;
  return vote;
}

void DropPelvis() {
  float drop = 0.0;
  float lowest = 0.0;
  bool planted = info.leg_count == 0u;
  CROWDIK_UNROLL for (uint leg = 0u; leg < info.leg_count; ++leg) {
    float vote = PelvisVote(leg);
    float offset = state_out.foot_offset[leg];
    drop = leg == 0u ? vote : Min(drop, vote);
    lowest = leg == 0u ? offset : Min(lowest, offset);
    planted = planted || leg_lift[leg] == 0.0;
  }
  if (!planted) drop = lowest;
  precise float floor_drop = -(info.max_pelvis_drop * h.scale);
  precise float ceiling = info.max_step * h.scale;
  precise float weighted = Min(Max(drop, floor_drop), ceiling) * h.ground_weight;
  drop = LimitChange(weighted, state_in.pelvis_offset);
  if (h.dt > 0.0) {
    precise float rise = state_in.pelvis_offset + 0.5 * (info.max_offset_speed * h.scale * h.dt);
    drop = Min(drop, rise);
  }
  state_out.pelvis_offset = drop;
  CROWDIK_UNROLL for (uint j = 0u; j < info.joint_count; ++j) {
    precise float y = bp[j].y + drop;
    bp[j].y = y;
  }
}

void ClampStep() {
  precise float bound = state_out.pelvis_offset + info.max_step * h.scale;
  CROWDIK_UNROLL for (uint leg = 0u; leg < info.leg_count; ++leg) {
    if (state_out.foot_offset[leg] > bound) {
      flags_out |= CROWDIK_HUMANOID_STEP_TOO_HIGH;
      state_out.foot_offset[leg] = bound;
      precise float y = Target(leg).position_ws[1] + bound;
      leg_target[leg].y = y;
    }
  }
}
