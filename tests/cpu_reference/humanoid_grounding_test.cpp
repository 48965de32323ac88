// Edge cases of grounding in crowdik::cpu::SolveHumanoids: platforms, lifted feet, steps down
// deeper than the leg, the terrain's edge, a heightfield of one cell.
#include "humanoid_test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <numbers>

namespace {

// The knee's offset from the hip-ankle line of leg chain c.
glm::vec3 KneeOffset(const Rig& rig, const Solved& s, std::size_t h, std::uint32_t c) {
  const RigChain& chain = rig.chains[c];
  const glm::vec3 hip = s.poses[h * rig.joints.size() + chain.joint[0]].position_ws;
  const glm::vec3 knee = s.poses[h * rig.joints.size() + chain.joint[1]].position_ws;
  const glm::vec3 ankle = s.poses[h * rig.joints.size() + chain.joint[chain.effector]].position_ws;
  const glm::vec3 u = glm::normalize(ankle - hip);
  const glm::vec3 k = knee - hip;
  return k - u * glm::dot(k, u);
}

// A terrain whose heights in the box |x - cx| <= hx, |z - cz| <= hz are set to `height`.
Terrain WithBox(Terrain t, float cx, float cz, float hx, float hz, float height) {
  for (std::uint32_t iz = 0; iz < t.samples_z; ++iz)
    for (std::uint32_t ix = 0; ix < t.samples_x; ++ix) {
      const float x = t.origin_ws.x + static_cast<float>(ix) * t.cell;
      const float z = t.origin_ws.z + static_cast<float>(iz) * t.cell;
      if (std::abs(x - cx) <= hx && std::abs(z - cz) <= hz)
        t.heights[std::size_t{iz} * t.samples_x + ix] = height;
    }
  return t;
}

}  // namespace

// ---- SolveHumanoids edge cases ----------------------------------------------------------------

TEST_CASE("A platform under one foot folds that leg, knee forward, up to max_step",
          "[humanoid][grounding]") {
  const Rig& base = DefaultHumanoidRig();
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.01f);
  const Walker walker = StandingWalker({1.5f, 0.0f});
  const Frame f = Animate(DefaultHumanoidRig(), flat, {walker}, 0.0f, 0.0f);
  const std::uint32_t leg_l = ChainOf("leg_l"), leg_r = ChainOf("leg_r");
  const HumanoidTarget target = f.targets[leg_l];
  REQUIRE(target.position_ws.y == Approx(0.08).margin(1e-6));  // planted: no lift at time 0
  const float max_step = base.info.max_step * walker.scale;
  const float platform = GENERATE(0.15f, 0.3f, 0.44f, 0.6f);
  const Terrain t =
      WithBox(flat, target.position_ws.x, target.position_ws.z, 0.3f, 0.06f, platform);
  const Rig rig = DefaultHumanoidRig();
  const Solved s = Solve(rig, t, f);
  const HumanoidStatus& status = s.statuses[0];
  const float offset = status.state.foot_offset[leg_l];
  const glm::vec3 knee_offset = KneeOffset(rig, s, 0, leg_l);
  const glm::vec3 ankle = PoseOf(s, 0, JointId("foot_l")).position_ws;
  const float clearance = SoleClearance(rig, t, s, 0, leg_l, walker.scale);
  std::printf(
      "platform %.2f m: foot offset %.6f m, knee %.4f m ahead of the hip-ankle line, sole "
      "clearance %.6f m, flags %u, leg flags %u\n",
      static_cast<double>(platform), static_cast<double>(offset),
      static_cast<double>(knee_offset.x), static_cast<double>(clearance), status.flags,
      s.chains[leg_l].flags);
  CHECK(knee_offset.x > 0.02f);  // forward is +x for heading 0
  CHECK(std::abs(knee_offset.z) < 0.2f * knee_offset.x);
  const glm::vec3 leg_target = target.position_ws + glm::vec3(0.0f, offset, 0.0f);
  const float gap = glm::length(ankle - leg_target);
  // The chain status tells the truth about the gap, whether the leg reached or not.
  CHECK(s.chains[leg_l].distance == Approx(gap).margin(1e-5));
  CHECK(status.state.pelvis_offset == 0.0f);  // the other foot is on the animation's floor
  CHECK(SoleClearance(rig, t, s, 0, leg_r, walker.scale) == Approx(0.0).margin(1e-3));
  // The leg's thigh cone (100 degrees from down) lets the folded leg lift the ankle about 0.43 m
  // above its animated target at this hip height: below that the foot stands on the platform.
  const bool within_thigh_cone = platform <= 0.35f;
  if (within_thigh_cone) {
    CHECK((s.chains[leg_l].flags & CROWDIK_STATUS_REACHED) != 0);
    CHECK(gap <= base.chains[leg_l].tolerance * walker.scale * 1.001f);
  } else {
    // The thigh is held by its cone: flagged LIMITED, the ankle short of its target.
    CHECK((s.chains[leg_l].flags & CROWDIK_STATUS_LIMITED) != 0);
  }
  if (platform <= max_step) {
    CHECK((status.flags & CROWDIK_HUMANOID_STEP_TOO_HIGH) == 0);
    CHECK(offset == Approx(platform).margin(1e-4));
    CHECK(clearance == Approx(0.0).margin(within_thigh_cone ? 1e-3 : gap + 1e-3));
  } else {
    // Documented (humanoid.h): a foot climbs at most max_step; the step is flagged, the foot
    // stays inside the platform.
    CHECK((status.flags & CROWDIK_HUMANOID_STEP_TOO_HIGH) != 0);
    CHECK(offset == max_step);
    CHECK(clearance == Approx(max_step - platform).margin(gap + 1e-3));
    CHECK(clearance < 0.0f);
  }
  CHECK((status.flags & CROWDIK_HUMANOID_OFF_TERRAIN) == 0);
}

TEST_CASE(
    "Each foot's floor says where its animation has the ground: a lifted foot keeps its lift above "
    "it",
    "[humanoid][grounding]") {
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.01f);
  const Walker walker = StandingWalker({1.5f, 0.0f});
  Frame f = Animate(DefaultHumanoidRig(), flat, {walker}, 0.0f, 0.0f);
  const char* side = GENERATE("leg_l", "leg_r");
  const std::uint32_t leg = ChainOf(side), other = 1u - leg;
  const float box = 0.15f, lift = 0.05f;
  glm::vec3& target = f.targets[leg].position_ws;
  const Terrain t = WithBox(flat, target.x + 0.06f, target.z, 0.3f, 0.06f, box);
  const Rig rig = DefaultHumanoidRig();
  REQUIRE(f.humanoids[0].floor_y[leg] == 0.0f);
  target.y += lift;  // the animation lifts the foot 5 cm above its floor
  // A walk made on flat ground: grounding carries the lift onto the box.
  const Solved on_flat = Solve(rig, t, f);
  // An animation that already has the box under this foot: its floor there is the box's top,
  // so grounding adds nothing and the foot stays where the animation holds it.
  f.humanoids[0].floor_y[leg] = box;
  target.y += box;
  const Solved knows_box = Solve(rig, t, f);
  const glm::vec3 ankle =
      PoseOf(knows_box, 0, rig.chains[leg].joint[rig.chains[leg].effector]).position_ws;
  std::printf(
      "%s lifted over a %.2f m box: offset %.6f m with the flat floor, %.6f m with the "
      "box as its floor, ankle %.6f m from its target, sole %.6f m above the box\n",
      side, static_cast<double>(box),
      static_cast<double>(on_flat.statuses[0].state.foot_offset[leg]),
      static_cast<double>(knows_box.statuses[0].state.foot_offset[leg]),
      static_cast<double>(glm::length(ankle - target)),
      static_cast<double>(SoleClearance(rig, t, knows_box, 0, leg, walker.scale)));
  CHECK(on_flat.statuses[0].state.foot_offset[leg] == Approx(box).margin(1e-5));
  CHECK(knows_box.statuses[0].state.foot_offset[leg] == Approx(0.0).margin(1e-5));
  CHECK(glm::length(ankle - target) <= rig.chains[leg].tolerance * 1.001f);
  CHECK(SoleClearance(rig, t, on_flat, 0, leg, walker.scale) == Approx(lift).margin(1e-3));
  CHECK(SoleClearance(rig, t, knows_box, 0, leg, walker.scale) == Approx(lift).margin(1e-3));
  // The other foot, planted on its own (flat) floor, is not moved; neither moves the pelvis.
  for (const Solved* s : {&on_flat, &knows_box}) {
    CHECK(s->statuses[0].state.foot_offset[other] == Approx(0.0).margin(1e-6));
    CHECK(SoleClearance(rig, t, *s, 0, other, walker.scale) == Approx(0.0).margin(1e-3));
    CHECK(s->statuses[0].state.pelvis_offset == Approx(0.0).margin(1e-6));
  }
}

TEST_CASE(
    "A lifted foot tilts to the ground less the higher it is, not at all from tilt_fade_height",
    "[humanoid][grounding]") {
  constexpr float kSlope = 20.0f;
  const Terrain t = SlopeTerrain(4.0f, 2.0f, 0.01f, 0.0f, kSlope);
  // The rule at a fade height of 5 cm: lifts up to twice that, which a standing leg reaches.
  Rig rig = DefaultHumanoidRig();
  rig.info.tilt_fade_height = 0.05f;
  const float fade = rig.info.tilt_fade_height;
  const float lift = GENERATE_COPY(0.0f, 0.25f * fade, 0.5f * fade, fade, 2.0f * fade);
  // Animated on a level floor at the slope's height under the walker, so that both feet are
  // planted at lift 0: the left one is then lifted.
  const Terrain level = PlaneTerrain(4.0f, 2.0f, 0.01f, 1.5f * std::tan(kSlope * kDegree));
  Frame f = Animate(DefaultHumanoidRig(), level, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  const std::uint32_t leg_l = ChainOf("leg_l");
  f.targets[leg_l].position_ws.y += lift;
  const Solved s = Solve(rig, t, f);
  const glm::quat foot = PoseOf(s, 0, JointId("foot_l")).rotation_ws;
  const double tilt =
      std::acos(std::clamp(static_cast<double>((foot * glm::vec3(0, 1, 0)).y), -1.0, 1.0)) /
      kDegree;
  // The normal blended toward up by (1 - lift / fade), in double.
  const double w = std::max(1.0 - static_cast<double>(lift) / static_cast<double>(fade), 0.0);
  const double slope = static_cast<double>(kSlope) * std::numbers::pi / 180.0;
  const double expected =
      std::atan2(w * std::sin(slope), 1.0 + w * (std::cos(slope) - 1.0)) * 180.0 / std::numbers::pi;
  std::printf("foot lifted %.4f m on a %.0f degree slope: sole tilt %.4f deg, expected %.4f deg\n",
              static_cast<double>(lift), static_cast<double>(kSlope), tilt, expected);
  CHECK(tilt == Approx(expected).margin(0.01));
  CHECK(SoleClearance(rig, t, s, 0, leg_l, 1.0f) == Approx(lift).margin(1e-3));
}

TEST_CASE(
    "A step down deeper than the leg: the leg stretches, softened and flagged, the pelvis drops at "
    "most max_pelvis_drop",
    "[humanoid][grounding]") {
  const Rig& base = DefaultHumanoidRig();
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.01f);
  const float scale = GENERATE(1.0f, 0.9f);
  const Walker walker = StandingWalker({1.5f, 0.0f}, scale);
  const Frame f = Animate(DefaultHumanoidRig(), flat, {walker}, 0.0f, 0.0f);
  const std::uint32_t leg_l = ChainOf("leg_l"), leg_r = ChainOf("leg_r");
  const glm::vec3 target = f.targets[leg_l].position_ws;
  const float depth = 1.5f;
  const Terrain t = WithBox(flat, target.x, target.z, 0.3f, 0.06f, -depth);
  const Rig rig = DefaultHumanoidRig();
  const Solved s = Solve(rig, t, f);
  const HumanoidStatus& status = s.statuses[0];
  const glm::vec3 hip = PoseOf(s, 0, JointId("thigh_l")).position_ws;
  const glm::vec3 ankle = PoseOf(s, 0, JointId("foot_l")).position_ws;
  const float reach = (glm::length(base.joints[JointId("calf_l")].offset_ls) +
                       glm::length(base.joints[JointId("foot_l")].offset_ls)) *
                      scale;
  const glm::vec3 grounded = target + glm::vec3(0.0f, status.state.foot_offset[leg_l], 0.0f);
  const float off_line = std::acos(std::clamp(
      glm::dot(glm::normalize(ankle - hip), glm::normalize(grounded - hip)), -1.0f, 1.0f));
  std::printf(
      "step down %.1f m at scale %.2f: foot offset %.6f m, pelvis offset %.6f m, hip-ankle %.6f "
      "of reach %.6f m, %.3f deg off the target line, leg flags %u\n",
      static_cast<double>(depth), static_cast<double>(scale),
      static_cast<double>(status.state.foot_offset[leg_l]),
      static_cast<double>(status.state.pelvis_offset),
      static_cast<double>(glm::length(ankle - hip)), static_cast<double>(reach),
      static_cast<double>(off_line / kDegree), s.chains[leg_l].flags);
  CHECK(status.state.foot_offset[leg_l] == Approx(-depth).margin(1e-4));
  CHECK(status.state.pelvis_offset == -(base.info.max_pelvis_drop * scale));
  CHECK(PoseOf(s, 0, 0).position_ws.y ==
        f.humanoids[0].root_position_ws.y + status.state.pelvis_offset);
  // SoftenReach pulls the target in to just short of the reach: flagged, solved toward it.
  CHECK((status.flags & CROWDIK_HUMANOID_FOOT_UNREACHED) != 0);
  const float start = rig.info.soft_reach * reach, w = reach - start;
  const float soft = reach - w * w / (w + (glm::length(grounded - hip) - start));
  INFO("softened hip-target distance " << soft << " m");
  CHECK((s.chains[leg_l].flags & CROWDIK_STATUS_UNREACHABLE) == 0);
  // The stretched leg keeps its bones (the knee hinge's 3 degree minimum bends it slightly).
  const float shin = glm::length(ankle - PoseOf(s, 0, JointId("calf_l")).position_ws);
  const float rest_shin = glm::length(base.joints[JointId("foot_l")].offset_ls) * scale;
  INFO("shin " << shin << " m, rest " << rest_shin << " m");
  CHECK(shin == Approx(rest_shin).epsilon(1e-4));
  // Nearly straight, toward the softened target: FABRIK closes in slowly on a leg this
  // straight, within 0.5 % of its reach in the 32 iterations.
  CHECK(glm::length(ankle - hip) >= reach * 0.995f);
  CHECK(glm::length(ankle - hip) <= soft + rig.chains[leg_l].tolerance * scale);
  CHECK(off_line < 2.0f * kDegree);
  CHECK((s.chains[leg_r].flags & CROWDIK_STATUS_UNREACHABLE) == 0);
  CHECK((s.chains[leg_r].flags & CROWDIK_STATUS_REACHED) != 0);
}

TEST_CASE("A humanoid off the terrain's edge is flagged, finite, on the edge height",
          "[humanoid][grounding]") {
  const Terrain t = SlopeTerrain(2.0f, 2.0f, 0.05f, 0.5f, 8.0f);
  const Rig rig = DefaultHumanoidRig();
  const std::vector<Walker> walkers{StandingWalker({1.0f, 0.0f}), StandingWalker({2.6f, 0.0f}),
                                    StandingWalker({40.0f, -30.0f}), StandingWalker({1.0f, 1.05f})};
  const Frame f = Animate(rig, t, walkers, 0.0f, 0.0f);
  const Solved s = Solve(rig, t, f);
  CHECK((s.statuses[0].flags & CROWDIK_HUMANOID_OFF_TERRAIN) == 0);
  for (std::size_t h = 1; h < walkers.size(); ++h) {
    INFO("walker " << h);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_OFF_TERRAIN) != 0);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_INVALID) == 0);
  }
  for (std::size_t h = 0; h < walkers.size(); ++h)
    for (std::uint32_t leg = 0; leg < 2; ++leg) {
      INFO("walker " << h << " leg " << leg);
      // Both feet planted at time 0: on the (edge-extended) ground.
      CHECK(SoleClearance(rig, t, s, h, leg, 1.0f) == Approx(0.0).margin(1e-3));
    }
  for (const JointPose& p : s.poses) {
    CHECK(Finite(p.position_ws));
    CHECK(Finite(p.rotation_ws));
  }
  for (const HumanoidStatus& st : s.statuses) {
    CHECK(std::isfinite(st.state.pelvis_offset));
    for (float o : st.state.foot_offset) CHECK(std::isfinite(o));
  }
}

TEST_CASE("A heightfield of one cell grounds feet on its plane", "[humanoid][grounding]") {
  Terrain t;
  t.origin_ws = glm::vec3(-2.0f, 0.3f, -2.0f);
  t.cell = 6.0f;
  t.heights = {0.0f, 0.6f, 0.0f, 0.6f};  // a 0.1 slope along x
  const Rig rig = DefaultHumanoidRig();
  const Frame f = Animate(rig, t, {StandingWalker({1.0f, 0.0f})}, 0.0f, 0.0f);
  const Solved s = Solve(rig, t, f);
  CHECK(s.statuses[0].flags == 0);
  const double a = std::atan(0.1);
  const glm::vec3 normal(static_cast<float>(-std::sin(a)), static_cast<float>(std::cos(a)), 0.0f);
  for (std::uint32_t leg = 0; leg < 2; ++leg) {
    const float clearance = SoleClearance(rig, t, s, 0, leg, 1.0f);
    const RigChain& chain = rig.chains[leg];
    const glm::vec3 sole_up =
        PoseOf(s, 0, chain.joint[chain.effector]).rotation_ws * glm::vec3(0, 1, 0);
    const float tilt = std::acos(std::clamp(glm::dot(sole_up, normal), -1.0f, 1.0f)) / kDegree;
    std::printf(
        "one-cell terrain, leg %u: sole clearance %.6f m, sole normal %.4f deg off the ground's\n",
        leg, static_cast<double>(clearance), static_cast<double>(tilt));
    CHECK(clearance == Approx(0.0).margin(1e-3));
    CHECK(tilt < 0.5f);
    CHECK((s.chains[leg].flags & CROWDIK_STATUS_REACHED) != 0);
  }
}

TEST_CASE(
    "A planted foot a leg's loose tolerance leaves off its ground is flagged FOOT_OFF_GROUND "
    "(FootOnGround); at the rig's own tolerance it is on the ground, not flagged",
    "[humanoid][grounding]") {
  // Legs solved to 3 cm only end within that of their targets, REACHED: a sole more than 1 mm
  // off the ground, which nothing flagged before FootOnGround.
  const bool loose = GENERATE(true, false);
  INFO((loose ? "legs to 3 cm" : "legs to the rig's 0.2 mm"));
  Rig rig = DefaultHumanoidRig();
  if (loose)
    for (const char* leg : {"leg_l", "leg_r"}) rig.chains[ChainOf(leg)].tolerance = 0.03f;
  REQUIRE_FALSE(ValidateRig(rig));
  const Terrain t = PlaneTerrain(4.0f, 2.0f, 0.01f);
  const Walker walker = StandingWalker({1.5f, 0.0f});
  const Frame f = Animate(rig, t, {walker}, 0.0f, 0.0f);
  const Solved s = Solve(rig, t, f);
  float worst = 0.0f;
  for (const char* leg : {"leg_l", "leg_r"})
    worst = std::max(worst, std::abs(SoleClearance(rig, t, s, 0, ChainOf(leg), walker.scale)));
  std::printf("planted soles' largest gap to the ground after the solve: %.4f m, flags %u\n", worst,
              s.statuses[0].flags);
  CHECK((s.statuses[0].flags & CROWDIK_HUMANOID_FOOT_UNREACHED) == 0);
  if (loose) {
    REQUIRE(worst > 1e-3f);  // the loose tolerance leaves a sole off
    CHECK((s.statuses[0].flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0);
  } else {
    CHECK(worst <= 1e-3f);
    CHECK(s.statuses[0].flags == 0);
  }
}
