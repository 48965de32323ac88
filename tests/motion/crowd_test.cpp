// Room to stand (crowdik/crowd.h): MakeCrowd at a spacing walks the crowd in lanes whose
// walkers never come within the spacing of each other, and ValidateCrowd refuses a start area
// that cannot hold the count at it. The distances are checked pair by pair, every pair, on the
// animated roots: the solvers do not move a root in x or z.
#include <crowdik/clip.h>
#include <crowdik/crowd.h>
#include <crowdik/scene.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace crowdik {
namespace {

// The nearest two roots in x and z over every frame of a run, and where.
struct Nearest {
  double metres = 1e30;
  std::uint32_t frame = 0;
  std::size_t a = 0, b = 0;
};

Nearest NearestRoots(const Scene& scene, const std::vector<Walker>& walkers) {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  Nearest nearest;
  for (std::uint32_t f = 0; f < scene.frames; ++f) {
    const float time = static_cast<float>(f) / scene.fps;
    if (scene.clip)
      AnimateClipCrowd(scene.rig, *scene.clip, scene.terrain, walkers, time, 0.0f, humanoids,
                       locals, targets);
    else
      AnimateCrowd(scene.rig, scene.terrain, walkers, time, 0.0f, humanoids, locals, targets);
    for (std::size_t i = 0; i < humanoids.size(); ++i)
      for (std::size_t j = i + 1; j < humanoids.size(); ++j) {
        const glm::vec3 d = humanoids[i].root_position_ws - humanoids[j].root_position_ws;
        const double dx = static_cast<double>(d.x), dz = static_cast<double>(d.z);
        const double squared = dx * dx + dz * dz;
        if (squared < nearest.metres * nearest.metres) nearest = {std::sqrt(squared), f, i, j};
      }
  }
  return nearest;
}

TEST_CASE("crowd.room: no two walkers of a shipped scene come within its spacing", "[crowd]") {
  std::size_t scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(CROWDIK_SCENE_DIR)) {
    if (entry.path().extension() != ".json") continue;
    ++scenes;
    Scene scene;
    const Error error = ReadScene(entry.path(), scene);
    INFO(entry.path().string() << ": " << error.message);
    REQUIRE_FALSE(error);
    REQUIRE(scene.crowd.spacing >= kShoulderWidth);
    const std::vector<Walker> walkers = MakeCrowd(scene.crowd);
    REQUIRE(walkers.size() == scene.crowd.count);
    const Nearest nearest = NearestRoots(scene, walkers);
    INFO("walkers " << nearest.a << " and " << nearest.b << " at frame " << nearest.frame);
    CHECK(nearest.metres >= static_cast<double>(scene.crowd.spacing));
  }
  CHECK(scenes > 0);
}

TEST_CASE("crowd.room: lanes keep the spacing on level ground, the built-in walk", "[crowd]") {
  Scene scene;
  scene.rig = DefaultHumanoidRig();
  scene.terrain = PlaneTerrain(12.0f, 8.0f, 0.1f);
  scene.frames = 120;
  scene.crowd.count = 100;
  scene.crowd.spacing = 0.6f;
  scene.crowd.max_heading = 0.3f;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    scene.crowd.seed = seed;
    FitCrowdArea(scene.terrain, static_cast<float>(scene.frames) / scene.fps, scene.crowd);
    REQUIRE_FALSE(ValidateCrowd(scene.crowd));
    const std::vector<Walker> walkers = MakeCrowd(scene.crowd);
    REQUIRE(walkers.size() == scene.crowd.count);
    for (const Walker& w : walkers) {
      // In the area, on the crowd's one heading, within the description's ranges.
      CHECK(w.start_xz.x >= scene.crowd.area_min.x);
      CHECK(w.start_xz.x <= scene.crowd.area_max.x);
      CHECK(w.start_xz.y >= scene.crowd.area_min.y);
      CHECK(w.start_xz.y <= scene.crowd.area_max.y);
      CHECK(w.heading == walkers[0].heading);
      CHECK(std::abs(w.heading) <= scene.crowd.max_heading);
      CHECK(w.scale >= scene.crowd.min_scale);
      CHECK(w.scale <= scene.crowd.max_scale);
      CHECK(w.speed >= scene.crowd.min_speed * 0.999f);
      CHECK(w.speed <= scene.crowd.max_speed * 1.001f);
    }
    const Nearest nearest = NearestRoots(scene, walkers);
    INFO("seed " << seed << ": walkers " << nearest.a << " and " << nearest.b << " at frame "
                 << nearest.frame);
    CHECK(nearest.metres >= static_cast<double>(scene.crowd.spacing));
  }
}

TEST_CASE("crowd.room: the lanes hold exactly what fits", "[crowd]") {
  // A line 0.9 m long along the heading: three walkers 0.45 m apart.
  CrowdDesc desc{.count = 3, .area_min = {0.0f, 0.0f}, .area_max = {0.9f, 0.0f}};
  desc.max_heading = 0.0f;
  desc.spacing = 0.45f;
  CHECK_FALSE(ValidateCrowd(desc));
  CHECK(MakeCrowd(desc).size() == 3);
  desc.count = 4;
  CHECK(ValidateCrowd(desc).code == ErrorCode::kInvalidInput);
  CHECK(MakeCrowd(desc).empty());
  // Spacing 0: anywhere, as many as asked.
  desc.spacing = 0.0f;
  desc.count = 1000;
  CHECK_FALSE(ValidateCrowd(desc));
  CHECK(MakeCrowd(desc).size() == 1000);
}

TEST_CASE("crowd.room: a start area too small for the count is refused, naming both", "[crowd]") {
  CrowdDesc desc{.count = 100, .area_min = {0.0f, -0.5f}, .area_max = {2.0f, 0.5f}};
  desc.spacing = 0.45f;
  const Error error = ValidateCrowd(desc);
  INFO(error.message);
  CHECK(error.code == ErrorCode::kInvalidInput);
  CHECK(error.message.find("100 walkers") != std::string::npos);
  CHECK(error.message.find("2 m x 1 m") != std::string::npos);
  CHECK(error.message.find("spacing of 0.45 m") != std::string::npos);
  CHECK(error.message.find("larger area") != std::string::npos);
  CHECK(error.message.find("fewer walkers") != std::string::npos);
  CHECK(error.message.find("smaller crowd spacing") != std::string::npos);
  CHECK(MakeCrowd(desc).empty());
  for (const float bad : {-0.1f, NAN, INFINITY}) {
    desc.spacing = bad;
    CHECK(ValidateCrowd(desc).message.find("crowd spacing") != std::string::npos);
    CHECK(MakeCrowd(desc).empty());
  }
}

}  // namespace
}  // namespace crowdik
