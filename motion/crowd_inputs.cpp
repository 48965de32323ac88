// The crowd's inputs of crowdik/crowd.h besides the walk itself (crowd.cpp): where a crowd fits
// on a terrain, and what the animators check before they index a rig or a terrain.
#include <crowdik/crowd.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace crowdik {

void FitCrowdArea(const Terrain& terrain, float seconds, CrowdDesc& desc) {
  constexpr float kFootMargin = 0.6f;  // how far beyond a walker's root its feet reach, metres
  const float longest = seconds * desc.max_speed * desc.max_scale;
  const float length = static_cast<float>(terrain.samples_x - 1) * terrain.cell;
  const float depth = static_cast<float>(terrain.samples_z - 1) * terrain.cell;
  const float drift = longest * std::sin(desc.max_heading);
  const float x0 = terrain.origin_ws.x + kFootMargin;
  const float z_mid = terrain.origin_ws.z + 0.5f * depth;
  const float z_half = std::max(0.5f * depth - kFootMargin - drift, 0.0f);
  desc.area_min = glm::vec2(x0, z_mid - z_half);
  desc.area_max =
      glm::vec2(std::max(x0, terrain.origin_ws.x + length - kFootMargin - longest), z_mid + z_half);
}

Error ValidateCrowdInputs(const Rig& rig, const Terrain& terrain) {
  if (Error error = ValidateRig(rig)) return InvalidInput("rig: " + error.message);
  if (Error error = terrain.Validate()) return error;
  const char* fix =
      "; the crowd animators plant feet on leg chains: give the rig at least one "
      "chain of role leg";
  if (rig.chains.empty()) return InvalidInput(std::string("rig: the rig has no chains") + fix);
  if (rig.info.leg_count == 0)
    return InvalidInput("rig: none of the rig's " + std::to_string(rig.chains.size()) +
                        " chains is a leg" + fix);
  return {};
}

}  // namespace crowdik
