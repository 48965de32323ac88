// Characters as they come, made in the tests from the committed tall and stocky characters
// (scenes/characters/): their models edited with tinygltf (joints renamed, scaled under an
// armature, posed away from their bind pose, given fingers and twist bones) and written as
// .glb bytes, so that the role-map, bind-pose and units tests need no generated file.
#pragma once

#include <crowdik/character.h>
#include <crowdik/error.h>
#include <crowdik/scene.h>

#include <tiny_gltf.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace crowdik::test_characters {

inline const std::filesystem::path kCharacters = CROWDIK_CHARACTER_DIR;

inline tinygltf::Model Model(const std::string& name) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  loader.LoadASCIIFromFile(&m, &err, &warn, (kCharacters / (name + ".gltf")).string());
  return m;
}

inline std::string Glb(const tinygltf::Model& model) {
  tinygltf::Model m = model;
  std::ostringstream glb;
  tinygltf::TinyGLTF writer;
  writer.WriteGltfSceneToStream(&m, glb, false, true);
  return glb.str();
}

inline int NodeIndex(const tinygltf::Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

// Every node's world matrix from its translation, rotation and scale (the test files' nodes
// have no matrices).
inline std::vector<glm::dmat4> Worlds(const tinygltf::Model& m) {
  std::vector<int> parent(m.nodes.size(), -1);
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    for (const int c : m.nodes[i].children)
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
  std::vector<glm::dmat4> world(m.nodes.size());
  std::function<glm::dmat4(int)> at = [&](int n) {
    const tinygltf::Node& node = m.nodes[static_cast<std::size_t>(n)];
    glm::dmat4 local(1.0);
    if (node.translation.size() == 3)
      local =
          glm::translate(local, {node.translation[0], node.translation[1], node.translation[2]});
    if (node.rotation.size() == 4)
      local *= glm::mat4_cast(
          glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
    if (node.scale.size() == 3)
      local = glm::scale(local, {node.scale[0], node.scale[1], node.scale[2]});
    const int p = parent[static_cast<std::size_t>(n)];
    return p < 0 ? local : at(p) * local;
  };
  for (std::size_t i = 0; i < m.nodes.size(); ++i) world[i] = at(static_cast<int>(i));
  return world;
}

// The skin's inverse bind matrices as the file holds them, per joint.
inline std::vector<glm::dmat4> InverseBinds(const tinygltf::Model& m) {
  const tinygltf::Skin& skin = m.skins[0];
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(skin.inverseBindMatrices)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const unsigned char* data =
      m.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
  std::vector<glm::dmat4> out(skin.joints.size());
  for (std::size_t j = 0; j < out.size(); ++j) {
    float f[16];
    std::memcpy(f, data + 64 * j, 64);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) out[j][c][r] = f[c * 4 + r];
  }
  return out;
}

// Gives skin 0 inverse bind matrices of its node pose as it is now (a new accessor at the end
// of buffer 0): the file's bind pose becomes its node pose.
inline void Rebind(tinygltf::Model& m) {
  const std::vector<glm::dmat4> world = Worlds(m);
  tinygltf::Skin& skin = m.skins[0];
  std::vector<unsigned char>& buffer = m.buffers[0].data;
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = 64 * skin.joints.size();
  for (const int j : skin.joints) {
    const glm::mat4 inverse(glm::inverse(world[static_cast<std::size_t>(j)]));
    const auto* bytes = reinterpret_cast<const unsigned char*>(&inverse[0][0]);
    buffer.insert(buffer.end(), bytes, bytes + 64);
  }
  m.bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(m.bufferViews.size() - 1);
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = TINYGLTF_TYPE_MAT4;
  accessor.count = skin.joints.size();
  m.accessors.push_back(accessor);
  skin.inverseBindMatrices = static_cast<int>(m.accessors.size() - 1);
}

// Adds a joint of the skin named `name` under `parent`, `offset` from it in its frame.
inline int AddJoint(tinygltf::Model& m, const std::string& parent, const std::string& name,
                    glm::dvec3 offset) {
  tinygltf::Node node;
  node.name = name;
  node.translation = {offset.x, offset.y, offset.z};
  m.nodes.push_back(node);
  const int index = static_cast<int>(m.nodes.size() - 1);
  m.nodes[static_cast<std::size_t>(NodeIndex(m, parent))].children.push_back(index);
  m.skins[0].joints.push_back(index);
  return index;
}

// Multiplies the skinned mesh's vertex positions by `factor` (the test files' are tightly
// packed floats), so that a skeleton scaled under its armature keeps its skin.
inline void ScalePositions(tinygltf::Model& m, double factor) {
  for (tinygltf::Mesh& mesh : m.meshes)
    for (tinygltf::Primitive& p : mesh.primitives) {
      tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(p.attributes.at("POSITION"))];
      const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
      unsigned char* data =
          m.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
      for (std::size_t i = 0; i < 3 * a.count; ++i) {
        float f;
        std::memcpy(&f, data + 4 * i, 4);
        f = static_cast<float>(f * factor);
        std::memcpy(data + 4 * i, &f, 4);
      }
      for (double& x : a.minValues) x *= factor;
      for (double& x : a.maxValues) x *= factor;
    }
}

// The skinned mesh's extent in y (its accessor's min and max).
inline double MeshHeight(const tinygltf::Model& m) {
  const tinygltf::Accessor& a =
      m.accessors[static_cast<std::size_t>(m.meshes[0].primitives[0].attributes.at("POSITION"))];
  return a.maxValues[1] - a.minValues[1];
}

// Renames the joints by `names` (old name to new); the skin's bind is unchanged.
inline void Rename(tinygltf::Model& m, const std::map<std::string, std::string>& names) {
  for (tinygltf::Node& n : m.nodes)
    if (const auto found = names.find(n.name); found != names.end()) n.name = found->second;
}

inline Error Load(const std::string& bytes, const std::string& roles, Character& c,
                  const CharacterOptions& options = {}) {
  return LoadGltfCharacter({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                           kCharacters, roles, options, c);
}

inline std::string RolesText(const std::string& name) {
  std::string text;
  if (Error error = ReadFile(kCharacters / (name + ".roles.json"), 1 << 20, text)) return "";
  return text;
}

}  // namespace crowdik::test_characters
