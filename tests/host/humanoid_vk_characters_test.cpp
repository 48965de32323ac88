// The motion quality of both solvers' output for the glTF test characters (scenes/characters),
// walking and playing their clips (humanoid_vk_walk.h: the figures and their criteria).
#include "humanoid_vk_support.h"
#include "humanoid_vk_walk.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

TEST_CASE(
    "The test characters (glTF, their own proportions and joint frames) on stairs and a slope: "
    "feet, soles, knees, bones, smoothness, pelvis, both solvers bit for bit",
    "[characters]") {
  const std::string name = GENERATE("tall", "stocky");
  INFO(name);
  // The stocky one's steps are scaled to its legs (0.7 of the default rig's).
  const float k = name == "stocky" ? 0.7f : 1.0f;
  const Terrain stairs = StairsTerrain(14.0f, 4.0f, 0.01f, 3.0f, 10, 0.15f * k, 0.3f);
  const Terrain slope = SlopeTerrain(12.0f, 4.0f, 0.01f, 3.0f, 10.0f);
  const auto walkers = static_cast<std::uint32_t>(test::Scaled(64));
  for (const Terrain* t : {&stairs, &slope}) {
    std::printf("character %s on the %s\n", name.c_str(), t == &stairs ? "stairs" : "slope");
    const TestCharacter c = ReadTestCharacter(name, *t);
    const Walk walk = WalkOver(c.character.rig, *c.solver, *t, 0.5f * k, 0.62f * k, walkers);
    CHECK(walk.furthest > 5.0f);  // onto the stairs or the slope
    // A foot landing across the slope's kink turns at max_tilt_speed; a planted sole left
    // more than 1 mm off a riser's steep cell by the leg's tolerance (FootOnGround).
    CHECK(walk.flagged <= 6);
    RequireMotion(walk, 0.05);
  }
}

TEST_CASE(
    "The test characters' glTF clips on a slope and over hills: feet, soles, knees, bones, "
    "smoothness, pelvis, both solvers bit for bit",
    "[characters]") {
  const std::string name = GENERATE("tall", "stocky");
  const Terrain hills = RollingHills();
  const Terrain slope = SlopeTerrain(24.0f, 4.0f, 0.01f, 2.0f, 10.0f);
  const auto walkers = static_cast<std::uint32_t>(test::Scaled(32));
  for (const char* motion : {"walk", "run"}) {
    for (const Terrain* t : {&slope, &hills}) {
      INFO(name << " " << motion);
      std::printf("character %s playing its %s on the %s\n", name.c_str(), motion,
                  t == &slope ? "slope" : "hills");
      const TestCharacter c = ReadTestCharacter(name, *t);
      Clip clip;
      const std::filesystem::path dir = CROWDIK_CHARACTER_DIR;
      const Error read = ReadGltfClip(dir / (name + ".gltf"), c.character, motion, clip);
      INFO(read.message);
      REQUIRE_FALSE(read);
      // 5 s. The walk at 0.7-0.78 of its own speed, as the walk tests go (at most 0.9 m/s at
      // scale 1: the tall one's clip walks at 1.15 m/s, where a swinging foot goes 6.5 cm a
      // frame); the run at 0.9-1.1 of its own, where the root alone goes 5-6 cm a frame: the
      // 5 cm holds at walking speed.
      const bool walking = std::string(motion) == "walk";
      const float slow = walking ? 0.7f : 0.9f, fast = walking ? 0.78f : 1.1f;
      const Walk walk = WalkOver(c.character.rig, *c.solver, *t, slow * clip.Speed(),
                                 fast * clip.Speed(), walkers, &clip, 300);
      CHECK(walk.furthest > 4.0f);
      // A run's foot landing on a crest of the hills after its flight, the pelvis following the
      // lower foot at max_offset_speed: a few frames of 9,600.
      CHECK(walk.flagged <= 12);
      // Walking: not yet the 5 cm; the tall one's knee moves up to 5.2 cm times its scale a
      // frame where the pelvis follows its feet (docs/LIMITS.md).
      RequireMotion(walk, walking ? 0.055 : 0.15, 400);
    }
  }
}

TEST_CASE(
    "The test characters' glTF walk clips up and down the stairs course, narrow steep stairs and "
    "40 degree ramps: plants on treads, swings over the risers, both solvers bit for bit",
    "[characters]") {
  const std::string name = GENERATE("tall", "stocky");
  const Terrain course = CourseTerrain();
  const Terrain narrow = NarrowStairsTerrain();
  const Terrain ramps = RampsTerrain();
  const auto walkers = static_cast<std::uint32_t>(test::Scaled(32));
  for (const Terrain* t : {&course, &narrow, &ramps}) {
    const char* ground = t == &course ? "stairs course" : t == &narrow ? "narrow stairs" : "ramps";
    INFO(name << " on the " << ground);
    std::printf("character %s playing its walk on the %s\n", name.c_str(), ground);
    const TestCharacter c = ReadTestCharacter(name, *t);
    Clip clip;
    const std::filesystem::path dir = CROWDIK_CHARACTER_DIR;
    const Error read = ReadGltfClip(dir / (name + ".gltf"), c.character, "walk", clip);
    INFO(read.message);
    REQUIRE_FALSE(read);
    // 10 s at 0.7-1.0 of the clip's own speed: up the stairs, over the landing and down.
    const Walk walk = WalkOver(c.character.rig, *c.solver, *t, 0.7f * clip.Speed(),
                               1.0f * clip.Speed(), walkers, &clip, 600);
    CHECK(walk.furthest > 5.0f);
    // At most 1.5 % of humanoid-frames flagged (3 % on the narrow stairs, whose 10 cm treads are
    // shorter than any sole).
    CHECK(walk.flagged * 1000 <= walk.cpu.frames * walkers * (t == &narrow ? 30u : 15u));
    // Not yet met here: the 5 cm a frame. A swing over a riser moves the knee up to 10 cm times
    // the walker's scale in a frame (docs/LIMITS.md).
    RequireMotion(walk, 0.11, 400);
    // Every plant of the stocky one on one tread of the course. Not yet met: the tall one's
    // clip has a few hundred planted foot-frames of 18,000 with a riser's edge under the sole,
    // and every sole crosses an edge of the narrow stairs' 10 cm treads (docs/LIMITS.md).
    if (name == "stocky" && t == &course) {
      CHECK(walk.cpu.over_edge == 0);
      CHECK(walk.gpu.over_edge == 0);
    }
  }
}
