// What wild_characters_test.cpp reads the characters as they come with: the .glb's chunks,
// tinygltf's model, the nodes' world matrices by forward kinematics of the tests' own (at
// rest, at the bind pose, at a clip's key), and the accessors' floats.
#pragma once

#include <tiny_gltf.h>
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace wild {

using nlohmann::json;

inline const std::string kDir = CROWDIK_WILD_CHARACTER_DIR;

// A .glb's JSON and binary chunks.
struct Glb {
  json gltf;
  std::vector<unsigned char> bin;
};

inline Glb ReadGlb(const std::string& name) {
  std::ifstream in(kDir + "/" + name + ".glb", std::ios::binary);
  REQUIRE(in);
  const std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in), {}};
  REQUIRE(bytes.size() >= 28);
  REQUIRE(std::memcmp(bytes.data(), "glTF", 4) == 0);
  std::uint32_t json_length = 0, bin_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  REQUIRE(28 + std::size_t{json_length} <= bytes.size());
  std::memcpy(&bin_length, bytes.data() + 20 + json_length, 4);
  REQUIRE(28 + std::size_t{json_length} + bin_length <= bytes.size());
  Glb glb;
  glb.gltf = json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_length);
  glb.bin.assign(bytes.begin() + 28 + json_length, bytes.begin() + 28 + json_length + bin_length);
  return glb;
}

inline std::vector<unsigned char> GlbBytes(const Glb& glb) {
  std::string text = glb.gltf.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<unsigned char> bin = glb.bin;
  while (bin.size() % 4) bin.push_back(0);
  const auto u32 = [](std::vector<unsigned char>& out, std::size_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<unsigned char>(v >> (8 * k)));
  };
  std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
  u32(out, 2);
  u32(out, 28 + text.size() + bin.size());
  u32(out, text.size());
  out.insert(out.end(), {'J', 'S', 'O', 'N'});
  out.insert(out.end(), text.begin(), text.end());
  u32(out, bin.size());
  out.insert(out.end(), {'B', 'I', 'N', 0});
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

// The file read by tinygltf. draco.glb's compressed mesh is left out first (tinygltf, built
// without Draco, refuses its accessors without buffer views): its skeleton and clips are read.
inline tinygltf::Model Load(const std::string& name) {
  Glb glb = ReadGlb(name);
  if (name == "draco") {
    glb.gltf.erase("meshes");
    glb.gltf.erase("extensionsUsed");
    glb.gltf.erase("extensionsRequired");
    for (json& node : glb.gltf["nodes"]) node.erase("mesh"), node.erase("skin");
  }
  const std::vector<unsigned char> bytes = GlbBytes(glb);
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool loaded = loader.LoadBinaryFromMemory(&m, &err, &warn, bytes.data(),
                                                  static_cast<unsigned int>(bytes.size()));
  INFO(name << ": " << err << warn);
  REQUIRE(loaded);
  return m;
}

inline json Truth(const std::string& name) {
  std::ifstream in(kDir + "/" + name + ".truth.json");
  REQUIRE(in);
  return json::parse(in);
}

// An accessor's floats (the generator's files hold tightly packed float accessors).
inline std::vector<float> Floats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(index));
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const std::size_t n = a.count * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(
                                      static_cast<std::uint32_t>(a.type)));
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  REQUIRE(v.byteOffset + a.byteOffset + n * sizeof(float) <= m.buffers[0].data.size());
  std::vector<float> out(n);
  std::memcpy(out.data(), m.buffers[0].data.data() + v.byteOffset + a.byteOffset,
              n * sizeof(float));
  return out;
}

// A node's local transform as translation, rotation and scale.
struct Trs {
  glm::dvec3 t{0.0}, s{1.0};
  glm::dquat r{1.0, 0.0, 0.0, 0.0};
  glm::dmat4 Matrix() const {
    return glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(r) * glm::scale(glm::dmat4(1.0), s);
  }
};

inline std::vector<Trs> NodePose(const tinygltf::Model& m) {
  std::vector<Trs> pose(m.nodes.size());
  for (std::size_t k = 0; k < m.nodes.size(); ++k) {
    const tinygltf::Node& n = m.nodes[k];
    REQUIRE(n.matrix.empty());
    if (n.translation.size() == 3)
      pose[k].t = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.scale.size() == 3) pose[k].s = {n.scale[0], n.scale[1], n.scale[2]};
    if (n.rotation.size() == 4)
      pose[k].r = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
  }
  return pose;
}

// Every node's world matrix for the local pose `pose`.
inline std::vector<glm::dmat4> World(const tinygltf::Model& m, const std::vector<Trs>& pose) {
  std::vector<int> parent(m.nodes.size(), -1);
  for (std::size_t k = 0; k < m.nodes.size(); ++k)
    for (const int c : m.nodes[k].children)
      parent[static_cast<std::size_t>(c)] = static_cast<int>(k);
  std::vector<glm::dmat4> world(m.nodes.size());
  std::vector<char> done(m.nodes.size(), 0);
  const auto solve = [&](auto&& self, std::size_t k) -> glm::dmat4 {
    if (!done[k]) {
      const int p = parent[k];
      world[k] =
          (p < 0 ? glm::dmat4(1.0) : self(self, static_cast<std::size_t>(p))) * pose[k].Matrix();
      done[k] = 1;
    }
    return world[k];
  };
  for (std::size_t k = 0; k < m.nodes.size(); ++k) solve(solve, k);
  return world;
}

// The skin's joints at the bind pose: the inverses of the inverse bind matrices.
inline std::vector<glm::dmat4> BindPose(const tinygltf::Model& m) {
  const tinygltf::Skin& skin = m.skins.at(0);
  const std::vector<float> ibm = Floats(m, skin.inverseBindMatrices);
  std::vector<glm::dmat4> bind;
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    bind.push_back(glm::inverse(glm::dmat4(glm::make_mat4(ibm.data() + 16 * j))));
  return bind;
}

// The bind pose by node (the identity for a node that is not a joint).
inline std::vector<glm::dmat4> BindByNode(const tinygltf::Model& m) {
  const std::vector<glm::dmat4> bind = BindPose(m);
  std::vector<glm::dmat4> out(m.nodes.size(), glm::dmat4(1.0));
  for (std::size_t j = 0; j < bind.size(); ++j)
    out[static_cast<std::size_t>(m.skins[0].joints[j])] = bind[j];
  return out;
}

// The node pose at key `key` of animation `a` (its channels share one time accessor).
inline std::vector<Trs> PoseAt(const tinygltf::Model& m, const tinygltf::Animation& a,
                               std::size_t key) {
  std::vector<Trs> pose = NodePose(m);
  for (const tinygltf::AnimationChannel& c : a.channels) {
    const std::vector<float> v = Floats(m, a.samplers[static_cast<std::size_t>(c.sampler)].output);
    Trs& p = pose[static_cast<std::size_t>(c.target_node)];
    if (c.target_path == "translation") p.t = {v[3 * key], v[3 * key + 1], v[3 * key + 2]};
    if (c.target_path == "rotation")
      p.r = glm::dquat(v[4 * key + 3], v[4 * key], v[4 * key + 1], v[4 * key + 2]);
  }
  return pose;
}

inline std::size_t Keys(const tinygltf::Model& m, const tinygltf::Animation& a) {
  return m.accessors.at(static_cast<std::size_t>(a.samplers.at(0).input)).count;
}

inline int NodeNamed(const tinygltf::Model& m, const std::string& name) {
  for (std::size_t k = 0; k < m.nodes.size(); ++k)
    if (m.nodes[k].name == name) return static_cast<int>(k);
  FAIL("no node named " << name);
  return -1;
}

inline glm::dvec3 Position(const glm::dmat4& m) { return glm::dvec3(m[3]); }

inline double AngleDegrees(const glm::dquat& a, const glm::dquat& b) {
  return glm::degrees(2.0 * std::acos(std::min(1.0, std::abs(glm::dot(a, b)))));
}

inline const char* const kNames[] = {"tpose_metres", "mixamo",   "centimetres", "crouch_rest",
                                     "unnamed",      "arm_loop", "draco"};

}  // namespace wild
