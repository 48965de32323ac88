// What the clip tests share (tests/import/gltf_clip_test.cpp, tests/motion/clip_test.cpp): the
// test characters of scenes/characters/ and their clips, read or failing the test.
#pragma once

#include <crowdik/character.h>

#include <tiny_gltf.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace crowdik::test {

inline const std::filesystem::path kCharacterDir = CROWDIK_CHARACTER_DIR;

inline Character ReadCharacter(const std::string& name) {
  Character c;
  const Error error = ReadGltfCharacter(kCharacterDir / (name + ".gltf"),
                                        kCharacterDir / (name + ".roles.json"), c);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return c;
}

inline Clip ReadClip(const Character& c, const std::string& file, const std::string& clip_name) {
  Clip clip;
  const Error error = ReadGltfClip(kCharacterDir / (file + ".gltf"), c, clip_name, clip);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return clip;
}

inline tinygltf::Model TallModel() {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadASCIIFromFile(&m, &err, &warn, (kCharacterDir / "tall.gltf").string()));
  return m;
}

inline int NodeIndex(const tinygltf::Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name) return static_cast<int>(i);
  FAIL("no node " << name);
  return -1;
}

// The first leg's hip-to-ankle length at scale 1.
inline float LegLength(const Rig& rig) {
  const RigChain& leg = rig.chains[0];
  float length = 0.0f;
  for (std::uint32_t k = 1; k <= leg.effector; ++k)
    length += glm::length(rig.joints[leg.joint[k]].offset_ls);
  return length;
}

// The clip's pose at sample k, in its own frame, at scale 1.
inline std::vector<JointPose> ClipPose(const Rig& rig, const Clip& clip, std::uint32_t k) {
  Humanoid h{};
  h.root_position_ws = clip.root_positions[k];
  h.scale = 1.0f;
  h.root_rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  const std::size_t joints = rig.joints.size();
  std::vector<JointPose> pose(joints);
  ForwardKinematics(rig, h, std::span(clip.locals).subspan(k * joints, joints), pose);
  return pose;
}

}  // namespace crowdik::test
