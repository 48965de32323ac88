// Fuzz target: glTF clips. The bytes are a glTF file (.gltf text or .glb) whose animation "walk"
// is read as a clip of the tall test character (scenes/characters/tall.gltf and its role map):
// LoadGltfClip either refuses with a sentence and leaves the clip as it was, or gives a clip
// that ValidateClip accepts, its plants found for every leg, which a walker then plays to a
// finite pose at any time.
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
  // Played inside its second loop, and at fixed times far into a run: every humanoid finite.
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  Walker walker;
  walker.speed = std::min(clip.Speed(), 20.0f);
  const Terrain plane = PlaneTerrain(8.0f, 4.0f, 0.5f);
  for (const float time : {1.5f * clip.Duration(), 4.0f, 1e5f}) {
    AnimateClipCrowd(tall.rig, clip, plane, {walker}, time, 1.0f / 60.0f, humanoids, locals,
                     targets);
    const Humanoid& h = humanoids[0];
    bool finite = std::isfinite(h.root_position_ws.x) && std::isfinite(h.root_position_ws.y) &&
                  std::isfinite(h.root_position_ws.z);
    for (const glm::quat& q : locals) finite = finite && std::isfinite(q.x + q.y + q.z + q.w);
    for (const HumanoidTarget& t : targets)
      finite = finite && std::isfinite(t.position_ws.x + t.position_ws.y + t.position_ws.z);
    if (!finite) Fail("a clip played to a pose not finite", clip.name);
  }
  return 0;
}
