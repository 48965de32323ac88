// Fuzz target: scene files. LoadScene either refuses with a sentence (kInvalidInput, or kIo for
// a file it names that cannot be read, relative to tests/corpus/data/) and leaves the scene as
// it was, or gives a scene whose rig and terrain validate, with counts in their ranges.
#include <crowdik/scene.h>

#include <cstdio>
#include <cstdlib>
#include <string_view>

using namespace crowdik;

namespace {

[[noreturn]] void Fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Scene scene;
  scene.name = "untouched";
  if (const Error error = LoadScene(text, CROWDIK_CORPUS_DATA, scene)) {
    if (error.message.empty() ||
        (error.code != ErrorCode::kInvalidInput && error.code != ErrorCode::kIo))
      Fail("LoadScene refused without a message or with another code", error.message);
    if (scene.name != "untouched") Fail("LoadScene changed the scene it refused", error.message);
    return 0;
  }
  if (const Error problem = ValidateRig(scene.rig)) Fail("a scene's rig", problem.message);
  if (const Error problem = scene.terrain.Validate()) Fail("a scene's terrain", problem.message);
  if (scene.crowd.count < 1 || scene.crowd.count > kMaxSceneHumanoids || scene.frames < 1 ||
      scene.frames > kMaxSceneFrames || !(scene.fps > 0.0f) ||
      scene.crowd.area_min.x > scene.crowd.area_max.x ||
      scene.crowd.area_min.y > scene.crowd.area_max.y)
    Fail("a scene's counts or area out of range", scene.name);
  return 0;
}
