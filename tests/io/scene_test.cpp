// Tests of scene files (crowdik/scene.h): the defaults of a minimal scene, the values every key
// sets, the start area fitted to the terrain. The refusals are corpus rows
// (tests/corpus/corpus_scenes_test.cpp).
#include <crowdik/scene.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

using namespace crowdik;

namespace {

const std::filesystem::path kData = CROWDIK_CORPUS_DATA;

Scene Load(const std::string& text) {
  Scene scene;
  const Error error = LoadScene(text, kData, scene);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return scene;
}

}  // namespace

TEST_CASE("A minimal scene takes the documented defaults", "[scene]") {
  const Scene scene = Load(R"({"terrain": {"type": "plane"}})");
  CHECK(scene.rig.joint_names == DefaultHumanoidRig().joint_names);
  CHECK(scene.terrain.samples_x == 321);  // 16 m at 5 cm
  CHECK(scene.terrain.samples_z == 81);   // 4 m
  CHECK(scene.crowd.count == 50);
  CHECK(scene.crowd.seed == 1);
  CHECK(scene.crowd.spacing == kShoulderWidth);
  CHECK(scene.frames == 240);
  CHECK(scene.fps == 60.0f);
  CHECK(scene.backend == Backend::kVulkan);
  CHECK(scene.check == 64);
  CHECK(scene.area_fitted);
  CHECK(scene.crowd.max_heading == Approx(6.0 * 3.14159265358979 / 180.0));
  CHECK(scene.outputs.empty());
  CHECK(SceneOutput{}.count == 100);
  CHECK_FALSE(SceneOutput{}.viewer);
}

TEST_CASE("Every key of a scene sets its value", "[scene]") {
  const Scene scene = Load(R"({
    "name": "all", "character": {"rig": "small_rig.json"},
    "terrain": {"type": "stairs", "length": 8, "depth": 2, "cell": 0.02, "approach": 1,
                "steps": 4, "rise": 0.1, "run": 0.4},
    "crowd": {"count": 7, "seed": 99, "area_min": [1, -0.5], "area_max": [2, 0.5],
              "scale": [0.9, 1.1], "speed": [0.5, 1.5], "max_heading": 10, "spacing": 0.3},
    "frames": 30, "fps": 30, "backend": "cpu", "device": "llvm", "check": 3,
    "outputs": {"glb": "o/a.glb", "glb_count": 5, "glb_body": "boxes", "viewer": true,
                "bvh": "a.bvh", "stats": "s.json"}})");
  CHECK(scene.name == "all");
  CHECK(scene.rig.joints.size() < DefaultHumanoidRig().joints.size());  // small_rig.json
  CHECK(scene.terrain.samples_x == 401);
  CHECK(scene.terrain.cell == 0.02f);
  bool outside = false;
  CHECK(TerrainHeight(scene.terrain, 7.0f, 0.0f, outside) == Approx(0.4f).margin(1e-5));
  CHECK(scene.crowd.count == 7);
  CHECK(scene.crowd.seed == 99);
  CHECK(scene.crowd.spacing == 0.3f);
  CHECK_FALSE(scene.area_fitted);
  CHECK(scene.crowd.area_min == glm::vec2(1.0f, -0.5f));
  CHECK(scene.crowd.area_max == glm::vec2(2.0f, 0.5f));
  CHECK(scene.crowd.min_scale == 0.9f);
  CHECK(scene.crowd.max_speed == 1.5f);
  CHECK(scene.frames == 30);
  CHECK(scene.fps == 30.0f);
  CHECK(scene.backend == Backend::kCpu);
  CHECK(scene.device == "llvm");
  CHECK(scene.check == 3);
  REQUIRE(scene.outputs.size() == 3);
  const SceneOutput* glb = scene.Output(OutputFormat::kGlb);
  REQUIRE(glb);
  CHECK(glb->path == "o/a.glb");
  CHECK(glb->count == 5);
  CHECK(glb->boxes);
  CHECK(glb->per_file == 0);
  CHECK(glb->viewer);
  REQUIRE(scene.Output(OutputFormat::kBvh));
  CHECK(scene.Output(OutputFormat::kBvh)->path == "a.bvh");
  REQUIRE(scene.Output(OutputFormat::kStats));
  CHECK(scene.Output(OutputFormat::kStats)->path == "s.json");
  // In the order a run writes them.
  CHECK(scene.outputs[0].format == OutputFormat::kBvh);
  CHECK(scene.outputs[1].format == OutputFormat::kGlb);
  CHECK(scene.outputs[2].format == OutputFormat::kStats);
}

TEST_CASE("Without an area, walkers start where the walk stays on the terrain", "[scene]") {
  const Scene scene = Load(R"({"terrain": {"type": "plane", "length": 20, "depth": 6},
                               "crowd": {"speed": [1, 1], "scale": [1, 1], "max_heading": 0},
                               "frames": 300, "fps": 60})");
  // 5 s at 1 m/s: starts up to 20 - 0.6 - 5 m along, 0.6 m in from the sides.
  CHECK(scene.crowd.area_min.x == Approx(0.6f));
  CHECK(scene.crowd.area_max.x == Approx(20.0f - 0.6f - 5.0f));
  CHECK(scene.crowd.area_min.y == Approx(-3.0f + 0.6f));
  CHECK(scene.crowd.area_max.y == Approx(3.0f - 0.6f));
}
