// crowdik_make_characters: writes the two test characters of scenes/characters/, glTF 2.0 files
// made by crowdik itself (nothing downloaded), of different proportions and conventions:
//   tall.gltf    1.85 m, long legs, Blender's conventions: the skeleton under an "Armature"
//                node that turns Blender's z-up into glTF's y-up and scales centimetres to
//                metres; each joint's +y along its bone; facing +z in the file's world.
//   stocky.gltf  1.35 m, short legs, wide hips, a "root" joint on the floor above the pelvis,
//                each joint's +x along its bone (Maya's habit); facing +x.
// Each has a skinned body (a box per bone) and two looping clips with root motion, "walk" and
// "run": crowdik's own motion solved by its CPU reference on flat ground (the built-in walk at
// the character's size; a run made here, with a flight phase), turned into the file's joint
// frames. The files are committed; ctest's characters_up_to_date checks that this program
// writes them unchanged.
// With --wild it writes instead the characters "as they come" of wild.cpp (into the build tree,
// never committed): one trait of real exported files each.
// Usage: crowdik_make_characters output-dir (the role maps are read from the source tree's
// scenes/characters), or crowdik_make_characters --wild output-dir.
#include "characters.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace {

using namespace characters;

// The character's two clips, added to its model (written to `path`, read back through its
// role map for the rig).
void AddClips(File& file, const std::string& path, const std::string& roles) {
  crowdik::Character character;
  if (crowdik::Error e = crowdik::ReadGltfCharacter(path, roles, character))
    throw std::runtime_error(e.message);
  // Flat ground along +x for the walk, along +z (x from -2 m) for the run.
  const crowdik::Terrain along_x = crowdik::PlaneTerrain(40.0f, 4.0f, 0.05f);
  crowdik::Terrain along_z = crowdik::PlaneTerrain(4.0f, 40.0f, 0.05f);
  along_z.origin_ws.x = -2.0f;
  float seconds = 0.0f;
  const MakeInput walk = Walk(character.rig, along_x, seconds);
  AddClip(file, character, "walk", along_x, walk, seconds);
  const MakeInput run = GaitInput(character.rig, Gait::kRun, seconds);
  AddClip(file, character, "run", along_z, run, seconds);
}

// The committed characters, written into `dir`; 0, or 1 after a message on stderr.
int WriteCommitted(const std::string& dir) {
  const Body tall{0.11, 0.14, 0.21, 0.13, 0.11, 0.48, 0.46, 0.085, 0.16, 0.045, 0.15, 0.30, 0.28};
  const Body stocky{0.08, 0.10, 0.15, 0.11, 0.13, 0.32, 0.31, 0.07, 0.12, 0.04, 0.12, 0.21, 0.19};
  const std::vector<std::string> tall_names = {
      "Hips",         "Spine",     "Spine1",      "Spine2",      "Neck",          "Head",
      "LeftShoulder", "LeftArm",   "LeftForeArm", "LeftHand",    "RightShoulder", "RightArm",
      "RightForeArm", "RightHand", "LeftUpLeg",   "LeftLeg",     "LeftFoot",      "LeftToeBase",
      "RightUpLeg",   "RightLeg",  "RightFoot",   "RightToeBase"};
  const std::vector<std::string> stocky_names = {
      "root",    "pelvis",  "spine_a", "spine_b", "chest",   "neck",    "head",    "clav_l",
      "upper_l", "elbow_l", "wrist_l", "clav_r",  "upper_r", "elbow_r", "wrist_r", "hip_l",
      "knee_l",  "ankle_l", "ball_l",  "hip_r",   "knee_r",  "ankle_r", "ball_r"};
  const Convention blender{glm::dquat(1.0, 0.0, 0.0, 0.0), 1, true};
  const Convention x_forward{glm::angleAxis(kPi / 2.0, glm::dvec3(0.0, 1.0, 0.0)), 0, false};
  struct Out {
    const char* name;
    File file;
  } outs[] = {{"tall", Character("tall", Skeleton(tall, tall_names, false), blender)},
              {"stocky", Character("stocky", Skeleton(stocky, stocky_names, true), x_forward)}};
  for (Out& o : outs) {
    const std::string path = dir + "/" + o.name + ".gltf";
    const std::string roles = std::string(CROWDIK_ROLES_DIR "/") + o.name + ".roles.json";
    try {
      if (const crowdik::Error e = Write(o.file.model, path)) throw std::runtime_error(e.message);
      AddClips(o.file, path, roles);
      if (const crowdik::Error e = Write(o.file.model, path)) throw std::runtime_error(e.message);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "crowdik_make_characters: %s: %s\n", o.name, e.what());
      return 1;
    }
    std::printf("%s\n", path.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2) return WriteCommitted(argv[1]);
  if (argc == 3 && std::strcmp(argv[1], "--wild") == 0) {
    try {
      WriteWildCharacters(argv[2]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "crowdik_make_characters: %s\n", e.what());
      return 1;
    }
    return 0;
  }
  std::fprintf(stderr,
               "usage: crowdik_make_characters output-dir\n"
               "       crowdik_make_characters --wild output-dir\n");
  return 2;
}
