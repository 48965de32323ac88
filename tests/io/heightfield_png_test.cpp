// Tests of PNG heightfields (crowdik/heightfield.h): values, placement and orientation read
// from a file of known samples. The refusals are corpus rows (tests/corpus/corpus_scenes_test.cpp).
#include <crowdik/heightfield.h>
#include <crowdik/scene.h>

#include <catch2/catch.hpp>

#include <filesystem>

using namespace crowdik;

namespace {

std::string DataFile(const char* name) {
  std::string bytes;
  const Error error = ReadFile(std::filesystem::path(CROWDIK_CORPUS_DATA) / name, 1 << 20, bytes);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return bytes;
}

}  // namespace

TEST_CASE("A 16-bit PNG becomes the heightfield of its samples, row 0 at the -z edge",
          "[heightfield]") {
  const std::string png = DataFile("heightfield_3x2.png");
  HeightfieldPlacement placement;
  placement.origin_ws = glm::vec3(10.0f, -1.0f, 20.0f);
  placement.cell = 0.5f;
  placement.height = 2.0f;
  Terrain terrain;
  REQUIRE_FALSE(LoadPngHeightfield({reinterpret_cast<const std::uint8_t*>(png.data()), png.size()},
                                   placement, terrain));
  CHECK(terrain.samples_x == 3);
  CHECK(terrain.samples_z == 2);
  CHECK(terrain.cell == 0.5f);
  CHECK(terrain.origin_ws == placement.origin_ws);
  // The file's samples: 0, 21845, 43690 on the first row, 65535, 0, 32768 on the second.
  const float expected[] = {0.0f, 21845.0f, 43690.0f, 65535.0f, 0.0f, 32768.0f};
  REQUIRE(terrain.heights.size() == 6);
  for (std::size_t i = 0; i < 6; ++i) CHECK(terrain.heights[i] == expected[i] / 65535.0f * 2.0f);
  // Sampled where the solvers sample it: the second row's first sample is white, 2 m above the
  // origin, at z = origin.z + cell.
  bool outside = true;
  CHECK(TerrainHeight(terrain, 10.0f, 20.5f, outside) == Approx(1.0f).margin(1e-6));
  CHECK_FALSE(outside);
  CHECK(TerrainHeight(terrain, 10.0f, 20.0f, outside) == Approx(-1.0f).margin(1e-6));
}

TEST_CASE("glTF meshes become the heightfield of their top surface", "[heightfield]") {
  // heightfield_mesh.gltf: a 4 m x 2 m ground at y = 0 and, under a node that moves it by (1, 0,
  // 0.5) and scales it by 2, a box top at y = 0.5 over x 1-2, z 0.5-1.5, with an edge-on wall.
  const std::string gltf = DataFile("heightfield_mesh.gltf");
  Terrain terrain;
  const Error error =
      LoadGltfHeightfield({reinterpret_cast<const std::uint8_t*>(gltf.data()), gltf.size()},
                          CROWDIK_CORPUS_DATA, 0.1f, glm::vec3(0.0f, 0.25f, 0.0f), terrain);
  INFO(error.message);
  REQUIRE_FALSE(error);
  CHECK(terrain.samples_x == 41);
  CHECK(terrain.samples_z == 21);
  CHECK(terrain.cell == 0.1f);
  CHECK(terrain.origin_ws == glm::vec3(0.0f, 0.25f, 0.0f));
  bool outside = true;
  const auto height = [&](float x, float z) { return TerrainHeight(terrain, x, z, outside); };
  CHECK(height(0.5f, 0.5f) == Approx(0.25f).margin(1e-6));  // the ground, raised by the origin
  CHECK(height(3.0f, 1.8f) == Approx(0.25f).margin(1e-6));
  CHECK(height(1.5f, 1.0f) == Approx(0.75f).margin(1e-6));  // the box top above the ground
  CHECK(height(1.0f, 0.5f) == Approx(0.75f).margin(1e-6));  // its corner sample, on its edges
  CHECK(height(2.0f, 1.5f) == Approx(0.75f).margin(1e-6));
  CHECK(height(2.1f, 1.0f) == Approx(0.25f).margin(1e-6));
  CHECK_FALSE(outside);
}

TEST_CASE("The shipped scene's heightfield loads at its size", "[heightfield]") {
  Scene scene;
  const Error error = ReadScene(std::filesystem::path(CROWDIK_SCENE_DIR) / "hills.json", scene);
  INFO(error.message);
  REQUIRE_FALSE(error);
  CHECK(scene.terrain.samples_x == 401);
  CHECK(scene.terrain.samples_z == 161);
  CHECK(scene.crowd.count == 1000);
  CHECK(scene.frames == 240);
  REQUIRE(scene.Output(OutputFormat::kGlb));
  CHECK(scene.Output(OutputFormat::kGlb)->viewer);
  float highest = 0.0f;
  for (const float h : scene.terrain.heights) highest = std::max(highest, h);
  CHECK(highest > 0.3f);
  CHECK(highest <= 1.5f);
}
