// Tests of PNG heightfields (crowdik/heightfield.h): values, placement and orientation read
// from a file of known samples; damaged and oversized files refused by their structure. The
// other refusals are corpus rows (tests/corpus/corpus_scenes_test.cpp).
#include <crowdik/heightfield.h>
#include <crowdik/scene.h>

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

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

namespace {

// PNG's CRC-32, bit by bit (the library's is table-driven): an independent computation.
std::uint32_t BitwiseCrc(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::string BigEndian(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// One chunk: length, type, data and the CRC of type and data.
std::string Chunk(const std::string& type, const std::string& data) {
  return BigEndian(static_cast<std::uint32_t>(data.size())) + type + data +
         BigEndian(BitwiseCrc(type + data));
}

const std::string kSignature = "\x89PNG\r\n\x1a\n";

// A 16-bit grayscale PNG's header chunk for a width x rows image.
std::string Ihdr(std::uint32_t width, std::uint32_t rows) {
  return Chunk("IHDR", BigEndian(width) + BigEndian(rows) + std::string("\x10\x00\x00\x00\x00", 5));
}

Error Load(const std::string& png) {
  Terrain terrain;
  return LoadPngHeightfield({reinterpret_cast<const std::uint8_t*>(png.data()), png.size()}, {},
                            terrain);
}

}  // namespace

TEST_CASE("A PNG chunk whose CRC is wrong is refused, naming the chunk and where it is",
          "[heightfield][png-structure]") {
  const std::string good = DataFile("heightfield_3x2.png");
  REQUIRE_FALSE(Load(good));
  // The file's chunks: IHDR at byte 8 (13 bytes of data), then the others.
  REQUIRE(good.substr(12, 4) == "IHDR");
  SECTION("the header's CRC") {
    std::string bad = good;
    bad[8 + 8 + 13] = static_cast<char>(bad[8 + 8 + 13] ^ 0x01);
    const Error e = Load(bad);
    CHECK(e.code == ErrorCode::kInvalidInput);
    CHECK(e.message.find("heightfield PNG cannot be decoded: its 'IHDR' chunk at byte 8 has a "
                         "wrong CRC (stored 0x") == 0);
    CHECK(e.message.find("the file is damaged") != std::string::npos);
  }
  SECTION("a byte of the pixel data, its CRC as it was") {
    const std::size_t idat = good.find("IDAT");
    REQUIRE(idat != std::string::npos);
    std::string bad = good;
    bad[idat + 4] = static_cast<char>(bad[idat + 4] ^ 0x40);
    CHECK(Load(bad).message.find("its 'IDAT' chunk at byte " + std::to_string(idat - 4) +
                                 " has a wrong CRC") != std::string::npos);
  }
  SECTION("a chunk type of escape codes is named in hex, not printed") {
    const std::size_t iend = good.find("IEND") - 4;
    const std::string bad =
        good.substr(0, iend) + std::string(4, '\0') + "\x1b[2J" + "XXXX" + good.substr(iend);
    const Error e = Load(bad);
    CHECK(e.message.find("its 0x1b5b324a chunk at byte " + std::to_string(iend) +
                         " has a wrong CRC") != std::string::npos);
    CHECK(e.message.find('\x1b') == std::string::npos);
  }
  SECTION("cut short: no IEND") {
    const std::size_t iend = good.find("IEND") - 4;
    CHECK(Load(good.substr(0, iend)).message ==
          "heightfield PNG cannot be decoded: it ends at byte " + std::to_string(iend) +
              " without an IEND chunk (the file is cut short)");
  }
  SECTION("a chunk longer than the file") {
    std::string bad = good;
    bad.replace(good.find("IDAT") - 4, 4, BigEndian(0x7FFFFFF0u));
    CHECK(Load(bad).message.find("its 'IDAT' chunk at byte") != std::string::npos);
  }
  SECTION("a PNG from an encoder, of 401 x 161 samples: its structure holds") {
    std::string hills;
    REQUIRE_FALSE(ReadFile(std::filesystem::path(CROWDIK_SCENE_DIR) / "hills.png", 1 << 20, hills));
    const Error e = Load(hills);
    INFO(e.message);
    CHECK_FALSE(e);
  }
  SECTION("the CRCs recomputed over a changed chunk: accepted again") {
    // The same header chunk, written by this test: the library agrees on the CRC.
    const std::string rewritten = good.substr(0, 8) + Ihdr(3, 2) + good.substr(8 + 25);
    REQUIRE(rewritten.size() == good.size());
    CHECK(rewritten == good);
  }
}

TEST_CASE("A PNG too large for a heightfield is called too large, with its size and the limit",
          "[heightfield][png-structure]") {
  const std::string idat = Chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8));
  const std::string iend = Chunk("IEND", "");
  for (const std::uint32_t side : {65535u, 4098u, 65536u, 0x7FFFFFFFu}) {
    const Error e = Load(kSignature + Ihdr(side, side) + idat + iend);
    CHECK(e.code == ErrorCode::kInvalidInput);
    CHECK(e.message == "heightfield PNG is " + std::to_string(side) + " x " + std::to_string(side) +
                           " pixels; each side must be 2 to 4097 (too large)");
  }
  CHECK(Load(kSignature + Ihdr(4097, 1) + idat + iend).message ==
        "heightfield PNG is 4097 x 1 pixels; each side must be 2 to 4097");
  CHECK(Load("GIF89a....").message ==
        "heightfield PNG is not a PNG image: it does not begin with the PNG signature");
}
