// The characters "as they come" (wild.cpp): what each file is, and the stages that give it
// its trait and write what the generator knows of it (wild_traits.cpp).
#pragma once

#include "characters.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace characters {

// The trait a file adds to its T-pose, metre twin after its clips are solved on the twin's rig
// (Mixamo's skeleton and the centimetres are the skeleton and convention it is made with; the
// drifting arm is its run).
enum class Trait { kNone, kCrouchRest, kUnnamed, kArmLoop, kDraco };

struct WildFile {
  std::string name;           // the file is NAME.glb
  std::vector<Joint> joints;  // in crowdik's frame at rest, the T-pose (the bind pose)
  Convention convention;
  Trait trait;
};

// Gives the file its trait: the crouch as its nodes' rest pose, its names removed, or the
// mesh compression extension declared (kNone and kArmLoop change nothing here).
void ApplyTrait(const WildFile& w, File& file);

// What the generator knows of the file, for the tests to check a reader against: joint count,
// height at the bind pose (metres and the file's units), facing, unit scale, and per
// animation its name (or null), duration, keys, speed (`speeds`, one per animation), root
// travel per loop, whether it is in place, and its worst loop error (any joint, and of the feet
// and pelvis).
nlohmann::json Truth(const WildFile& w, const File& file, const std::vector<float>& speeds);

}  // namespace characters
