// The stages of crowdik_make_characters, shared by its files (private to the program): the
// skeleton in crowdik's frame (skeleton.cpp), the glTF model of its nodes, skin and body
// (model.cpp), the clips solved by the CPU reference and written as animations (clips.cpp,
// gait.h), the committed characters (make_characters.cpp) and the characters "as they come"
// (wild.cpp, wild_traits.cpp).
#pragma once

#include <crowdik/character.h>
#include <crowdik/error.h>
#include <crowdik/humanoid.h>

#include <tiny_gltf.h>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <functional>
#include <string>
#include <vector>

namespace characters {

constexpr double kPi = 3.14159265358979323846;

// ---- The skeleton (skeleton.cpp) ----

// One joint of the skeleton in crowdik's frame (metres, y up, facing +z, x the left), at rest.
struct Joint {
  std::string name;
  int parent;  // index in the list, -1 for the first; parents come before their children
  glm::dvec3 position;
};

// The proportions of a character, metres: the pelvis stands 3 cm above the hips, on the legs.
struct Body {
  double spine, chest, neck, head;      // segment lengths above the pelvis
  double hip, thigh, calf, ankle, toe;  // half the hip width, leg bones, ankle height, toe
  double shoulder, clavicle, upper_arm, forearm;
};

// The humanoid's 22 joints (23 with `floor_root`, a root on the floor first) from its
// proportions, named by `names` in this order: [root,] pelvis, spine 1 and 2, chest, neck,
// head, then per side (left first) clavicle, upper arm, forearm, hand, then per side thigh,
// calf, foot, toe.
std::vector<Joint> Skeleton(const Body& b, const std::vector<std::string>& names, bool floor_root);

// How a file lays the character out: its frame (from crowdik's), the axis of each joint's own
// frame that runs along its bone, and an optional parent node above the skeleton.
struct Convention {
  glm::dquat file_from_crowdik;  // the character's facing in the file
  int bone_axis;                 // 0: +x along the bone, 1: +y
  bool armature;                 // Blender's "Armature": z-up to y-up, centimetres
};

// A joint's own frame at rest, in the file's world: bone_axis along its bone (to its first
// child; a leaf along its parent's bone), another axis toward the character's front (or up,
// for a bone that runs forward).
glm::dquat JointFrame(const std::vector<Joint>& j, std::size_t k, const Convention& c);

// ---- The model (model.cpp) ----

// Appends bytes and accessors to a model's one buffer.
struct Writer {
  tinygltf::Model model;
  std::vector<unsigned char>& data() { return model.buffers[0].data; }

  int View(const void* bytes, std::size_t size, int target);
  int Accessor(int view, int component, std::size_t count, int type);
};

std::vector<double> Doubles(glm::dvec3 v);
std::vector<double> Doubles(glm::dquat q);

// A character's file: its model, and each node's world matrix at rest and parent (-1: none).
struct File {
  tinygltf::Model model;
  std::vector<glm::dmat4> world;
  std::vector<int> parent;
};

// The character as a glTF model: the skeleton's nodes with their local transforms, the skin,
// and a body of a box per bone bound to the bone's parent joint.
File Character(const std::string& name, const std::vector<Joint>& j, const Convention& c);

// Writes the model as a .gltf (embedded buffer) or, for a path ending in ".glb", a .glb.
crowdik::Error Write(tinygltf::Model& model, const std::string& path);

// ---- Clips (clips.cpp) ----

constexpr float kFps = 60.0f;

// One frame of a clip's input: what the solver takes for the one humanoid.
struct ClipInput {
  crowdik::Humanoid humanoid{};
  std::vector<glm::quat> locals;
  std::vector<crowdik::HumanoidTarget> targets;
};
using MakeInput = std::function<void(float time, float dt, ClipInput& in)>;

// The leg chains' hip-to-ankle length, metres.
float LegLength(const crowdik::Rig& rig);
// Each rig joint's position at rest, relative to the root.
std::vector<glm::vec3> RestPositions(const crowdik::Rig& rig);

// The built-in walk of one walker on flat ground, along +x from (2, 0), sized to the legs.
MakeInput Walk(const crowdik::Rig& rig, const crowdik::Terrain& plane, float& seconds);
// The gaits of gait.h: the committed characters' run, that run with a left arm that does not
// loop, and a walk with double support.
enum class Gait { kRun, kDriftingArmRun, kWalk };
// A gait of the one humanoid along +z from the origin, the root facing +z, a loop `seconds`
// long: the legs' targets planted and swung (solved by the CPU reference), the arms and spine
// as animated.
MakeInput GaitInput(const crowdik::Rig& rig, Gait gait, float& seconds);
// The gait's speed on the rig, metres a second: the root's, or in place the planted foot's.
float GaitSpeed(const crowdik::Rig& rig, Gait gait);

// Where a clip's root goes: with the solved poses (root motion), or held over the origin in x
// and z while the body moves as solved ("in place", as exported clips for engines come).
enum class Travel { kRootMotion, kInPlace };

// One loop of `input` (seconds long, a whole number of frames at kFps) solved by the CPU
// reference on `plane`, added to the model as the animation `name` (empty: none): a rotation
// channel per joint and the root's translation, in the file's joint frames. The poses are
// brought back to the clip's own frame (the first frame's root at the origin in x and z,
// facing +z; in place: each frame's root over the origin but for a drift of 1 mm forward over
// the loop, as exported in-place clips drift) and then to the file's. Throws
// std::runtime_error when the solver fails or flags a frame.
void AddClip(File& file, const crowdik::Character& character, const std::string& name,
             const crowdik::Terrain& plane, const MakeInput& input, float seconds,
             Travel travel = Travel::kRootMotion);

// ---- The characters "as they come" (wild.cpp) ----

// Writes the files of wild.cpp into `dir` (which must exist), each with its NAME.truth.json
// and the role map it was solved with, NAME.roles.json; prints each file's path. Throws
// std::runtime_error naming the file at fault.
void WriteWildCharacters(const std::string& dir);

}  // namespace characters
