// Fuzz target: glTF clips. The bytes are a glTF file (.gltf text or .glb) whose animation "walk"
// is read as a clip of the tall test character (tools/characters/tall.gltf and its role map):
// LoadGltfClip either refuses with a sentence and leaves the clip as it was, or gives a clip
// that ValidateClip accepts, its plants found for every leg, which a walker then plays.
#include <crowdik/character.h>
#include <crowdik/clip.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace crowdik;

namespace {

const std::filesystem::path kCharacters = CROWDIK_CHARACTER_DIR;

const Character& Tall() {
  static const Character tall = [] {
    Character c;
    if (ReadGltfCharacter(kCharacters / "tall.gltf", kCharacters / "tall.roles.json", c))
      std::abort();
    return c;
  }();
  return tall;
}

[[noreturn]] void Fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Character& tall = Tall();
  Clip clip;
  clip.name = "untouched";
  if (const Error error = LoadGltfClip({data, size}, kCharacters, tall, "walk", clip)) {
    if (error.message.empty() || error.code != ErrorCode::kInvalidInput || clip.name != "untouched")
      Fail("a refusal without a message, of another code, or changing the clip", error.message);
    return 0;
  }
  if (const Error problem = ValidateClip(tall.rig, clip))
    Fail("a clip does not validate", problem.message);
  const std::size_t legs = 2;
  if (clip.planted.size() != clip.samples * legs || clip.plant_xz.size() != clip.samples * legs)
    Fail("a clip without its plants", clip.name);
  // Played at a time inside its second loop: every humanoid finite.
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  Walker walker;
  walker.speed = clip.Speed() > 0.0f ? std::min(clip.Speed(), 20.0f) : 1.0f;
  AnimateClipCrowd(tall.rig, clip, PlaneTerrain(8.0f, 4.0f, 0.5f), {walker}, 1.5f * clip.Duration(),
                   1.0f / 60.0f, humanoids, locals, targets);
  if (!std::isfinite(humanoids[0].root_position_ws.x) ||
      !std::isfinite(humanoids[0].root_position_ws.y))
    Fail("a clip played to a root not finite", clip.name);
  return 0;
}
