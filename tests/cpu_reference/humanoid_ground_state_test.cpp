// The ground state in crowdik::cpu::SolveHumanoids: the ground weight, and foot and pelvis
// offsets and sole tilts that follow new ground at most at their speed limits.
#include "humanoid_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

TEST_CASE("Ground weight 0 leaves the pelvis where the animation has it", "[humanoid][grounding]") {
  const Terrain animated_on = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Terrain lower = PlaneTerrain(4.0f, 2.0f, 0.05f, -0.1f);
  const Rig rig = RigFor(lower);
  Frame f = Animate(RigFor(animated_on), animated_on, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  const Solved weighted = Solve(rig, lower, f);
  f.humanoids[0].ground_weight = 0.0f;
  const Solved unweighted = Solve(rig, lower, f);
  std::printf("ground 0.1 m below the animation: pelvis offset %.6f m at weight 1, %.6f m at weight 0\n",
              static_cast<double>(weighted.statuses[0].state.pelvis_offset),
              static_cast<double>(unweighted.statuses[0].state.pelvis_offset));
  CHECK(weighted.statuses[0].state.pelvis_offset == Approx(-0.1).margin(1e-4));
  CHECK(unweighted.statuses[0].state.pelvis_offset == 0.0f);
  CHECK(PoseOf(unweighted, 0, 0).position_ws.y == f.humanoids[0].root_position_ws.y);
  // The feet are still grounded (offsets as with weight 1).
  for (std::uint32_t leg = 0; leg < 2; ++leg)
    CHECK(unweighted.statuses[0].state.foot_offset[leg] == weighted.statuses[0].state.foot_offset[leg]);
}

TEST_CASE("Foot and pelvis offsets change at most max_offset_speed * scale * dt per frame; a held planted foot is flagged",
          "[humanoid][grounding]") {
  const Terrain animated_on = PlaneTerrain(6.0f, 2.0f, 0.05f);
  const Terrain lower = PlaneTerrain(6.0f, 2.0f, 0.05f, -0.12f);
  const Rig rig = RigFor(lower);
  const float scale = GENERATE(1.0f, 0.85f);
  const float dt = 1.0f / 60.0f;
  const float step = rig.info.max_offset_speed * scale * dt;
  const Rig animation_rig = RigFor(animated_on);
  std::vector<GroundState> states(1, GroundState{});
  int limited_frames = 0;
  float worst_excess = -1.0f;
  for (int frame = 0; frame < 12; ++frame) {
    Frame f = Animate(animation_rig, animated_on, {StandingWalker({1.5f, 0.0f}, scale)},
                      static_cast<float>(frame) * dt, dt);
    f.states = states;
    const Solved s = Solve(rig, lower, f);
    const GroundState& in = states[0];
    const GroundState& out = s.statuses[0].state;
    // What the offsets would be without the limit: dt = 0 on the same input.
    Frame unlimited = f;
    unlimited.humanoids[0].dt = 0.0f;
    const GroundState free = Solve(rig, lower, unlimited).statuses[0].state;
    const auto check = [&](float o_in, float o_out, float o_free) {
      const float change = std::abs(o_out - o_in);
      worst_excess = std::max(worst_excess, change - step);
      CHECK(change <= step * 1.0001f);
      if (std::abs(o_free - o_in) > step) {
        ++limited_frames;
        CHECK(change == Approx(step).epsilon(1e-4));  // the limit is active: a full step
      } else {
        CHECK(o_out == o_free);
      }
    };
    // The standing walker's feet are planted: they follow the ground 0.12 m down at the limit
    // too (docs/ALGORITHM.md GroundFeet), flagged FOOT_OFF_GROUND until they are there; the
    // pelvis follows at the limit.
    bool held = false;
    for (std::uint32_t leg = 0; leg < 2; ++leg) {
      check(in.foot_offset[leg], out.foot_offset[leg], free.foot_offset[leg]);
      held = held || out.foot_offset[leg] != free.foot_offset[leg];
    }
    CHECK(((s.statuses[0].flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0) == held);
    check(in.pelvis_offset, out.pelvis_offset, free.pelvis_offset);
    states[0] = out;
  }
  std::printf("speed limit at scale %.2f: step %.6f m/frame, %d limited offsets, largest change beyond the step %.3g m\n",
              static_cast<double>(scale), static_cast<double>(step), limited_frames,
              static_cast<double>(worst_excess));
  CHECK(limited_frames >= 12);  // 0.12 m at <= 0.025 m a frame: 4+ frames of each offset
  CHECK(states[0].pelvis_offset == Approx(-0.12).margin(1e-4));
  for (std::uint32_t leg = 0; leg < 2; ++leg) CHECK(states[0].foot_offset[leg] == Approx(-0.12).margin(1e-4));
}

TEST_CASE("A sole turns to new ground at most max_tilt_speed * dt per frame; a held planted foot is flagged",
          "[humanoid][grounding]") {
  // Standing on level ground (tilt 0), then on a 20 degree slope through the same point: the
  // wanted tilt jumps by sin 20 degrees, 3.4 steps of the limit at 60 fps.
  constexpr float kSlope = 20.0f;
  const float height = 1.5f * std::tan(kSlope * kDegree);
  const Terrain level = PlaneTerrain(4.0f, 2.0f, 0.01f, height);
  const Terrain slope = SlopeTerrain(4.0f, 2.0f, 0.01f, 0.0f, kSlope);
  const Rig rig = RigFor(slope);
  const float dt = 1.0f / 60.0f;
  const float step = rig.info.max_tilt_speed * dt;
  const Walker walker = StandingWalker({1.5f, 0.0f});
  std::vector<GroundState> states = {Solve(RigFor(level), level, Animate(RigFor(level), level, {walker}, 0.0f, 0.0f))
                                         .statuses[0].state};
  int limited = 0;
  Solved last;
  for (int frame = 1; frame <= 12; ++frame) {
    Frame f = Animate(RigFor(level), level, {walker}, 0.0f, dt);
    f.states = states;
    const Solved s = Solve(rig, slope, f);
    Frame unlimited = f;
    unlimited.humanoids[0].dt = 0.0f;
    const GroundState free = Solve(rig, slope, unlimited).statuses[0].state;
    const GroundState& in = states[0];
    const GroundState& out = s.statuses[0].state;
    bool held = false;
    for (std::uint32_t leg = 0; leg < 2; ++leg) {
      const float moved = std::hypot(out.foot_tilt_x[leg] - in.foot_tilt_x[leg], out.foot_tilt_z[leg] - in.foot_tilt_z[leg]);
      const float wanted = std::hypot(free.foot_tilt_x[leg] - in.foot_tilt_x[leg], free.foot_tilt_z[leg] - in.foot_tilt_z[leg]);
      INFO("frame " << frame << " leg " << leg << ": tilt moved " << moved << ", wanted " << wanted << ", step " << step);
      CHECK(moved <= step * 1.0001f);
      if (wanted > step) {
        ++limited;
        held = true;
        CHECK(moved == Approx(step).epsilon(1e-4));
      } else {
        CHECK(out.foot_tilt_x[leg] == free.foot_tilt_x[leg]);
        CHECK(out.foot_tilt_z[leg] == free.foot_tilt_z[leg]);
      }
    }
    // The feet stand a quarter stride ahead of and behind the root, where the slope is 11 cm
    // above and below the level ground: their offsets are held by max_offset_speed too.
    bool offset_held = false;
    for (std::uint32_t leg = 0; leg < 2; ++leg) offset_held = offset_held || out.foot_offset[leg] != free.foot_offset[leg];
    CHECK(((s.statuses[0].flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0) == (held || offset_held));
    states[0] = out;
    last = s;
  }
  std::printf("tilt limit: step %.4f a frame, %d limited foot-frames\n", static_cast<double>(step), limited);
  CHECK(limited == 2 * 3);  // sin 20 deg = 0.342: three full steps, then there
  const glm::vec3 n = TerrainNormal(rig.info, slope.heights, 1.5f, 0.0f);
  // Both there: soles on the slope, nothing held.
  CHECK(last.statuses[0].flags == 0u);
  for (std::uint32_t leg = 0; leg < 2; ++leg) {
    CHECK(states[0].foot_tilt_x[leg] == Approx(n.x).margin(1e-5));
    CHECK(states[0].foot_tilt_z[leg] == Approx(n.z).margin(1e-5));
    CHECK(SoleClearance(rig, slope, last, 0, leg, 1.0f) == Approx(0.0).margin(1e-3));
  }
}
