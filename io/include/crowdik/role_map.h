// crowdik/role_map.h: what crowdik makes of a glTF character on its own (crowdik::io): its
// skeleton, size, facing and animations, and the role map it infers from the joints' names
// (Mixamo, Unreal's mannequin, Rigify, plain names) or, unnamed, from the skeleton's shape.
// `crowdik inspect` prints it; a scene that names a glTF file without a role map uses the
// inferred one (docs/CHARACTER_FORMAT.md, "The automatic role map").
#pragma once

#include <crowdik/error.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace crowdik {

// One joint of the skin, in the file's terms.
struct InspectedJoint {
  std::string name;  // the node's name, "node N" when it has none
  int node = -1;     // its index in the file's nodes
  int parent = -1;   // the nearest joint above it (an index into GltfInspection::joints), -1
  int depth = 0;     // joints above it
};

// One animation of the file.
struct InspectedAnimation {
  std::string name;  // its name, "" when it has none (a scene picks it by index)
  std::uint32_t index = 0;
  double duration = 0.0;     // seconds, its first key to its last
  std::size_t keys = 0;      // key times of its longest channel
  double root_travel = 0.0;  // metres, the rig root's ground distance from start to end
  bool in_place = false;     // root_travel under 5 % of the leg length: the engine moves it
};

struct GltfInspection {
  std::uint32_t skins = 0;             // the file's skins
  std::uint32_t skin = 0;              // the one inspected
  std::vector<InspectedJoint> joints;  // its joints, each after the joint above it
  bool bind_pose = false;              // the rest pose is the skin's bind pose
  double pose_gap = 0.0;               // metres: how far the node pose lies from the bind pose
  std::string pose_gap_joint;          // where it lies farthest
  double units = 1.0;                  // the file's unit in metres (the skeleton's parent's scale)
  double height = 0.0;                 // metres at the rest pose (the mesh's, or the joints')
  double leg_length = 0.0;             // metres, hip to ankle along the bones
  bool height_from_mesh = false;
  std::string forward;  // the file's axis the character faces: +z, -z, +x or -x
  std::vector<InspectedAnimation> animations;
  std::string roles;                // the inferred role map, JSON that the role-map reader takes
  std::vector<std::string> chains;  // one line per inferred chain
  std::vector<std::string> notes;   // a mesh skipped, a node pose away from the bind pose
};

// Inspects skin `skin` of the glTF file `gltf` (a .glb's bytes or a .gltf's text, external
// buffers from `base_dir`): its joints, rest pose, size, facing, animations and inferred role
// map. kInvalidInput, `out` left as it was, naming the cause: what LoadGltfCharacter refuses
// of the file, a skin past the file's, no legs found.
Error InspectGltf(std::span<const std::uint8_t> gltf, const std::filesystem::path& base_dir,
                  std::uint32_t skin, GltfInspection& out);

// Reads the file (kIo naming it when it cannot be read) and inspects it as above.
Error ReadGltfInspection(const std::filesystem::path& gltf, std::uint32_t skin,
                         GltfInspection& out);

}  // namespace crowdik
