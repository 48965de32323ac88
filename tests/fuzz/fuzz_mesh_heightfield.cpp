// Fuzz target: glTF mesh heightfields. LoadGltfHeightfield either refuses with a sentence and
// leaves the terrain as it was, or gives a terrain that validates, within the size limit.
#include <crowdik/heightfield.h>

#include <cstdio>
#include <cstdlib>

using namespace crowdik;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Terrain terrain;
  terrain.cell = 0.125f;
  if (const Error error =
          LoadGltfHeightfield({data, size}, CROWDIK_CORPUS_DATA, 0.05f, glm::vec3(0.0f), terrain)) {
    if (error.message.empty() || error.code != ErrorCode::kInvalidInput || terrain.cell != 0.125f) {
      std::fprintf(stderr,
                   "a refusal without a message, of another code, or changing the terrain: %s\n",
                   error.message.c_str());
      std::abort();
    }
    return 0;
  }
  if (const Error problem = terrain.Validate()) {
    std::fprintf(stderr, "a mesh heightfield does not validate: %s\n", problem.message.c_str());
    std::abort();
  }
  if (terrain.samples_x > kMaxHeightfieldSide || terrain.samples_z > kMaxHeightfieldSide) {
    std::fprintf(stderr, "a mesh heightfield larger than the maximum\n");
    std::abort();
  }
  return 0;
}
