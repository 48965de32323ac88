// What the clip tests share (tests/io/gltf_clip_test.cpp, tests/motion/clip_test.cpp): the
// test characters of scenes/characters/ and their clips, read or failing the test, and their
// files edited into clips as they come from elsewhere: recorded in place, an arm missing its
// loop.
#pragma once

#include <crowdik/character.h>

#include <tiny_gltf.h>
#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <filesystem>
#include <sstream>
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

inline tinygltf::Model CharacterModel(const std::string& name) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadASCIIFromFile(&m, &err, &warn, (kCharacterDir / (name + ".gltf")).string()));
  return m;
}

// The model as a .glb, written by tinygltf.
inline std::string Glb(tinygltf::Model m) {
  std::ostringstream glb;
  tinygltf::TinyGLTF gltf;
  gltf.WriteGltfSceneToStream(&m, glb, false, true);
  return glb.str();
}

// The clip `animation` of a .glb's bytes, or the error LoadGltfClip gives.
inline Error LoadClip(const std::string& glb, const Character& c, const std::string& animation,
                      Clip& clip) {
  return LoadGltfClip({reinterpret_cast<const std::uint8_t*>(glb.data()), glb.size()},
                      kCharacterDir, c, animation, clip);
}
inline Clip LoadClip(const std::string& glb, const Character& c, const std::string& animation) {
  Clip clip;
  const Error error = LoadClip(glb, c, animation, clip);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return clip;
}

// The float data of an accessor of the model (the test characters' are tightly packed, in one
// buffer).
inline float* AccessorFloats(tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  return reinterpret_cast<float*>(m.buffers[static_cast<std::size_t>(v.buffer)].data.data() +
                                  v.byteOffset + a.byteOffset);
}

// The sampler of the channel of animation `animation` that animates `path` of joint `node`.
inline const tinygltf::AnimationSampler& ChannelSampler(tinygltf::Model& m,
                                                        const std::string& animation,
                                                        const std::string& node,
                                                        const std::string& path) {
  for (const tinygltf::Animation& a : m.animations) {
    if (a.name != animation) continue;
    for (const tinygltf::AnimationChannel& ch : a.channels)
      if (ch.target_node == NodeIndex(m, node) && ch.target_path == path)
        return a.samplers[static_cast<std::size_t>(ch.sampler)];
  }
  FAIL("no " << path << " channel of " << node << " in " << animation);
  return m.animations[0].samplers[0];
}

// The animation made in place, as clips come from engines that move the character themselves:
// the translation keys of its root joint (`root`, the rig's joint 0) less the share of the
// loop's travel their time has come to, so that the last key is where the first is and the root
// only sways about it.
inline void MakeInPlace(tinygltf::Model& m, const std::string& animation, const std::string& root) {
  const tinygltf::AnimationSampler& s = ChannelSampler(m, animation, root, "translation");
  const std::size_t keys = m.accessors[static_cast<std::size_t>(s.input)].count;
  const float* times = AccessorFloats(m, s.input);
  float* t = AccessorFloats(m, s.output);
  const glm::vec3 travel(t[3 * (keys - 1)] - t[0], t[3 * (keys - 1) + 1] - t[1],
                         t[3 * (keys - 1) + 2] - t[2]);
  for (std::size_t k = 0; k < keys; ++k) {
    const float share = (times[k] - times[0]) / (times[keys - 1] - times[0]);
    for (int i = 0; i < 3; ++i) t[3 * k + i] -= share * travel[i];
  }
}

// The animation's rotation keys of `joint` turned more and more about the joint's own x, by
// `degrees` times the share of the clip their time has come to: the joint drifts away from its
// loop, ending that far from where it starts.
inline void MissLoop(tinygltf::Model& m, const std::string& animation, const std::string& joint,
                     double degrees) {
  const tinygltf::AnimationSampler& s = ChannelSampler(m, animation, joint, "rotation");
  const std::size_t keys = m.accessors[static_cast<std::size_t>(s.output)].count;
  const float* times = AccessorFloats(m, s.input);
  for (std::size_t k = 0; k < keys; ++k) {
    float* q = AccessorFloats(m, s.output) + 4 * k;
    const double share = (times[k] - times[0]) / (times[keys - 1] - times[0]);
    const glm::dquat turned =
        glm::dquat(q[3], q[0], q[1], q[2]) *
        glm::angleAxis(share * degrees * std::acos(-1.0) / 180.0, glm::dvec3(1.0, 0.0, 0.0));
    q[0] = static_cast<float>(turned.x), q[1] = static_cast<float>(turned.y);
    q[2] = static_cast<float>(turned.z), q[3] = static_cast<float>(turned.w);
  }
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
