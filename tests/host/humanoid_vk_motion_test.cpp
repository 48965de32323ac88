// The motion quality of both solvers' output over 10 s walks on the demo course and rough ground
// (humanoid_vk_walk.h: the figures and their criteria).
#include "humanoid_vk_support.h"
#include "humanoid_vk_walk.h"

#include <cstdio>
#include <functional>
#include <string>

TEST_CASE(
    "Walkers on a plane into a 10 degree slope: feet, soles, knees, bones, smoothness, pelvis",
    "[motion]") {
  // At most 0.9 m/s (1.04 m/s at scale 1.15): a swing foot glides at up to about 2.8 times the
  // walking speed, 4.8 cm per frame here (at 1.0 m/s a knee moved 5.2 cm).
  const Walk walk = WalkOver(SlopeTerrain(12.0f, 4.0f, 0.01f, 3.0f, 10.0f), 0.6f, 0.9f);
  CHECK(walk.furthest > 6.0f);  // well onto the slope
  CHECK(walk.flagged == 0);
  RequireMotion(walk, 0.05);
}

TEST_CASE(
    "Walkers climbing the stairs-and-slopes course: feet, soles, knees, bones, smoothness, pelvis",
    "[motion]") {
  // At 0.5-0.62 m/s (up to 0.71 m/s at scale 1.15), as people climb stairs: with strides of up
  // to 0.9 m on 30 cm treads, each swing rises up to three risers, 45 cm.
  const Walk walk = WalkOver(CourseTerrain(), 0.5f, 0.62f);
  CHECK(walk.furthest > 6.5f);  // past the stairs and the landing, down the slope (16 walkers too)
  // A foot that lands with its heel on the landing and its toe past the slope's kink turns to
  // the slope at max_tilt_speed (LimitTilt) and is flagged for a frame: at most 2 of 38,400.
  CHECK(walk.flagged <= 2);
  RequireMotion(walk, 0.05);
}

TEST_CASE(
    "Walkers hurrying up the stairs-and-slopes course: feet, soles, knees, bones, smoothness, "
    "pelvis",
    "[motion]") {
  // At 0.6-0.8 m/s (strides of up to 1.15 m at scale 1.15, shorter on the stairs): the swings
  // climb the risers with a lift-off lead and come down with a landing lag, at a bounded speed.
  const Walk walk = WalkOver(CourseTerrain(), 0.6f, 0.8f);
  CHECK(walk.furthest > 8.0f);  // past the stairs, the landing and the slope down (16 walkers too)
  CHECK(walk.flagged == 0);
  // Not yet the 5 cm here: the pelvis climbing the risers behind a planted foot moves a small
  // walker's knee up to 5.4 cm times its scale a frame (docs/LIMITS.md).
  RequireMotion(walk, 0.055);
}

namespace {

Terrain RoughScene(const std::function<float(float)>& height) {
  return ProfileTerrain(14.0f, 4.0f, 0.01f, height);
}

}  // namespace

// What holds on the impossible scenes, on both solvers: knees never bend backwards, bones keep
// their lengths, the pelvis drop is what the feet ask within its speed limit, the frames where
// the ground makes a target impossible are flagged, planted feet on the others are on the
// ground, no sole goes into the ground unflagged, and no joint pops: none moves more than 10 cm
// times the walker's scale in a frame. Not met there yet, and printed: the 5 cm of walking ground,
// where a leg folds up toward a step the walk climbs but cannot take (its hip limit holds it) or
// follows the walk's foot down a hole or a cliff.
void RequireImpossibleGround(const Walk& walk) {
  for (const Motion* m : {&walk.cpu, &walk.gpu}) {
    CHECK(m->knee_flips == 0);
    CHECK(m->bone_max <= 1e-4);
    CHECK(m->pelvis_mismatches == 0);
    CHECK(m->move_max <= 0.10);
    CHECK(m->planted_max <= 1e-3);  // on the frames not flagged
    CHECK(m->below_max <= 1e-3);
  }
}

TEST_CASE(
    "Walkers over 40 degree ramps and narrow steep stairs, up and down: feet, soles, knees, bones, "
    "smoothness, pelvis",
    "[motion]") {
  const bool ramps = GENERATE(true, false);
  INFO((ramps ? "ramps" : "narrow stairs"));
  std::printf("rough ground: %s\n", ramps ? "40 degree ramps" : "narrow steep stairs");
  const Walk walk = WalkOver(ramps ? RampsTerrain() : NarrowStairsTerrain(), 0.5f, 0.8f);
  CHECK(walk.furthest > 5.0f);  // up, over the top and down again
  // On the ramps a foot that lands across a kink turns at max_tilt_speed, flagged while held; on
  // the narrow stairs a sole longer than a tread rests across a riser's steep cell, where a leg's
  // tolerance can leave it more than 1 mm off (FootOnGround).
  CHECK(walk.flagged <= 40u);
  // On the ramps, 5.3 cm times the scale (docs/LIMITS.md).
  RequireMotion(walk, ramps ? 0.055 : 0.05);
}

TEST_CASE(
    "Walkers into a step too high, a hole and a cliff: flagged, smooth, knees forward, bones kept",
    "[motion]") {
  const float step = DefaultHumanoidRig().info.max_step + 0.15f;
  const std::string name = GENERATE("step", "hole", "cliff");
  std::function<float(float)> height;
  if (name == "step") height = [step](float x) { return x >= 2.5f ? step : 0.0f; };
  if (name == "hole") height = [](float x) { return x >= 2.5f && x < 2.9f ? -0.8f : 0.0f; };
  if (name == "cliff") height = [](float x) { return x >= 3.0f ? -2.0f : 0.0f; };
  INFO(name);
  std::printf("rough ground: %s\n", name.c_str());
  const Walk walk = WalkOver(RoughScene(height), 0.5f, 0.8f);
  CHECK(walk.flagged > 0);
  RequireImpossibleGround(walk);
}
