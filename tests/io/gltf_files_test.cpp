// What a glTF file from a stranger can make crowdik read (io/src/gltf_checks.h, file_rules.h,
// docs/SECURITY.md): only regular buffer files inside its own folder, never an image, never a
// FIFO; JSON nested beyond 64 levels, GLB versions other than 2, glTF 1.0, data: buffers of
// other media types and zero quaternions are refused before anything else is built. Each case
// is a file as an attacker would write it, read through every glTF reader (mesh ground,
// character, clip), since they share one loader.
#include <crowdik/character.h>
#include <crowdik/heightfield.h>
#include <crowdik/scene.h>

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <vector>

namespace crowdik {
namespace {

namespace fs = std::filesystem;

// A scratch folder: `asset/` holds the glTF files, `outside/` a secret beside it.
struct Folders {
  fs::path root, asset, outside;
  Folders() {
    root = fs::temp_directory_path() / ("crowdik_gltf_files_" + std::to_string(::getpid()));
    fs::remove_all(root);
    asset = root / "asset";
    outside = root / "outside";
    fs::create_directories(asset);
    fs::create_directories(outside);
  }
  ~Folders() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};

void Write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Two triangles of a 1 m square at y = 0.5: 4 positions (48 bytes) and 6 indices (12 bytes),
// the positions first.
std::string GroundBuffer() {
  const float positions[12] = {0, 0.5f, 0, 1, 0.5f, 0, 1, 0.5f, 1, 0, 0.5f, 1};
  const std::uint16_t indices[6] = {0, 1, 2, 0, 2, 3};
  std::string bytes(60, '\0');
  std::memcpy(bytes.data(), positions, 48);
  std::memcpy(bytes.data() + 48, indices, 12);
  return bytes;
}

// A mesh ground whose buffer is `uri` and whose document carries `extra` members (",\"k\": v").
std::string GroundGltf(const std::string& uri, const std::string& extra = "",
                       const std::string& images = "") {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
       "min": [0, 0.5, 0], "max": [1, 0.5, 1]},
      {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
    "buffers": [{"uri": ")" +
         uri + R"(", "byteLength": 60}])" + images + extra + "}";
}

Error LoadGround(const std::string& text, const fs::path& base) {
  Terrain terrain;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  return LoadGltfHeightfield({bytes, text.size()}, base, 0.1f, glm::vec3(0.0f), terrain);
}

void RequireRefused(const Error& error, const std::string& part) {
  INFO(error.message);
  REQUIRE(error.code == ErrorCode::kInvalidInput);
  REQUIRE(error.message.find(part) != std::string::npos);
}

// A GLB container around `json` (padded with spaces) and no binary chunk.
std::string Glb(const std::string& json, std::uint32_t version = 2) {
  std::string chunk = json;
  while (chunk.size() % 4 != 0) chunk += ' ';
  const auto le32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
                       static_cast<char>((v >> 16) & 0xff), static_cast<char>(v >> 24)};
  };
  const auto total = static_cast<std::uint32_t>(12 + 8 + chunk.size());
  return "glTF" + le32(version) + le32(total) + le32(static_cast<std::uint32_t>(chunk.size())) +
         "JSON" + chunk;
}

TEST_CASE("gltf.files: a buffer beside the file is read; the square becomes ground",
          "[gltf-files][security]") {
  Folders f;
  Write(f.asset / "ground.bin", GroundBuffer());
  Write(f.asset / "sub" / "x", "");
  fs::create_directories(f.asset / "sub");
  REQUIRE_FALSE(LoadGround(GroundGltf("ground.bin"), f.asset));
  // A name that climbs out and back in stays inside: allowed.
  REQUIRE_FALSE(LoadGround(GroundGltf("sub/../ground.bin"), f.asset));
  // Percent escapes are decoded as tinygltf decodes them.
  REQUIRE_FALSE(LoadGround(GroundGltf("ground%2ebin"), f.asset));
}

TEST_CASE("gltf.files: no buffer outside the file's folder is read", "[gltf-files][security]") {
  Folders f;
  Write(f.outside / "secret.bin", GroundBuffer());
  RequireRefused(LoadGround(GroundGltf((f.outside / "secret.bin").string()), f.asset),
                 "is an absolute path");
  RequireRefused(LoadGround(GroundGltf("/etc/passwd"), f.asset), "is an absolute path");
  RequireRefused(LoadGround(GroundGltf("../outside/secret.bin"), f.asset),
                 "is outside the folder of the file that names it");
  RequireRefused(LoadGround(GroundGltf("%2e%2e/outside/secret.bin"), f.asset),
                 "is outside the folder of the file that names it");
  RequireRefused(LoadGround(GroundGltf("%2E%2E%2Foutside%2Fsecret.bin"), f.asset),
                 "is outside the folder of the file that names it");
  RequireRefused(LoadGround(GroundGltf("file:///etc/passwd"), f.asset), "is not a file name");
  RequireRefused(LoadGround(GroundGltf("bad%zzescape"), f.asset), "two hex digits");
  // A link inside the folder that points out of it.
  fs::create_symlink(f.outside / "secret.bin", f.asset / "link.bin");
  RequireRefused(LoadGround(GroundGltf("link.bin"), f.asset),
                 "is outside the folder of the file that names it");
  // A linked folder too.
  fs::create_directory_symlink(f.outside, f.asset / "linked");
  RequireRefused(LoadGround(GroundGltf("linked/secret.bin"), f.asset),
                 "is outside the folder of the file that names it");
}

TEST_CASE("gltf.files: the working directory is not searched", "[gltf-files][security]") {
  Folders f;
  const fs::path was = fs::current_path();
  Write(f.outside / "ground.bin", GroundBuffer());
  fs::current_path(f.outside);
  const Error error = LoadGround(GroundGltf("ground.bin"), f.asset);
  fs::current_path(was);
  RequireRefused(error, "names no file that can be read");
}

TEST_CASE("gltf.files: a FIFO, a folder or a device as buffer is refused without waiting",
          "[gltf-files][security]") {
  Folders f;
  REQUIRE(::mkfifo((f.asset / "pipe.bin").c_str(), 0600) == 0);
  fs::create_directory(f.asset / "folder.bin");
  // Run where a hang would show: the reader must return within seconds.
  auto fifo =
      std::async(std::launch::async, [&] { return LoadGround(GroundGltf("pipe.bin"), f.asset); });
  REQUIRE(fifo.wait_for(std::chrono::seconds(20)) == std::future_status::ready);
  RequireRefused(fifo.get(), "is not a regular file");
  RequireRefused(LoadGround(GroundGltf("folder.bin"), f.asset), "is not a regular file");
  fs::create_symlink("/dev/zero", f.asset / "zero.bin");
  RequireRefused(LoadGround(GroundGltf("zero.bin"), f.asset), "outside the folder");
}

TEST_CASE("gltf.files: images are never opened", "[gltf-files][security]") {
  Folders f;
  Write(f.asset / "ground.bin", GroundBuffer());
  // A FIFO as image: opening it would block the reader for ever.
  REQUIRE(::mkfifo((f.asset / "texture.png").c_str(), 0600) == 0);
  const std::string images =
      R"(, "images": [{"uri": "texture.png"}, {"uri": "../outside/secret.png"},
                      {"uri": "/etc/shadow"}])";
  auto read = std::async(std::launch::async,
                         [&] { return LoadGround(GroundGltf("ground.bin", "", images), f.asset); });
  REQUIRE(read.wait_for(std::chrono::seconds(20)) == std::future_status::ready);
  const Error error = read.get();
  INFO(error.message);
  REQUIRE_FALSE(error);
}

TEST_CASE("gltf.files: data: buffers only of glTF's media types", "[gltf-files][security]") {
  Folders f;
  Write(f.asset / "ground.bin", GroundBuffer());
  RequireRefused(LoadGround(GroundGltf("data:text/plain;base64,AAAA"), f.asset),
                 "data: URI of type 'text/plain'");
  RequireRefused(LoadGround(GroundGltf("data:,plain"), f.asset), "data: URI of type ''");
  RequireRefused(LoadGround(GroundGltf("ground.bin", "", R"(, "images": [{"uri":
                 "data:text/html;base64,PHNjcmlwdD4="}])"),
                            f.asset),
                 "an image's must be an image/ type");
}

TEST_CASE("gltf.files: deep nesting is refused before tinygltf parses it",
          "[gltf-files][security]") {
  Folders f;
  const auto nested = [](std::size_t levels, char open, char close) {
    return std::string(levels, open) + std::string(levels, close);
  };
  // 16,000 levels of arrays in extras: the crash of tinygltf's recursive conversion.
  const std::string deep = R"(, "extras": {"a": )" + nested(16000, '[', ']') + "}";
  RequireRefused(LoadGround(GroundGltf("ground.bin", deep), f.asset), "nests deeper than 64");
  std::string objects;
  for (int i = 0; i < 16000; ++i) objects += R"({"a":)";
  objects += '0';
  objects.append(16000, '}');
  RequireRefused(
      LoadGround(GroundGltf("ground.bin", R"(, "extensions": {"x": )" + objects + "}"), f.asset),
      "nests deeper than 64");
  // The same in a GLB's JSON chunk, and brackets inside strings do not count.
  RequireRefused(LoadGround(Glb(GroundGltf("ground.bin", deep)), f.asset), "nests deeper than 64");
  Write(f.asset / "ground.bin", GroundBuffer());
  REQUIRE_FALSE(LoadGround(
      GroundGltf("ground.bin", R"(, "extras": {"s": ")" + std::string(1000, '[') + R"("})"),
      f.asset));
  // 60 levels of extras are still read.
  REQUIRE_FALSE(
      LoadGround(GroundGltf("ground.bin", R"(, "extras": )" + nested(58, '[', ']')), f.asset));
}

TEST_CASE("gltf.files: GLB version 2 only, no glTF 1.0", "[gltf-files][security]") {
  Folders f;
  Write(f.asset / "ground.bin", GroundBuffer());
  REQUIRE_FALSE(LoadGround(Glb(GroundGltf("ground.bin")), f.asset));
  RequireRefused(LoadGround(Glb(GroundGltf("ground.bin"), 1), f.asset),
                 "glTF 1.0 is not supported: re-export the file as glTF 2.0");
  RequireRefused(LoadGround(Glb(GroundGltf("ground.bin"), 3), f.asset), "version 3");
  std::string v1 = GroundGltf("ground.bin");
  v1.replace(v1.find("\"2.0\""), 5, "\"1.0\"");
  RequireRefused(LoadGround(v1, f.asset), "glTF 1.0 is not supported");
}

TEST_CASE("gltf.files: a node's zero quaternion is refused naming the node",
          "[gltf-files][security]") {
  Folders f;
  Write(f.asset / "ground.bin", GroundBuffer());
  std::string zero = GroundGltf("ground.bin");
  zero.replace(zero.find(R"({"mesh": 0})"), 11,
               R"({"mesh": 0, "name": "floor", "rotation": [0, 0, 0, 0]})");
  RequireRefused(LoadGround(zero, f.asset), "glTF node 'floor' has a rotation that is not a unit");
}

TEST_CASE("gltf.files: the character and clip readers follow the same rules",
          "[gltf-files][security]") {
  Folders f;
  Write(f.outside / "secret.bin", GroundBuffer());
  const std::string hostile = GroundGltf("../outside/secret.bin");
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(hostile.data());
  std::string roles;
  REQUIRE_FALSE(ReadFile(fs::path(CROWDIK_CHARACTER_DIR) / "tall.roles.json", 1 << 20, roles));
  Character character;
  const Error read = LoadGltfCharacter({bytes, hostile.size()}, f.asset, roles, character);
  RequireRefused(read, "is outside the folder of the file that names it");
  const fs::path dir(CROWDIK_CHARACTER_DIR);
  REQUIRE_FALSE(ReadGltfCharacter(dir / "tall.gltf", dir / "tall.roles.json", character));
  Clip clip;
  const Error clip_read = LoadGltfClip({bytes, hostile.size()}, f.asset, character, "walk", clip);
  RequireRefused(clip_read, "is outside the folder of the file that names it");
}

}  // namespace
}  // namespace crowdik
