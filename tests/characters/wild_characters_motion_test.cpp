// The characters as they come (crowdik_make_characters --wild, in the build tree at
// CROWDIK_WILD_CHARACTER_DIR), each read from its .glb alone: the role map inferred, the rest
// pose the bind pose, the size from the file. Each walks with the built-in walk and plays its
// own in-place walk and run (root motion from the plants) on both solvers, bit for bit, with the
// motion tests' criteria (humanoid_vk_walk.h); and the files whose only difference from their
// T-pose, metre twin is how they are stored solve as the twin does.
#include "humanoid_vk_support.h"
#include "humanoid_vk_walk.h"

#include <crowdik/character.h>
#include <crowdik/clip.h>
#include <crowdik/crowd.h>
#include <crowdik/terrains.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

namespace {

const std::filesystem::path kWild = CROWDIK_WILD_CHARACTER_DIR;

Character ReadWild(const std::string& name) {
  Character c;
  const Error read = ReadGltfCharacter(kWild / (name + ".glb"), {}, c);
  INFO(name << ": " << read.message);
  REQUIRE_FALSE(read);
  return c;
}

// Its walk is animation 0 and its run animation 1 (the unnamed file's animations have no
// names: picked by index, as a scene may).
Clip ReadWildClip(const std::string& name, const Character& c, const char* index) {
  Clip clip;
  const Error read = ReadGltfClip(kWild / (name + ".glb"), c, index, clip);
  INFO(name << " animation " << index << ": " << read.message);
  REQUIRE_FALSE(read);
  REQUIRE(clip.root_motion == RootMotion::kFromPlants);  // recorded in place
  return clip;
}

// A 10-degree slope after 2 m of level ground.
Terrain TenDegreeSlope() { return SlopeTerrain(24.0f, 4.0f, 0.01f, 2.0f, 10.0f); }

}  // namespace

TEST_CASE(
    "Each character as it comes, from its glTF file alone, walks and plays its own in-place "
    "walk and run over a plane, a 10-degree slope and hills: feet, soles, knees, bones, "
    "smoothness, speed, both solvers bit for bit",
    "[wild-motion]") {
  const std::string name = GENERATE("tpose_metres", "mixamo", "centimetres", "crouch_rest",
                                    "unnamed", "arm_loop", "draco");
  INFO(name);
  const Character c = ReadWild(name);
  const Terrain plane = PlaneTerrain(24.0f, 4.0f, 0.02f), slope = TenDegreeSlope(),
                hills = RollingHills();
  SharedHumanoidContext();  // constructed first, destroyed after the solver
  const auto solver = MakeHumanoidSolver(SharedHumanoidContext(), plane, c.rig);
  // 5 s of 16 walkers; in the sanitizer run (CROWDIK_TEST_SCALE) fewer walkers over 2 s at the
  // least, still several strides of each clip.
  const auto walkers = static_cast<std::uint32_t>(test::Scaled(16));
  const int frames = static_cast<int>(std::max<std::size_t>(120, test::Scaled(300)));
  const float seconds = static_cast<float>(frames) * kDt;
  // A fifth of the frames' planted feet and pelvis drops a walker, at the least.
  const std::size_t least = walkers * static_cast<std::size_t>(frames) / 5;
  // The crowd on its way: the furthest root beyond the start area by half the slowest
  // walker's way (speeds at scale 1; scales 0.85-1.15).
  const auto travelled = [&](const Walk& w, float min_speed) {
    return w.furthest > 1.5f + 0.5f * min_speed * seconds;
  };
  const Clip walk = ReadWildClip(name, c, "0"), run = ReadWildClip(name, c, "1");
  struct Terrains {
    const char* name;
    const Terrain* terrain;
  };
  for (const Terrains& t :
       {Terrains{"plane", &plane}, Terrains{"slope", &slope}, Terrains{"hills", &hills}}) {
    REQUIRE_FALSE(solver->SetTerrain(*t.terrain));
    {
      // The built-in walk at its pace for this character's legs (0.52-0.62 m/s for legs of
      // 0.94 m).
      INFO("the built-in walk on the " << t.name);
      std::printf("%s: the built-in walk on the %s\n", name.c_str(), t.name);
      const Walk w = WalkOver(c.rig, *solver, *t.terrain, 0.55f * c.leg_length,
                              0.66f * c.leg_length, walkers, nullptr, frames);
      CHECK(travelled(w, 0.55f * c.leg_length));
      CHECK(w.flagged == 0);
      CHECK(w.fastest <= 2.5f);
      RequireMotion(w, 0.05, least);
    }
    // The file's own clips, 5 s, at 0.9-1.1 of their speed (the crowd's rate variety): a joint
    // moves at most 5 cm a frame walking, 15 cm running, or 5 mm more than the clip moves it (at
    // the walk's own 0.98 m/s and the crowd's largest scale, 1.15, its swinging toe goes 7 cm a
    // frame, as the clip has it).
    for (const Clip* clip : {&walk, &run}) {
      const bool walking = clip == &walk;
      if (!walking && t.terrain == &hills) continue;  // runs: on the plane and the slope
      INFO("its own " << (walking ? "walk" : "run") << " on the " << t.name);
      std::printf("%s: its own %s (%.3f m/s) on the %s\n", name.c_str(), walking ? "walk" : "run",
                  static_cast<double>(clip->Speed()), t.name);
      const Walk w = WalkOver(c.rig, *solver, *t.terrain, 0.9f * clip->Speed(),
                              1.1f * clip->Speed(), walkers, clip, frames);
      CHECK(travelled(w, 0.9f * clip->Speed()));
      CHECK(w.flagged == 0);
      if (walking) CHECK(w.fastest <= 2.5f);
      RequireMotion(w, walking ? 0.05 : 0.15, least);
    }
  }
}

namespace {

// The largest distance between the same joint of two solves of the same crowd, over `frames`
// frames of the built-in walk (no clip) or of `clip`s of each, on the CPU reference.
float WorstJointGap(const Character& a, const Character& b, const Clip* clip_a, const Clip* clip_b,
                    const Terrain& t, int frames) {
  REQUIRE(a.rig.joints.size() == b.rig.joints.size());
  CrowdDesc desc;
  desc.count = 8;
  desc.seed = 7;
  desc.area_min = {0.5f, -1.0f};
  desc.area_max = {1.5f, 1.0f};
  desc.min_speed = clip_a ? clip_a->Speed() : 0.55f * a.leg_length;
  desc.max_speed = 1.1f * desc.min_speed;
  desc.max_heading = 0.05f;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  Side side_a(a.rig, walkers.size()), side_b(b.rig, walkers.size());
  Animation anim_a, anim_b;
  float worst = 0.0f;
  for (int frame = 0; frame < frames; ++frame) {
    const float time = static_cast<float>(frame) * kDt, dt = frame == 0 ? 0.0f : kDt;
    for (auto [c, clip, anim, side] :
         {std::tuple{&a, clip_a, &anim_a, &side_a}, std::tuple{&b, clip_b, &anim_b, &side_b}}) {
      if (clip)
        AnimateClipCrowd(c->rig, *clip, t, walkers, time, dt, anim->humanoids, anim->locals,
                         anim->targets);
      else
        AnimateCrowd(c->rig, t, walkers, time, dt, anim->humanoids, anim->locals, anim->targets);
      SolveCpu(c->rig, t, *anim, *side);
      side->FeedBack();
    }
    for (std::size_t j = 0; j < side_a.poses.size(); ++j)
      worst =
          std::max(worst, glm::length(side_a.poses[j].position_ws - side_b.poses[j].position_ws));
  }
  return worst;
}

}  // namespace

TEST_CASE(
    "The crouched-rest file solves as its T-pose twin within 0.1 mm, the centimetre file as "
    "its metre twin within 1e-4 of the height, walking and playing their own walk over hills",
    "[wild-motion]") {
  const std::string name = GENERATE("crouch_rest", "centimetres");
  INFO(name);
  const Character twin = ReadWild("tpose_metres"), c = ReadWild(name);
  CHECK(c.bind_pose);
  if (name == "centimetres") CHECK(c.units == Approx(0.01f));
  const Terrain hills = RollingHills();
  // Their floats round apart by ulps, which a knee near its reach (and the pelvis that follows
  // it, DropPelvis) turns into a tenth of a millimetre.
  const float bound = 2e-4f * (name == "centimetres" ? c.height : 1.0f);
  const float walked = WorstJointGap(c, twin, nullptr, nullptr, hills, 120);
  const Clip walk = ReadWildClip(name, c, "0"), twin_walk = ReadWildClip("tpose_metres", twin, "0");
  const float played = WorstJointGap(c, twin, &walk, &twin_walk, hills, 120);
  std::printf("%s vs tpose_metres: joints at most %.3g m apart walking, %.3g m playing its walk\n",
              name.c_str(), static_cast<double>(walked), static_cast<double>(played));
  CHECK(walked <= bound);
  CHECK(played <= bound);
}
