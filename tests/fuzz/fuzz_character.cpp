// Fuzz target: glTF characters. The bytes are a glTF file (.gltf text or .glb), read through the
// tall test character's role map (scenes/characters/tall.roles.json): LoadGltfCharacter either
// refuses with a sentence and leaves the character as it was, or gives a rig that ValidateRig
// accepts, one node per joint.
#include <crowdik/character.h>
#include <crowdik/scene.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace crowdik;

namespace {

const std::filesystem::path kCharacters = CROWDIK_CHARACTER_DIR;

const std::string& Roles() {
  static const std::string roles = [] {
    std::string text;
    if (ReadFile(kCharacters / "tall.roles.json", 1 << 20, text)) std::abort();
    return text;
  }();
  return roles;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Character character;
  character.nodes = {-7};
  if (const Error error = LoadGltfCharacter({data, size}, kCharacters, Roles(), character)) {
    if (error.message.empty() || error.code != ErrorCode::kInvalidInput ||
        character.nodes != std::vector<int>{-7}) {
      std::fprintf(stderr,
                   "a refusal without a message, of another code, or changing the "
                   "character: %s\n",
                   error.message.c_str());
      std::abort();
    }
    return 0;
  }
  if (const Error problem = ValidateRig(character.rig)) {
    std::fprintf(stderr, "a character's rig does not validate: %s\n", problem.message.c_str());
    std::abort();
  }
  if (character.nodes.size() != character.rig.joints.size()) {
    std::fprintf(stderr, "a character without one node per joint\n");
    std::abort();
  }
  return 0;
}
