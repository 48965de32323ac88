// Tests of glTF clips (crowdik/character.h, LoadGltfClip) on the test characters' own clips
// (scenes/characters, "walk" and "run", written by crowdik_make_characters): sampled at 60 a
// second, in crowdik's frame whatever the file's, looping, their feet's plants found. A clip is
// the same motion from a file with other joint frames. The refusals are corpus rows
// (tests/corpus/corpus_scenes_test.cpp, "clip.").
#include "clip_test_support.h"

#include <tiny_gltf.h>
#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <sstream>

using namespace crowdik;
using namespace crowdik::test;

TEST_CASE("The test characters' clips load at 60 samples a second, walking forward at their speed",
          "[clip]") {
  const std::string name = GENERATE("tall", "stocky");
  const std::string motion = GENERATE("walk", "run");
  INFO(name << " " << motion);
  const Character c = ReadCharacter(name);
  const Clip clip = ReadClip(c, name, motion);
  // make_characters: the walk 1.25 s at 1.1 m/s, the run 0.65 s at 3 m/s, both for 0.9 m legs.
  const float k = LegLength(c.rig) / 0.9f;
  CHECK(clip.name == motion);
  CHECK(clip.samples == (motion == "walk" ? 76u : 40u));
  CHECK(clip.rate == Approx(60.0f).epsilon(1e-5));
  CHECK(clip.Speed() == Approx((motion == "walk" ? 1.1f : 3.0f) * k).epsilon(0.01));
  // Forward is +z in crowdik's frame (the stocky file faces +x).
  CHECK(clip.Travel().y > 0.0f);
  CHECK(std::abs(clip.Travel().x) < 1e-3f * clip.Travel().y);
  // Solved on flat ground at y = 0: the soles touch it.
  CHECK(std::abs(clip.floor_y) < 1e-3f);
  // It loops: the last sample is the first, one loop on.
  const std::size_t joints = c.rig.joints.size();
  for (std::size_t j = 0; j < joints; ++j)
    CHECK(std::abs(glm::dot(clip.locals[j], clip.locals[(clip.samples - 1) * joints + j])) >
          0.9999f);
}

TEST_CASE("A clip's plants: the walk has double support, the run a flight, each foot still",
          "[clip]") {
  const std::string name = GENERATE("tall", "stocky");
  const std::string motion = GENERATE("walk", "run");
  INFO(name << " " << motion);
  const Character c = ReadCharacter(name);
  const Clip clip = ReadClip(c, name, motion);
  const std::size_t legs = 2, loop = clip.samples - 1;
  std::size_t planted[2] = {0, 0}, both = 0, none = 0;
  for (std::size_t k = 0; k < loop; ++k) {
    const bool l = clip.planted[k * legs] != 0, r = clip.planted[k * legs + 1] != 0;
    planted[0] += l, planted[1] += r, both += l && r, none += !l && !r;
  }
  for (const std::size_t p : planted) {
    const double fraction = static_cast<double>(p) / static_cast<double>(loop);
    // The walk plants a foot for half its cycle, the run for 0.3 of it.
    if (motion == "walk") CHECK((fraction > 0.4 && fraction < 0.65));
    if (motion == "run") CHECK((fraction > 0.2 && fraction < 0.4));
  }
  if (motion == "walk") CHECK(both > 0);
  if (motion == "walk") CHECK(none == 0);
  if (motion == "run") CHECK(both == 0);
  if (motion == "run") CHECK(none > 0);
  // A planted ankle stays where its plant pins it (the clip's feet do not slide).
  for (std::uint32_t k = 0; k < clip.samples; ++k) {
    const std::vector<JointPose> pose = ClipPose(c.rig, clip, k);
    for (std::size_t l = 0; l < legs; ++l) {
      if (!clip.planted[k * legs + l]) continue;
      const RigChain& chain = c.rig.chains[l];
      const glm::vec3 ankle = pose[chain.joint[chain.effector]].position_ws;
      CHECK(glm::length(glm::vec2(ankle.x, ankle.z) - clip.plant_xz[k * legs + l]) < 2e-3f);
    }
  }
}

namespace {

// The tall character's walk from its file edited by `edit`, as a .glb.
Clip EditedWalk(const Character& c, const std::function<void(tinygltf::Model&)>& edit) {
  tinygltf::Model m = TallModel();
  edit(m);
  std::ostringstream glb;
  tinygltf::TinyGLTF gltf;
  gltf.WriteGltfSceneToStream(&m, glb, false, true);
  const std::string bytes = glb.str();
  Clip clip;
  const Error error =
      LoadGltfClip({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                   kCharacterDir, c, "walk", clip);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return clip;
}

float WorstRotation(const Clip& a, const Clip& b) {
  float worst = 0.0f;
  for (std::size_t i = 0; i < a.locals.size(); ++i)
    worst = std::max(worst, 1.0f - std::abs(glm::dot(a.locals[i], b.locals[i])));
  return worst;
}

}  // namespace

TEST_CASE("A clip is the same motion from a file whose joints have other frames", "[clip]") {
  // The tall file re-exported with every joint's frame turned by a quarter about its own x
  // (its children, the animation's rotations and the inverse bind matrices turned to match):
  // the rig's rotations from rest come out the same.
  const Character c = ReadCharacter("tall");
  const Clip reference = ReadClip(c, "tall", "walk");
  const glm::dquat turn = glm::angleAxis(std::acos(-1.0) / 2.0, glm::dvec3(1.0, 0.0, 0.0));
  const Clip turned = EditedWalk(c, [&](tinygltf::Model& m) {
    std::vector<char> is_joint(m.nodes.size(), 0);
    for (const int j : m.skins[0].joints) is_joint[static_cast<std::size_t>(j)] = 1;
    const auto rotation = [](const std::vector<double>& r) {
      return r.size() == 4 ? glm::dquat(r[3], r[0], r[1], r[2]) : glm::dquat(1.0, 0.0, 0.0, 0.0);
    };
    const auto set = [](std::vector<double>& r, const glm::dquat& q) { r = {q.x, q.y, q.z, q.w}; };
    for (std::size_t n = 0; n < m.nodes.size(); ++n) {
      if (!is_joint[n]) continue;
      // The node's frame: r -> r * turn; each child's translation and rotation undo it.
      set(m.nodes[n].rotation, rotation(m.nodes[n].rotation) * turn);
      for (const int child : m.nodes[n].children) {
        tinygltf::Node& ch = m.nodes[static_cast<std::size_t>(child)];
        set(ch.rotation, glm::conjugate(turn) * rotation(ch.rotation));
        const glm::dvec3 t = glm::conjugate(turn) *
                             glm::dvec3(ch.translation[0], ch.translation[1], ch.translation[2]);
        ch.translation = {t.x, t.y, t.z};
      }
    }
    // Each joint's inverse bind matrix: the inverse of its turned frame, turn^-1 * IBM.
    {
      const tinygltf::Accessor& ibm =
          m.accessors[static_cast<std::size_t>(m.skins[0].inverseBindMatrices)];
      const glm::mat4 undo(glm::mat4_cast(glm::quat(glm::conjugate(turn))));
      float* matrices = AccessorFloats(m, m.skins[0].inverseBindMatrices);
      for (std::size_t j = 0; j < ibm.count; ++j) {
        glm::mat4 b;
        std::memcpy(&b[0][0], matrices + 16 * j, sizeof b);
        b = undo * b;
        std::memcpy(matrices + 16 * j, &b[0][0], sizeof b);
      }
    }
    // The animation's keys of the joints, the same way (each rotation key of node n: turn its
    // frame, undo the parent's; each translation key, the parent's), each accessor once.
    std::vector<int> parent(m.nodes.size(), -1), done;
    for (std::size_t n = 0; n < m.nodes.size(); ++n)
      for (const int child : m.nodes[n].children)
        parent[static_cast<std::size_t>(child)] = static_cast<int>(n);
    for (tinygltf::Animation& a : m.animations)
      for (const tinygltf::AnimationChannel& ch : a.channels) {
        const tinygltf::AnimationSampler& s = a.samplers[static_cast<std::size_t>(ch.sampler)];
        REQUIRE(is_joint[static_cast<std::size_t>(ch.target_node)]);
        REQUIRE((ch.target_path == "rotation" || ch.target_path == "translation"));
        if (std::find(done.begin(), done.end(), s.output) != done.end()) continue;
        done.push_back(s.output);
        const tinygltf::Accessor& acc = m.accessors[static_cast<std::size_t>(s.output)];
        const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(acc.bufferView)];
        auto* data =
            reinterpret_cast<float*>(m.buffers[0].data.data() + v.byteOffset + acc.byteOffset);
        const int p = parent[static_cast<std::size_t>(ch.target_node)];
        const bool parent_turned = p >= 0 && is_joint[static_cast<std::size_t>(p)];
        for (std::size_t key = 0; key < acc.count; ++key) {
          float* e = data + key * (ch.target_path == "rotation" ? 4 : 3);
          if (ch.target_path == "rotation") {
            glm::dquat q(e[3], e[0], e[1], e[2]);
            q = (parent_turned ? glm::conjugate(turn) : glm::dquat(1.0, 0.0, 0.0, 0.0)) * q * turn;
            e[0] = static_cast<float>(q.x), e[1] = static_cast<float>(q.y);
            e[2] = static_cast<float>(q.z), e[3] = static_cast<float>(q.w);
          } else if (parent_turned) {
            const glm::dvec3 t = glm::conjugate(turn) * glm::dvec3(e[0], e[1], e[2]);
            e[0] = static_cast<float>(t.x), e[1] = static_cast<float>(t.y),
            e[2] = static_cast<float>(t.z);
          }
        }
      }
  });
  REQUIRE(turned.samples == reference.samples);
  const float worst_rotation = WorstRotation(turned, reference);
  float worst_root = 0.0f;
  for (std::size_t k = 0; k < reference.samples; ++k)
    worst_root =
        std::max(worst_root, glm::length(turned.root_positions[k] - reference.root_positions[k]));
  CHECK(worst_rotation < 1e-6f);
  CHECK(worst_root < 1e-5f);
  CHECK(turned.planted == reference.planted);
}

TEST_CASE(
    "Clips sample STEP and CUBICSPLINE keys, tracks of their own spans, and root motion "
    "from a node above the root",
    "[clip]") {
  const Character c = ReadCharacter("tall");
  const Clip reference = ReadClip(c, "tall", "walk");
  // The walk's keys are at its samples' times: STEP keys and cubic ones with zero tangents
  // give the same values there.
  const Clip step = EditedWalk(c, [](tinygltf::Model& m) {
    for (tinygltf::AnimationSampler& s : m.animations[0].samplers) s.interpolation = "STEP";
  });
  CHECK(WorstRotation(step, reference) < 1e-6f);
  const Clip cubic = EditedWalk(c, [](tinygltf::Model& m) {
    // Each sampler's output as (in-tangent 0, value, out-tangent 0) per key, in a buffer of its
    // own.
    for (tinygltf::AnimationSampler& s : m.animations[0].samplers) {
      const tinygltf::Accessor& values = m.accessors[static_cast<std::size_t>(s.output)];
      const int components = values.type == TINYGLTF_TYPE_VEC4 ? 4 : 3;
      const tinygltf::BufferView& view = m.bufferViews[static_cast<std::size_t>(values.bufferView)];
      const auto* v = reinterpret_cast<const float*>(m.buffers[0].data.data() + view.byteOffset +
                                                     values.byteOffset);
      std::vector<float> keys;
      for (std::size_t k = 0; k < values.count; ++k) {
        keys.insert(keys.end(), static_cast<std::size_t>(components), 0.0f);
        keys.insert(keys.end(), v + k * components, v + (k + 1) * components);
        keys.insert(keys.end(), static_cast<std::size_t>(components), 0.0f);
      }
      tinygltf::Buffer buffer;
      buffer.data.resize(keys.size() * sizeof(float));
      std::memcpy(buffer.data.data(), keys.data(), buffer.data.size());
      m.buffers.push_back(buffer);
      tinygltf::BufferView cubic_view;
      cubic_view.buffer = static_cast<int>(m.buffers.size() - 1);
      cubic_view.byteLength = buffer.data.size();
      m.bufferViews.push_back(cubic_view);
      tinygltf::Accessor cubic_values = values;
      cubic_values.bufferView = static_cast<int>(m.bufferViews.size() - 1);
      cubic_values.byteOffset = 0;
      cubic_values.count = 3 * values.count;
      m.accessors.push_back(cubic_values);
      s.output = static_cast<int>(m.accessors.size() - 1);
      s.interpolation = "CUBICSPLINE";
    }
  });
  CHECK(WorstRotation(cubic, reference) < 1e-6f);
  // A track of two keys, the second at float(1/3) s (not a sample's time in double), beside
  // the 1.25 s ones: the Spine's scale, kept at 1. And the armature above the root moving 10 cm
  // along x over the clip (slow enough for the plants to stay), which the root's path takes on.
  const Clip extra = EditedWalk(c, [](tinygltf::Model& m) {
    tinygltf::Animation& walk = m.animations[0];
    const float third[2] = {0.0f, 1.0f / 3.0f}, whole[2] = {0.0f, 1.25f};
    const float moves[6] = {0.0f, 0.0f, 0.0f, 0.1f, 0.0f, 0.0f};
    const float scales[6] = {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
    tinygltf::Buffer buffer;
    for (const auto& [data, bytes] :
         {std::pair{third, sizeof third}, std::pair{whole, sizeof whole},
          std::pair{moves, sizeof moves}, std::pair{scales, sizeof scales}})
      buffer.data.insert(buffer.data.end(), reinterpret_cast<const unsigned char*>(data),
                         reinterpret_cast<const unsigned char*>(data) + bytes);
    m.buffers.push_back(buffer);
    std::size_t offset = 0;
    const auto add = [&](std::size_t bytes, int type, std::size_t count, double last) {
      tinygltf::BufferView view;
      view.buffer = static_cast<int>(m.buffers.size() - 1);
      view.byteOffset = offset;
      view.byteLength = bytes;
      offset += bytes;
      m.bufferViews.push_back(view);
      tinygltf::Accessor a;
      a.bufferView = static_cast<int>(m.bufferViews.size() - 1);
      a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
      a.type = type;
      a.count = count;
      if (type == TINYGLTF_TYPE_SCALAR) a.minValues = {0.0}, a.maxValues = {last};
      m.accessors.push_back(a);
      return static_cast<int>(m.accessors.size() - 1);
    };
    const int third_times = add(sizeof third, TINYGLTF_TYPE_SCALAR, 2, 1.0 / 3.0);
    const int whole_times = add(sizeof whole, TINYGLTF_TYPE_SCALAR, 2, 1.25);
    const int move_keys = add(sizeof moves, TINYGLTF_TYPE_VEC3, 2, 0.0);
    const int scale_keys = add(sizeof scales, TINYGLTF_TYPE_VEC3, 2, 0.0);
    const auto channel = [&](int times, int keys, const char* node, const char* path) {
      tinygltf::AnimationSampler sampler;
      sampler.input = times;
      sampler.output = keys;
      walk.samplers.push_back(sampler);
      tinygltf::AnimationChannel ch;
      ch.sampler = static_cast<int>(walk.samplers.size() - 1);
      ch.target_node = NodeIndex(m, node);
      ch.target_path = path;
      walk.channels.push_back(ch);
    };
    channel(third_times, scale_keys, "Spine", "scale");
    channel(whole_times, move_keys, "Armature", "translation");
  });
  REQUIRE(extra.samples == reference.samples);
  for (std::uint32_t k = 0; k < reference.samples; ++k) {
    const float along = static_cast<float>(k) / static_cast<float>(reference.samples - 1);
    const glm::vec3 moved = extra.root_positions[k] - reference.root_positions[k];
    CHECK(moved.x == Approx(0.1f * along).margin(1e-5));
    CHECK(moved.y == Approx(0.0f).margin(1e-4));
  }
}

TEST_CASE(
    "A clip recorded in place gets its root motion from its plants, at the recorded clip's "
    "speed",
    "[clip]") {
  const std::string name = GENERATE("tall", "stocky");
  const std::string motion = GENERATE("walk", "run");
  INFO(name << " " << motion);
  const Character c = ReadCharacter(name);
  const Clip recorded = ReadClip(c, name, motion);
  CHECK(recorded.root_motion == RootMotion::kOwn);
  tinygltf::Model m = CharacterModel(name);
  MakeInPlace(m, motion, c.rig.joint_names[0]);
  const Clip clip = LoadClip(Glb(m), c, motion);
  CHECK(clip.root_motion == RootMotion::kFromPlants);
  // The feet carry the root as far as the recorded root went: within 1 %, forward (+z).
  INFO("speed " << clip.Speed() << " m/s, recorded " << recorded.Speed() << " m/s");
  CHECK(clip.Speed() == Approx(recorded.Speed()).epsilon(0.01));
  CHECK(clip.Travel().y > 0.0f);
  CHECK(std::abs(clip.Travel().x) < 0.01f * clip.Travel().y);
  // Its root's height and every rotation are the recorded clip's: only x and z were made.
  float worst_height = 0.0f;
  for (std::uint32_t k = 0; k < clip.samples; ++k)
    worst_height =
        std::max(worst_height, std::abs(clip.root_positions[k].y - recorded.root_positions[k].y));
  CHECK(worst_height < 1e-4f);
  CHECK(WorstRotation(clip, recorded) < 1e-6f);
  // The plants are found as on the recorded clip (within a few samples a loop), and a planted
  // ankle stays where its plant pins it.
  const std::size_t legs = 2;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < clip.planted.size(); ++i)
    differing += clip.planted[i] != recorded.planted[i];
  CHECK(differing <= 8);
  float worst_slide = 0.0f;
  for (std::uint32_t k = 0; k < clip.samples; ++k) {
    const std::vector<JointPose> pose = ClipPose(c.rig, clip, k);
    for (std::size_t l = 0; l < legs; ++l) {
      if (!clip.planted[k * legs + l]) continue;
      const RigChain& chain = c.rig.chains[l];
      const glm::vec3 ankle = pose[chain.joint[chain.effector]].position_ws;
      worst_slide = std::max(
          worst_slide, glm::length(glm::vec2(ankle.x, ankle.z) - clip.plant_xz[k * legs + l]));
    }
  }
  INFO("a planted ankle is at most " << worst_slide << " m from its pin");
  CHECK(worst_slide < 2e-3f);
}

TEST_CASE("A clip standing still in place stays in place", "[clip]") {
  // A pose of the walk's double support held for the whole loop: in place, and its feet make no
  // travel.
  const Character c = ReadCharacter("tall");
  Clip still = ReadClip(c, "tall", "walk");
  std::uint32_t both = 0;
  while (both < still.samples && !(still.planted[2 * both] && still.planted[2 * both + 1])) ++both;
  REQUIRE(both < still.samples);
  const std::size_t joints = c.rig.joints.size();
  for (std::uint32_t k = 0; k < still.samples; ++k) {
    std::copy_n(still.locals.begin() + both * joints, joints, still.locals.begin() + k * joints);
    still.root_positions[k] = still.root_positions[both];
  }
  const std::vector<glm::vec3> before = still.root_positions;
  REQUIRE_FALSE(FindPlants(c.rig, still));
  CHECK(still.root_motion == RootMotion::kOwn);
  CHECK(still.root_positions == before);
  CHECK(still.Speed() == 0.0f);
}

TEST_CASE(
    "The upper body's miss at a clip's wrap is spread over the clip and reported; a leg's "
    "over 15 degrees is refused",
    "[clip]") {
  const Character c = ReadCharacter("tall");
  const Clip recorded = ReadClip(c, "tall", "run");
  CHECK(recorded.loop_gap_degrees < 1.0f);
  const std::size_t joints = c.rig.joints.size();
  const std::uint32_t arm = static_cast<std::uint32_t>(
      std::find(c.rig.joint_names.begin(), c.rig.joint_names.end(), "LeftArm") -
      c.rig.joint_names.begin());
  REQUIRE(arm < joints);
  for (const double degrees : {20.0, 90.0}) {
    INFO(degrees << " degrees");
    tinygltf::Model m = CharacterModel("tall");
    MissLoop(m, "run", "LeftArm", degrees);
    const Clip clip = LoadClip(Glb(m), c, "run");
    CHECK(clip.loop_gap_joint == "LeftArm");
    CHECK(clip.loop_gap_degrees == Approx(degrees).margin(0.5));
    // The last sample meets the first, and no interval turns the arm by much more than the
    // recorded clip's does: the drift and its spreading each add the miss's share of one.
    const std::uint32_t last = clip.samples - 1;
    CHECK(std::abs(glm::dot(clip.locals[arm], clip.locals[last * joints + arm])) > 0.99999f);
    float worst_step = 0.0f, recorded_step = 0.0f;
    for (std::uint32_t k = 1; k < clip.samples; ++k) {
      const auto turn = [&](const Clip& x) {
        const float d = std::min(
            std::abs(glm::dot(x.locals[(k - 1) * joints + arm], x.locals[k * joints + arm])), 1.0f);
        return 2.0f * std::acos(d) * 180.0f / std::numbers::pi_v<float>;
      };
      worst_step = std::max(worst_step, turn(clip));
      recorded_step = std::max(recorded_step, turn(recorded));
    }
    INFO("the arm turns at most " << worst_step << " degrees an interval, recorded "
                                  << recorded_step);
    CHECK(worst_step <
          recorded_step + 2.0f * static_cast<float>(degrees) / static_cast<float>(last) + 0.1f);
    // The legs are the recorded clip's: the plants the same.
    CHECK(clip.planted == recorded.planted);
  }
  // A knee missing by as much is refused: the feet depend on it.
  tinygltf::Model m = CharacterModel("tall");
  MissLoop(m, "run", "LeftLeg", 20.0);
  Clip refused;
  const Error error = LoadClip(Glb(m), c, "run", refused);
  INFO(error.message);
  CHECK(error.message.find("clip 'run' does not loop: joint 'LeftLeg' ends 19.9") !=
        std::string::npos);
  CHECK(error.message.find("at most 15 for a joint that moves a foot or the pelvis") !=
        std::string::npos);
}

TEST_CASE("An animation is picked by name, then by index; a refusal lists both", "[clip]") {
  const Character c = ReadCharacter("tall");
  tinygltf::Model m = CharacterModel("tall");
  const std::string file = Glb(m);
  CHECK(LoadClip(file, c, "walk").name == "walk");
  CHECK(LoadClip(file, c, "1").name == "run");
  CHECK(LoadClip(file, c, "0").samples == ReadClip(c, "tall", "walk").samples);
  const auto refusal = [&](const std::string& glb, const std::string& animation) {
    Clip clip;
    clip.name = "untouched";
    const Error error = LoadClip(glb, c, animation, clip);
    CHECK(error.code == ErrorCode::kInvalidInput);
    CHECK(clip.name == "untouched");
    return error.message;
  };
  for (const char* bad : {"2", "-1", "+1", " 1", "1.0", "01x", "99999999999999999999"})
    CHECK(refusal(file, bad) == "glTF file has no animation '" + std::string(bad) +
                                    "' (it has 'walk', 'run'): name one, or give its index 0 to "
                                    "1");
  CHECK(refusal(file, "") ==
        "glTF file has 2 animations: name one of 'walk', 'run' or give its index 0 to 1");
  // A name wins over an index: the walk named "1" is picked by "1".
  tinygltf::Model named = m;
  named.animations[0].name = "1";
  CHECK(LoadClip(Glb(named), c, "1").samples == LoadClip(file, c, "walk").samples);
  // Unnamed animations are picked by index, and named so in messages.
  tinygltf::Model unnamed = m;
  for (tinygltf::Animation& a : unnamed.animations) a.name.clear();
  const std::string anonymous = Glb(unnamed);
  CHECK(LoadClip(anonymous, c, "1").name == "animation 1");
  CHECK(LoadClip(anonymous, c, "0").samples == LoadClip(file, c, "walk").samples);
  CHECK(refusal(anonymous, "walk") ==
        "glTF file has no animation 'walk' (it has index 0 (unnamed), index 1 (unnamed)): name "
        "one, or give its index 0 to 1");
  unnamed.animations.pop_back();
  CHECK(LoadClip(Glb(unnamed), c, "").name == "animation 0");
}

TEST_CASE(
    "A clip is read from its file's bind pose, whatever its nodes rest in, and at the "
    "character's size",
    "[clip]") {
  const Character c = ReadCharacter("tall");
  const Clip reference = ReadClip(c, "tall", "walk");
  // The file's nodes resting in a crouch (knees and spine bent 30 degrees), its inverse bind
  // matrices the T-pose still: the clip's rotations are from the T-pose, the same motion.
  if (c.bind_pose) {
    tinygltf::Model m = CharacterModel("tall");
    for (const char* joint : {"LeftLeg", "RightLeg", "Spine"}) {
      std::vector<double>& r = m.nodes[static_cast<std::size_t>(NodeIndex(m, joint))].rotation;
      const glm::dquat bent = glm::dquat(r[3], r[0], r[1], r[2]) *
                              glm::angleAxis(std::acos(-1.0) / 6.0, glm::dvec3(1.0, 0.0, 0.0));
      r = {bent.x, bent.y, bent.z, bent.w};
    }
    const Clip crouched = LoadClip(Glb(m), c, "walk");
    CHECK(WorstRotation(crouched, reference) < 1e-6f);
    CHECK(crouched.planted == reference.planted);
  }
  // The character made 1.5 times its file's height: the clip's root path and speed with it.
  CharacterOptions taller;
  taller.height = 1.5f * c.height;
  Character big;
  const Error error = ReadGltfCharacter(kCharacterDir / "tall.gltf",
                                        kCharacterDir / "tall.roles.json", taller, big);
  INFO(error.message);
  REQUIRE_FALSE(error);
  REQUIRE(big.scale == Approx(1.5f).epsilon(1e-4));
  Clip scaled;
  const Error read = ReadGltfClip(kCharacterDir / "tall.gltf", big, "walk", scaled);
  INFO(read.message);
  REQUIRE_FALSE(read);
  CHECK(scaled.Speed() == Approx(reference.Speed() * big.scale).epsilon(1e-4));
  CHECK(scaled.floor_y == Approx(reference.floor_y * big.scale).margin(1e-4));
  CHECK(WorstRotation(scaled, reference) < 1e-6f);
  CHECK(scaled.planted == reference.planted);
}
