// The ground state in crowdik::cpu::SolveHumanoids: the ground weight, and foot and pelvis
// offsets and sole tilts that follow new ground at most at their speed limits.
#include "humanoid_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

TEST_CASE("Ground weight 0 leaves the pelvis where the animation has it", "[humanoid][grounding]") {
  const Terrain animated_on = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Terrain lower = PlaneTerrain(4.0f, 2.0f, 0.05f, -0.1f);
  const Rig rig = DefaultHumanoidRig();
  Frame f = Animate(DefaultHumanoidRig(), animated_on, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  const Solved weighted = Solve(rig, lower, f);
  f.humanoids[0].ground_weight = 0.0f;
  const Solved unweighted = Solve(rig, lower, f);
  std::printf(
      "ground 0.1 m below the animation: pelvis offset %.6f m at weight 1, %.6f m at weight 0\n",
      static_cast<double>(weighted.statuses[0].state.pelvis_offset),
      static_cast<double>(unweighted.statuses[0].state.pelvis_offset));
  CHECK(weighted.statuses[0].state.pelvis_offset == Approx(-0.1).margin(1e-4));
  CHECK(unweighted.statuses[0].state.pelvis_offset == 0.0f);
  CHECK(PoseOf(unweighted, 0, 0).position_ws.y == f.humanoids[0].root_position_ws.y);
  // The feet are still grounded (offsets as with weight 1).
  for (std::uint32_t leg = 0; leg < 2; ++leg)
    CHECK(unweighted.statuses[0].state.foot_offset[leg] ==
          weighted.statuses[0].state.foot_offset[leg]);
}

TEST_CASE(
    "Foot and pelvis offsets change at most max_offset_speed * scale * dt per frame; a held "
    "planted foot is flagged",
    "[humanoid][grounding]") {
  const Terrain animated_on = PlaneTerrain(6.0f, 2.0f, 0.05f);
  const Terrain lower = PlaneTerrain(6.0f, 2.0f, 0.05f, -0.12f);
  const Rig rig = DefaultHumanoidRig();
  const float scale = GENERATE(1.0f, 0.85f);
  const float dt = 1.0f / 60.0f;
  const float step = rig.info.max_offset_speed * scale * dt;
  const Rig animation_rig = DefaultHumanoidRig();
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
  std::printf(
      "speed limit at scale %.2f: step %.6f m/frame, %d limited offsets, largest change beyond the "
      "step %.3g m\n",
      static_cast<double>(scale), static_cast<double>(step), limited_frames,
      static_cast<double>(worst_excess));
  CHECK(limited_frames >= 12);  // 0.12 m at <= 0.025 m a frame: 4+ frames of each offset
  CHECK(states[0].pelvis_offset == Approx(-0.12).margin(1e-4));
  for (std::uint32_t leg = 0; leg < 2; ++leg)
    CHECK(states[0].foot_offset[leg] == Approx(-0.12).margin(1e-4));
}

TEST_CASE(
    "A sole turns to new ground at most max_tilt_speed * dt per frame; a held planted foot is "
    "flagged",
    "[humanoid][grounding]") {
  // Standing on level ground (tilt 0), then on a 20 degree slope through the same point: the
  // wanted tilt jumps by sin 20 degrees, 3.4 steps of the limit at 60 fps.
  constexpr float kSlope = 20.0f;
  const float height = 1.5f * std::tan(kSlope * kDegree);
  const Terrain level = PlaneTerrain(4.0f, 2.0f, 0.01f, height);
  const Terrain slope = SlopeTerrain(4.0f, 2.0f, 0.01f, 0.0f, kSlope);
  const Rig rig = DefaultHumanoidRig();
  const float dt = 1.0f / 60.0f;
  const float step = rig.info.max_tilt_speed * dt;
  const Walker walker = StandingWalker({1.5f, 0.0f});
  std::vector<GroundState> states = {
      Solve(DefaultHumanoidRig(), level, Animate(DefaultHumanoidRig(), level, {walker}, 0.0f, 0.0f))
          .statuses[0]
          .state};
  int limited = 0;
  Solved last;
  for (int frame = 1; frame <= 12; ++frame) {
    Frame f = Animate(DefaultHumanoidRig(), level, {walker}, 0.0f, dt);
    f.states = states;
    const Solved s = Solve(rig, slope, f);
    Frame unlimited = f;
    unlimited.humanoids[0].dt = 0.0f;
    const GroundState free = Solve(rig, slope, unlimited).statuses[0].state;
    const GroundState& in = states[0];
    const GroundState& out = s.statuses[0].state;
    bool held = false;
    for (std::uint32_t leg = 0; leg < 2; ++leg) {
      const float moved = std::hypot(out.foot_tilt_x[leg] - in.foot_tilt_x[leg],
                                     out.foot_tilt_z[leg] - in.foot_tilt_z[leg]);
      const float wanted = std::hypot(free.foot_tilt_x[leg] - in.foot_tilt_x[leg],
                                      free.foot_tilt_z[leg] - in.foot_tilt_z[leg]);
      INFO("frame " << frame << " leg " << leg << ": tilt moved " << moved << ", wanted " << wanted
                    << ", step " << step);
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
    for (std::uint32_t leg = 0; leg < 2; ++leg)
      offset_held = offset_held || out.foot_offset[leg] != free.foot_offset[leg];
    CHECK(((s.statuses[0].flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0) == (held || offset_held));
    states[0] = out;
    last = s;
  }
  std::printf("tilt limit: step %.4f a frame, %d limited foot-frames\n", static_cast<double>(step),
              limited);
  CHECK(limited == 2 * 3);  // sin 20 deg = 0.342: three full steps, then there
  const glm::vec3 n = TerrainNormal(slope, 1.5f, 0.0f);
  // Both there: soles on the slope, nothing held.
  CHECK(last.statuses[0].flags == 0u);
  for (std::uint32_t leg = 0; leg < 2; ++leg) {
    CHECK(states[0].foot_tilt_x[leg] == Approx(n.x).margin(1e-5));
    CHECK(states[0].foot_tilt_z[leg] == Approx(n.z).margin(1e-5));
    CHECK(SoleClearance(rig, slope, last, 0, leg, 1.0f) == Approx(0.0).margin(1e-3));
  }
}

TEST_CASE(
    "A HumanoidSession carries each frame's ground states to the next, as feeding them by hand "
    "does",
    "[humanoid][grounding]") {
  const Terrain t = StairsTerrain(6.0f, 4.0f, 0.02f, 1.0f, 8, 0.15f, 0.3f);
  const Rig& rig = DefaultHumanoidRig();
  const std::vector<Walker> walkers = {StandingWalker({0.8f, -0.5f}),
                                       StandingWalker({1.0f, 0.5f}, 0.9f)};
  const float dt = 1.0f / 60.0f;
  HumanoidSession session(rig, t, walkers.size());
  const GroundState zero{};
  for (const GroundState& s : session.states()) CHECK(std::memcmp(&s, &zero, sizeof(s)) == 0);
  Solved by_session = Solve(rig, t, Animate(rig, t, walkers, 0.0f, 0.0f));
  std::vector<GroundState> by_hand(walkers.size(), GroundState{});
  std::size_t moved = 0;
  for (int frame = 0; frame < 40; ++frame) {
    Frame f = Animate(rig, t, walkers, static_cast<float>(frame) * dt, frame == 0 ? 0.0f : dt);
    f.states = by_hand;
    const Solved hand = Solve(rig, t, f);
    REQUIRE_FALSE(cpu::SolveHumanoids(session, {f.humanoids, f.locals, f.targets},
                                      {by_session.poses, by_session.chains, by_session.statuses}));
    CHECK(std::memcmp(hand.poses.data(), by_session.poses.data(),
                      hand.poses.size() * sizeof(JointPose)) == 0);
    CHECK(std::memcmp(hand.statuses.data(), by_session.statuses.data(),
                      hand.statuses.size() * sizeof(HumanoidStatus)) == 0);
    for (std::size_t h = 0; h < walkers.size(); ++h) {
      by_hand[h] = hand.statuses[h].state;
      CHECK(std::memcmp(&session.states()[h], &by_hand[h], sizeof(GroundState)) == 0);
      moved += by_hand[h].pelvis_offset != 0.0f;
    }
  }
  CHECK(moved > 0);  // the stairs moved the pelvis: the states carried something
  // Driven by hand: a teleported humanoid starts again from GroundState{}.
  session.states()[1] = GroundState{};
  CHECK(session.Batch({}).states[1].pelvis_offset == 0.0f);
  // A solved frame of another size is refused, the states kept.
  const std::vector<HumanoidStatus> three(3);
  const Error wrong = session.Advance(three);
  CHECK(wrong.code == ErrorCode::kInvalidInput);
  CHECK_THAT(wrong.message, Catch::Contains("2 humanoids") && Catch::Contains("3 statuses"));
  CHECK(std::memcmp(&session.states()[0], &by_hand[0], sizeof(GroundState)) == 0);
}
