// What the character reader (gltf_character.cpp) and the role-map inference and inspection
// (role_map.cpp) share: a skin's skeleton at rest (its bind pose, from the inverse bind
// matrices, or its node pose), its size, and the inferred role map as a JSON document that the
// role-map reader takes unchanged. Each throws json_reader::ReadError with a sentence naming the
// part of the file at fault.
#pragma once

#include "gltf_model.h"
#include "json_reader.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace crowdik::gltf {

using json_reader::json;

// A world matrix's place, and its scale (the mean of its axes' lengths).
inline glm::dvec3 Position(const glm::dmat4& m) { return glm::dvec3(m[3]); }
inline double UniformScale(const glm::dmat4& m) {
  const glm::dmat3 r(m);
  return (glm::length(r[0]) + glm::length(r[1]) + glm::length(r[2])) / 3.0;
}

// The elements of accessor `index`, `components` numbers each (1 SCALAR, 4 VEC4, 16 MAT4), of
// float or unsigned integer components (normalised when the accessor says so), every range
// checked, at most 2^26 elements.
std::vector<double> ReadNumbers(const tinygltf::Model& m, int index, int components,
                                const std::string& what);

// The file with the indices of its KHR_draco_mesh_compression primitives removed (their
// accessors have no buffer view, which tinygltf refuses), in `storage`: the skeleton can be read
// and the compressed mesh skipped (noted where it is measured). A file that names no such
// primitive, or whose JSON cannot be read, comes back as it is.
std::span<const std::uint8_t> WithoutDracoIndices(std::span<const std::uint8_t> file,
                                                  std::string& storage);

// A skin's skeleton at rest.
struct RestPose {
  std::vector<glm::dmat4> world;  // per node; a skin joint's is its bind pose unless node_pose
  std::vector<int> parent;        // per node, -1 for a root
  std::vector<char> in_skin;      // per node: a joint of the skin
  bool from_bind = false;  // the skin's inverse bind matrices gave its joints' world matrices
  double gap = 0.0;        // the farthest a joint's node pose lies from its bind pose (world units)
  int gap_node = -1;       // which joint, -1 when the two agree
  glm::dmat4 bind_space{1.0};  // the world of the inverse bind matrices (and the mesh's vertices)
};

// The rest pose of skin `skin`: every node's world matrix from its transforms (WorldMatrices),
// then, unless `node_pose`, each joint's from the skin's inverse bind matrices (the inverse of
// its matrix, read in the file's world as glTF defines it, or in the world of the skeleton's
// parent node where that fits the node pose better: an exporter's armature). Where the two
// poses agree within 1e-6 of the skeleton's size the node pose's matrices are kept as they are
// (the same pose, without the inverse's rounding). A skin without inverse bind matrices keeps
// its node pose, and so does one whose node pose has a joint that is not a turned and evenly
// scaled frame at a finite place (the reader refuses it, naming the joint, as a clip's would
// be). Refuses fewer inverse bind matrices than joints and matrices that cannot be inverted.
RestPose ReadRestPose(const tinygltf::Model& m, std::size_t skin, bool node_pose);

// A skeleton's size and shape at rest, in the file's world (y up) and crowdik's frame.
struct Measures {
  double height = 0.0;      // top of the mesh (or the highest joint) above the lowest point
  double leg_length = 0.0;  // the longer leg's hip to ankle along the bones; 0 without legs
  double units = 1.0;       // the skeleton's parent's scale: metres per unit of its joints
  bool from_mesh = false;   // height measured on the skinned mesh, not on the joints
};

// The inferred role map of skin `skin` (keys of docs/CHARACTER_FORMAT.md), what was measured,
// a line per inferred chain ("leg_l: LeftUpLeg > LeftLeg > LeftFoot > LeftToeBase (names)"),
// and notes (a mesh that was skipped). Refuses a skeleton in which no two legs are found.
struct Inferred {
  json roles;
  Measures measures;
  std::vector<std::string> lines;
  std::vector<std::string> notes;
};
Inferred InferRoleMap(const tinygltf::Model& m, std::size_t skin, const RestPose& pose);
// InferRoleMap where `infer`; else only the measures (height, units) and notes, roles empty.
Inferred InferOrMeasure(const tinygltf::Model& m, std::size_t skin, const RestPose& pose,
                        bool infer);

// The rotation about +y that turns the file's `forward` ("+z", "-z", "+x", "-x") onto +z.
glm::dquat ToCrowdik(const std::string& forward);

}  // namespace crowdik::gltf
