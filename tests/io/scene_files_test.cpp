// What a scene from a stranger can make crowdik read (io/src/file_rules.h, docs/SECURITY.md):
// only regular files inside the scene's folder, by every key that names a file. The shipped
// scene, whose character lies in scenes/characters, still reads.
#include <crowdik/scene.h>

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>

namespace crowdik {
namespace {

namespace fs = std::filesystem;

struct Folders {
  fs::path root, scene, outside;
  Folders() {
    root = fs::temp_directory_path() / ("crowdik_scene_files_" + std::to_string(::getpid()));
    fs::remove_all(root);
    scene = root / "scene";
    outside = root / "outside";
    fs::create_directories(scene);
    fs::create_directories(outside);
  }
  ~Folders() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};

Error Load(const std::string& json, const fs::path& base) {
  Scene scene;
  return LoadScene(json, base, scene);
}

void RequireRefused(const Error& error, const std::string& part) {
  INFO(error.message);
  REQUIRE(error);
  REQUIRE(error.message.find(part) != std::string::npos);
}

// A scene naming `file` under each key that names a file.
std::string Png(const std::string& file) {
  return R"({"terrain": {"type": "png", "file": ")" + file + R"("}})";
}
std::string Ground(const std::string& file) {
  return R"({"terrain": {"type": "gltf", "file": ")" + file + R"("}})";
}
std::string Rig(const std::string& file) { return R"({"character": {"rig": ")" + file + R"("}})"; }
std::string Character(const std::string& file) {
  return R"({"character": {"gltf": ")" + file + R"(", "roles": ")" + file + R"("}})";
}
std::string Clip(const std::string& file) {
  return R"({"motion": {"clip": "walk", "gltf": ")" + file + R"("}})";
}

TEST_CASE("scene.files: no key reads a file outside the scene's folder",
          "[scene-files][security]") {
  Folders f;
  std::ofstream(f.outside / "secret") << "secret";
  fs::create_symlink(f.outside / "secret", f.scene / "link");
  for (const auto& make : {Png, Ground, Rig, Character, Clip}) {
    RequireRefused(Load(make("../outside/secret"), f.scene),
                   "is outside the folder of the file that names it");
    RequireRefused(Load(make("/etc/passwd"), f.scene), "is an absolute path");
    RequireRefused(Load(make("link"), f.scene), "is outside the folder of the file that names it");
  }
}

TEST_CASE("scene.files: a FIFO is refused without waiting", "[scene-files][security]") {
  Folders f;
  REQUIRE(::mkfifo((f.scene / "pipe.png").c_str(), 0600) == 0);
  auto read = std::async(std::launch::async, [&] { return Load(Png("pipe.png"), f.scene); });
  REQUIRE(read.wait_for(std::chrono::seconds(20)) == std::future_status::ready);
  RequireRefused(read.get(), "is not a regular file");
}

TEST_CASE("scene.files: the shipped scene reads its character from beside it",
          "[scene-files][security]") {
  Scene scene;
  const Error error = ReadScene(fs::path(CROWDIK_SCENE_DIR) / "hills.json", scene);
  INFO(error.message);
  REQUIRE_FALSE(error);
}

}  // namespace
}  // namespace crowdik
