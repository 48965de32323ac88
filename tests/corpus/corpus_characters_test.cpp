// Corpus rows of the user's glTF characters and clips (crowdik::io): LoadGltfCharacter on the
// test characters of scenes/characters/, their file or role map edited, and LoadGltfClip on
// their clips, their files edited. Each bad input must be refused with one sentence naming it,
// and the character or clip left as it was; the good ones load.
#include "corpus_files.h"
#include "io/character_files.h"

#include <crowdik/character.h>

#include <tiny_gltf.h>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace crowdik::corpus {

namespace {

// ---- Characters: scenes/characters/tall.gltf and its role map, edited ----

const std::filesystem::path kCharacters = CROWDIK_CHARACTER_DIR;
using nlohmann::json;

struct CharacterRow {
  std::string name;
  std::function<std::string()> gltf;   // the file's bytes
  std::function<std::string()> roles;  // the role map's text
  Expected expected;
};

std::function<std::string()> TallFile(JsonEdit edit = {}) {
  return Edited(kCharacters / "tall.gltf", std::move(edit));
}
std::function<std::string()> TallRoles(JsonEdit edit = {}) {
  return Edited(kCharacters / "tall.roles.json", std::move(edit));
}
std::function<std::string()> Text(std::string text) {
  return [text] { return text; };
}
// The stocky character as a .glb (written by tinygltf), cut to `bytes` bytes (all of it when 0).
std::function<std::string()> StockyGlb(std::size_t bytes) {
  return [bytes] {
    tinygltf::Model model;
    tinygltf::TinyGLTF gltf;
    std::string err, warn;
    if (!gltf.LoadASCIIFromFile(&model, &err, &warn, (kCharacters / "stocky.gltf").string()))
      return err;
    std::ostringstream glb;
    gltf.WriteGltfSceneToStream(&model, glb, false, true);
    return bytes == 0 ? glb.str() : glb.str().substr(0, bytes);
  };
}
std::function<std::string()> StockyRoles() {
  return [] { return Bytes(kCharacters / "stocky.roles.json"); };
}

std::string CheckCharacter(const CharacterRow& row) {
  const std::string file = row.gltf(), roles = row.roles();
  Character character;
  character.nodes = {-7};
  const Error error =
      LoadGltfCharacter({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()},
                        kCharacters, roles, character);
  std::string report = CheckError(row.expected, error, "LoadGltfCharacter");
  if (error && character.nodes != std::vector<int>{-7})
    report += "the refused load changed the character\n";
  if (!error && ValidateRig(character.rig)) report += "the character's rig does not validate\n";
  return report;
}

// The index of the tall character's node named `name`.
json& Node(json& doc, const std::string& name) {
  for (json& n : doc["nodes"])
    if (n.value("name", "") == name) return n;
  return doc["nodes"][0];
}

std::vector<CharacterRow> CharacterRows() {
  return {
      {"character.tall", TallFile(), TallRoles(), Solved()},
      {"character.stocky_glb", StockyGlb(0), StockyRoles(), Solved()},
      {"character.glb_truncated", StockyGlb(1000), StockyRoles(),
       Refused("GLB file: its first chunk is not a JSON chunk within the file")},
      {"character.glb_header_only", StockyGlb(12), StockyRoles(),
       Refused("GLB file: shorter than its 12-byte header and a chunk")},
      {"character.not_gltf", Text("not a glTF file"), TallRoles(), Refused("glTF file: ")},
      {"character.empty_file", Text(""), TallRoles(), Refused("glTF file: ")},
      {"character.no_skin", TallFile([](json& d) {
         d.erase("skins");
         for (json& n : d["nodes"]) n.erase("skin");
       }),
       TallRoles(), Refused("glTF file has no skin: a character needs a skinned skeleton")},
      {"character.node_scaled_unevenly", TallFile([](json& d) {
         Node(d, "LeftLeg")["scale"] = {1.0, 1.2, 1.0};
       }),
       TallRoles(),
       Refused(
           "glTF joint 'LeftLeg' is scaled unevenly, sheared, mirrored or beyond float at rest")},
      {"character.node_mirrored", TallFile([](json& d) {
         Node(d, "Spine")["scale"] = {-1.0, 1.0, 1.0};
       }),
       TallRoles(),
       Refused("glTF joint 'Spine' is scaled unevenly, sheared, mirrored or beyond float at rest")},
      {"character.two_joints_one_name",
       TallFile([](json& d) { Node(d, "RightFoot")["name"] = "LeftFoot"; }), TallRoles(),
       Refused("glTF skin 0 has two joints named 'LeftFoot'")},
      {"character.node_two_parents",
       TallFile([](json& d) { Node(d, "Spine")["children"].push_back(14); }), TallRoles(),
       Refused("has two parents")},
      {"character.roles.misspelt_key", TallFile(), TallRoles([](json& r) { r["frowrad"] = "+z"; }),
       Refused("a role map has an unknown key 'frowrad' (did you mean 'forward'?)")},
      {"character.roles.not_json", TallFile(), Text("{\"root\": "),
       Refused("role map JSON: [json.exception.parse_error")},
      {"character.roles.no_root", TallFile(), TallRoles([](json& r) { r.erase("root"); }),
       Refused("a role map has no 'root'")},
      {"character.roles.root_missing", TallFile(), TallRoles([](json& r) { r["root"] = "Pelvis"; }),
       Refused("role map root 'Pelvis' is not a joint of the file's skin 0")},
      {"character.roles.chain_joint_missing", TallFile(),
       TallRoles([](json& r) { r["chains"][0]["joints"][1] = "LeftKnee"; }),
       Refused("role map: chain 'leg_l' names joint 'LeftKnee', which is not a joint")},
      {"character.roles.no_legs_limit_on_missing_joint", TallFile(), TallRoles([](json& r) {
         r["chains"][0]["limits"]["LeftKnee"] = r["chains"][0]["limits"]["LeftLeg"];
       }),
       Refused("chain 'leg_l' limits joint 'LeftKnee', which is not in the chain")},
      {"character.roles.leg_without_heel", TallFile(),
       TallRoles([](json& r) { r["chains"][1].erase("heel"); }),
       Refused("role map: chain 'leg_r' has no 'heel'")},
      {"character.roles.forward_up", TallFile(), TallRoles([](json& r) { r["forward"] = "+y"; }),
       Refused("role map forward must be +z, -z, +x or -x, not '+y'")},
      {"character.roles.skin_past_end", TallFile(), TallRoles([](json& r) { r["skin"] = 1; }),
       Refused("role map skin 1 is not one of the file's 1 skins")},
      {"character.roles.leave_out_missing", TallFile(),
       TallRoles([](json& r) { r["leave_out"] = {"LeftPinky"}; }),
       Refused("role map leave_out joint 'LeftPinky' is not a joint of the file's skin 0")},
      // Leaving out the head: the spine chain then names a joint the rig does not have.
      {"character.roles.leave_out_in_chain", TallFile(),
       TallRoles([](json& r) { r["leave_out"] = {"Head"}; }),
       Refused("chain 'spine' names joint 'Head', which is not a joint")},
      {"character.roles.root_left_out", TallFile(),
       TallRoles([](json& r) { r["leave_out"] = {"Hips"}; }),
       Refused("role map leave_out names the root 'Hips'")},
      // A helper node (not a joint) between the hips and the spine: walked through.
      {"character.helper_node_between_joints", TallFile([](json& d) {
         json& hips = Node(d, "Hips");
         const int spine = hips["children"][0];
         hips["children"][0] = static_cast<int>(d["nodes"].size());
         d["nodes"].push_back({{"name", "Spine_ctrl"}, {"children", {spine}}});
       }),
       TallRoles(), Solved()},
      {"character.joint_at_infinity", TallFile([](json& d) {
         Node(d, "Armature")["scale"] = {1e200, 1e200, 1e200};
         Node(d, "Hips")["scale"] = {1e200, 1e200, 1e200};
       }),
       TallRoles(),
       Refused("glTF joint 'Hips' is scaled unevenly, sheared, mirrored or beyond float at rest")},
      {"character.roles.root_below_chain", TallFile(),
       TallRoles([](json& r) { r["root"] = "Spine"; }),
       Refused("chain 'leg_l' names joint 'LeftUpLeg', which is not a joint")},
  };
}

// ---- Clips: the test characters' own, their files edited ----

struct ClipRow {
  std::string name;
  std::string character;              // tall or stocky: whose rig the clip is read for
  std::function<std::string()> gltf;  // the clip file's bytes
  std::string animation;
  Expected expected;
};

// The tall character's file as a .glb (written by tinygltf) after `edit` of its model.
using ModelEdit = std::function<void(tinygltf::Model&)>;
std::function<std::string()> TallGlb(ModelEdit edit = {}) {
  return [edit] {
    tinygltf::Model model;
    tinygltf::TinyGLTF gltf;
    std::string err, warn;
    if (!gltf.LoadASCIIFromFile(&model, &err, &warn, (kCharacters / "tall.gltf").string()))
      return err;
    if (edit) edit(model);
    std::ostringstream glb;
    gltf.WriteGltfSceneToStream(&model, glb, false, true);
    return glb.str();
  };
}

int NodeIndex(const tinygltf::Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

// The float data of an accessor of the model (the test characters' are tightly packed).
float* Floats(tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  return reinterpret_cast<float*>(m.buffers[0].data.data() + v.byteOffset + a.byteOffset);
}

// The walk's channel that turns (or moves) joint `node`, and its sampler.
tinygltf::AnimationSampler& Sampler(tinygltf::Model& m, const std::string& node,
                                    const std::string& path) {
  tinygltf::Animation& walk = m.animations[0];
  for (const tinygltf::AnimationChannel& ch : walk.channels)
    if (ch.target_node == NodeIndex(m, node) && ch.target_path == path)
      return walk.samplers[static_cast<std::size_t>(ch.sampler)];
  return walk.samplers[0];
}

// Every key time of the model's animations times `factor` (each time accessor once: the test
// characters' samplers share one).
void Retime(tinygltf::Model& m, float factor) {
  std::vector<int> done;
  for (const tinygltf::Animation& a : m.animations)
    for (const tinygltf::AnimationSampler& s : a.samplers) {
      if (std::find(done.begin(), done.end(), s.input) != done.end()) continue;
      done.push_back(s.input);
      tinygltf::Accessor& times = m.accessors[static_cast<std::size_t>(s.input)];
      float* t = Floats(m, s.input);
      for (std::size_t k = 0; k < times.count; ++k) t[k] *= factor;
      times.maxValues = {t[times.count - 1]};
    }
}

std::string CheckClip(const ClipRow& row) {
  Character character;
  if (Error error = ReadGltfCharacter(kCharacters / (row.character + ".gltf"),
                                      kCharacters / (row.character + ".roles.json"), character))
    return "the character does not load: " + error.message + "\n";
  const std::string file = row.gltf();
  Clip clip;
  clip.name = "untouched";
  const Error error =
      LoadGltfClip({reinterpret_cast<const std::uint8_t*>(file.data()), file.size()}, kCharacters,
                   character, row.animation, clip);
  std::string report = CheckError(row.expected, error, "LoadGltfClip");
  if (error && clip.name != "untouched") report += "the refused load changed the clip\n";
  if (!error && ValidateClip(character.rig, clip)) report += "the clip does not validate\n";
  return report;
}

std::vector<ClipRow> ClipRows() {
  const auto file = [](const std::string& name) {
    return [name] { return Bytes(kCharacters / (name + ".gltf")); };
  };
  const std::string another = "is for another skeleton";
  return {
      {"clip.tall_walk", "tall", file("tall"), "walk", Solved()},
      {"clip.stocky_run", "stocky", file("stocky"), "run", Solved()},
      {"clip.tall_run_glb", "tall", TallGlb(), "run", Solved()},
      // A clip for another skeleton: the stocky one's run on the tall one (other joint names),
      // and the tall one's walk with a shin 20 % longer (the same names).
      {"clip.another_skeleton_names", "tall", file("stocky"), "run",
       Refused("clip 'run' " + another + ": its file has no joint 'Hips' of the character")},
      {"clip.another_skeleton_bones", "tall", TallGlb([](tinygltf::Model& m) {
         std::vector<double>& t =
             m.nodes[static_cast<std::size_t>(NodeIndex(m, "LeftFoot"))].translation;
         for (double& v : t) v *= 1.2;
         test_characters::Rebind(m);  // the longer bone is the file's bind pose too
       }),
       "walk", Refused("clip 'walk' " + another + ": its bone from 'LeftLeg' to 'LeftFoot' is")},
      {"clip.no_such_animation", "tall", file("tall"), "jog",
       Refused("glTF file has no animation 'jog' (it has 'walk', 'run')")},
      {"clip.unnamed_of_two", "tall", file("tall"), "",
       Refused("glTF file has 2 animations: name one of 'walk', 'run'")},
      {"clip.no_animation", "tall", TallGlb([](tinygltf::Model& m) { m.animations.clear(); }),
       "walk", Refused("glTF file has no animation")},
      {"clip.not_gltf", "tall", Text("not a glTF file"), "walk", Refused("glTF file: ")},
      {"clip.times_not_increasing", "tall", TallGlb([](tinygltf::Model& m) {
         Floats(m, Sampler(m, "LeftLeg", "rotation").input)[3] = 0.0f;
       }),
       "walk", Refused("clip 'walk' channel 0 times must be finite and increasing")},
      {"clip.interpolation_unknown", "tall", TallGlb([](tinygltf::Model& m) {
         Sampler(m, "LeftLeg", "rotation").interpolation = "SMOOTH";
       }),
       "walk", Refused("interpolation must be LINEAR, STEP or CUBICSPLINE, not 'SMOOTH'")},
      {"clip.cubic_spline_of_linear_keys", "tall", TallGlb([](tinygltf::Model& m) {
         Sampler(m, "LeftLeg", "rotation").interpolation = "CUBICSPLINE";
       }),
       "walk", Refused("has 76 times and values for 25 keys")},
      {"clip.rotation_values_vec3", "tall", TallGlb([](tinygltf::Model& m) {
         Sampler(m, "LeftLeg", "rotation").output = Sampler(m, "Hips", "translation").output;
       }),
       "walk", Refused("values must be an accessor of float VEC4")},
      {"clip.zero_rotation", "tall", TallGlb([](tinygltf::Model& m) {
         float* q = Floats(m, Sampler(m, "Spine", "rotation").output);
         for (int i = 0; i < 4; ++i) q[4 * 10 + i] = 0.0f;
       }),
       "walk", Refused("turns node 'Spine' by a rotation of zero length (key 10)")},
      {"clip.animated_node_with_matrix", "tall", TallGlb([](tinygltf::Model& m) {
         tinygltf::Node& spine = m.nodes[static_cast<std::size_t>(NodeIndex(m, "Spine"))];
         spine.matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 11, 0, 1};  // its rest place
         spine.translation.clear();
         spine.rotation.clear();
       }),
       "walk", Refused("animates node 'Spine', which has a matrix")},
      {"clip.does_not_loop", "tall", TallGlb([](tinygltf::Model& m) {
         float* q = Floats(m, Sampler(m, "LeftLeg", "rotation").output);
         q[4 * 75 + 0] = 0.5f, q[4 * 75 + 1] = 0.0f, q[4 * 75 + 2] = 0.0f, q[4 * 75 + 3] = 0.866f;
       }),
       "walk", Refused("clip 'walk' does not loop: joint 'LeftLeg' ends")},
      // The Armature turns the file's z up and scales centimetres: +10 is 10 cm higher.
      {"clip.root_ends_higher", "tall", TallGlb([](tinygltf::Model& m) {
         Floats(m, Sampler(m, "Hips", "translation").output)[3 * 75 + 2] += 10.0f;
       }),
       "walk", Refused("clip 'walk' does not loop: its root ends 0.1")},
      // The root glides sideways at 6 m/s: no foot is ever still.
      {"clip.feet_never_planted", "tall", TallGlb([](tinygltf::Model& m) {
         float* t = Floats(m, Sampler(m, "Hips", "translation").output);
         for (int k = 0; k < 76; ++k) t[3 * k] += 10.0f * static_cast<float>(k);
       }),
       "walk", Refused("clip 'walk': the foot of leg_l is never planted")},
      {"clip.an_hour_and_more", "tall", TallGlb([](tinygltf::Model& m) {
         Floats(m, Sampler(m, "LeftLeg", "rotation").input)[75] = 4000.0f;
         m.accessors[static_cast<std::size_t>(Sampler(m, "LeftLeg", "rotation").input)]
             .maxValues = {4000.0};
       }),
       "walk", Refused("a clip must last from 0.1 s to an hour")},
      {"clip.shorter_than_a_tenth", "tall", TallGlb([](tinygltf::Model& m) { Retime(m, 0.05f); }),
       "walk", Refused("clip 'walk' lasts 0.062500 s: a clip must last from 0.1 s to an hour")},
      // 3,000 s at 60 samples a second, the skeleton under 400 nodes (each posing it): 180,001
      // samples of 423 posing nodes and 23 channels, 80 million node-samples.
      {"clip.too_long_to_sample", "tall", TallGlb([](tinygltf::Model& m) {
         Retime(m, 2400.0f);
         int above = NodeIndex(m, "Armature");
         for (int k = 0; k < 400; ++k) {
           tinygltf::Node holder;
           holder.children = {above};
           m.nodes.push_back(holder);
           above = static_cast<int>(m.nodes.size() - 1);
         }
         m.scenes[0].nodes[0] = above;
       }),
       "walk",
       Refused("clip 'walk' is too long to sample: 180001 samples of 22 joints, 423 nodes posing "
               "them and 23 channels")},
      {"clip.joint_scaled_unevenly", "tall", TallGlb([](tinygltf::Model& m) {
         tinygltf::Animation& walk = m.animations[0];
         tinygltf::AnimationSampler scale = walk.samplers[0];
         scale.output = Sampler(m, "Hips", "translation").output;  // VEC3 keys, far from even
         walk.samplers.push_back(scale);
         tinygltf::AnimationChannel ch;
         ch.sampler = static_cast<int>(walk.samplers.size() - 1);
         ch.target_node = NodeIndex(m, "LeftLeg");
         ch.target_path = "scale";
         walk.channels.push_back(ch);
       }),
       "walk",
       Refused("glTF joint 'LeftLeg' is scaled unevenly, sheared, mirrored or beyond "
               "float in clip 'walk' at 0.000000 s")},
      {"clip.node_animated_twice", "tall", TallGlb([](tinygltf::Model& m) {
         m.animations[0].channels.push_back(m.animations[0].channels[3]);
       }),
       "walk", Refused("a second time")},
      {"clip.target_node_past_end", "tall",
       TallGlb([](tinygltf::Model& m) { m.animations[0].channels[1].target_node = 999; }), "walk",
       Refused("clip 'walk' channel 1 targets node 999, which does not exist")},
      {"clip.two_joints_one_name", "tall", TallGlb([](tinygltf::Model& m) {
         m.nodes[static_cast<std::size_t>(NodeIndex(m, "RightFoot"))].name = "LeftFoot";
       }),
       "walk", Refused("clip 'walk': its file has two joints named 'LeftFoot'")},
      // The clip's file with its arms down at rest (an A-pose): each arm's rotations from that
      // rest pose would play 45 degrees off on the character's T-pose.
      {"clip.another_rest_pose", "tall", TallGlb([](tinygltf::Model& m) {
         std::vector<double>& r =
             m.nodes[static_cast<std::size_t>(NodeIndex(m, "LeftArm"))].rotation;
         const glm::dquat down = glm::angleAxis(0.25 * 3.14159265358979, glm::dvec3(0, 0, 1));
         const glm::dquat q = glm::dquat(r[3], r[0], r[1], r[2]) * down;
         r = {q.x, q.y, q.z, q.w};
         test_characters::Rebind(m);  // the turned arm is the file's bind pose too
       }),
       "walk",
       Refused("clip 'walk' is for another rest pose: its bone from 'LeftArm' to "
               "'LeftForeArm' points")},
      {"clip.a_mesh_named_as_a_joint", "tall", TallGlb([](tinygltf::Model& m) {
         m.nodes[static_cast<std::size_t>(NodeIndex(m, "tall_body"))].name = "Head";
       }),
       "walk", Solved()},
      {"clip.value_beyond_1e6", "tall", TallGlb([](tinygltf::Model& m) {
         Floats(m, Sampler(m, "Hips", "translation").output)[3 * 40] = 2e6f;
       }),
       "walk", Refused("has a value not finite or beyond 1e6")},
      {"clip.unknown_path", "tall",
       TallGlb([](tinygltf::Model& m) { m.animations[0].channels[5].target_path = "pointer"; }),
       "walk", Refused("clip 'walk' channel 5 animates 'pointer', not a node's transform")},
      {"clip.channel_without_keys", "tall", TallGlb([](tinygltf::Model& m) {
         const int times = Sampler(m, "Spine", "rotation").input;
         tinygltf::Accessor none = m.accessors[static_cast<std::size_t>(times)];
         none.count = 0;
         m.accessors.push_back(none);
         Sampler(m, "Spine", "rotation").input = static_cast<int>(m.accessors.size() - 1);
       }),
       "walk", Refused("clip 'walk' channel 2 has no keys")},
      {"clip.sampler_past_end", "tall",
       TallGlb([](tinygltf::Model& m) { m.animations[0].channels[2].sampler = 999; }), "walk",
       Refused("clip 'walk' channel 2 names sampler 999, which does not exist")},
  };
}

[[maybe_unused]] const bool kCharacterRows =
    Register(CharacterRows(), "characters", &CheckCharacter);
[[maybe_unused]] const bool kClipRows = Register(ClipRows(), "clips", &CheckClip);

}  // namespace

}  // namespace crowdik::corpus
