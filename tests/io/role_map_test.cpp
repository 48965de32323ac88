// Characters as they come (crowdik/character.h, crowdik/role_map.h): the rest pose is the bind
// pose whatever the nodes hold, the size comes from the file and may be set in metres, and a
// role map is inferred from the joints' names or the skeleton's shape. The files are the
// committed test characters edited in the test (character_files.h).
#include <crowdik/character.h>
#include <crowdik/role_map.h>
#include <crowdik/scene.h>

#include "character_files.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstring>

using namespace crowdik;
using namespace crowdik::test_characters;
using nlohmann::json;

namespace {

Character MustLoad(const std::string& bytes, const std::string& roles,
                   const CharacterOptions& options = {}) {
  Character c;
  const Error error = Load(bytes, roles, c, options);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return c;
}

bool SameJoints(const Character& a, const Character& b) {
  return a.rig.joint_names == b.rig.joint_names && a.rig.joints.size() == b.rig.joints.size() &&
         std::memcmp(a.rig.joints.data(), b.rig.joints.data(),
                     a.rig.joints.size() * sizeof(RigJoint)) == 0 &&
         a.rig.rest_rotations.size() == b.rig.rest_rotations.size() &&
         std::memcmp(a.rig.rest_rotations.data(), b.rig.rest_rotations.data(),
                     a.rig.rest_rotations.size() * sizeof(glm::quat)) == 0;
}

// The largest distance between the rest positions of two rigs of the same joints.
float RestGap(const Rig& a, const Rig& b) {
  float most = 0.0f;
  for (std::size_t j = 1; j < a.joints.size(); ++j)
    most = std::max(most, glm::length(a.joints[j].offset_ls - b.joints[j].offset_ls));
  return most;
}

std::vector<std::string> ChainJoints(const Rig& rig, std::size_t c) {
  std::vector<std::string> names;
  for (std::uint32_t j = 0; j < rig.chains[c].joint_count; ++j)
    names.push_back(rig.joint_names[rig.chains[c].joint[j]]);
  return names;
}

json Inspect(const std::string& bytes, GltfInspection& out) {
  const Error error = InspectGltf(
      {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, kCharacters, 0, out);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return json::parse(out.roles);
}

// The tall character bent at hips and knees in its nodes, its inverse bind matrices kept.
tinygltf::Model Crouched() {
  tinygltf::Model m = Model("tall");
  const auto bend = [&](const char* name, double degrees) {
    tinygltf::Node& n = m.nodes[static_cast<std::size_t>(NodeIndex(m, name))];
    const glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    const glm::dquat r = q * glm::angleAxis(glm::radians(degrees), glm::dvec3(1, 0, 0));
    n.rotation = {r.x, r.y, r.z, r.w};
  };
  for (const char* hip : {"LeftUpLeg", "RightUpLeg"}) bend(hip, 40.0);
  for (const char* knee : {"LeftLeg", "RightLeg"}) bend(knee, -80.0);
  tinygltf::Node& hips = m.nodes[static_cast<std::size_t>(NodeIndex(m, "Hips"))];
  hips.translation[2] -= 20.0;  // centimetres, in the armature's z-up frame
  return m;
}

}  // namespace

TEST_CASE("The committed characters' node pose is their bind pose: they load as before",
          "[role-map]") {
  for (const char* name : {"tall", "stocky"}) {
    INFO(name);
    const tinygltf::Model m = Model(name);
    const std::vector<glm::dmat4> world = Worlds(m);
    const std::vector<glm::dmat4> inverse_binds = InverseBinds(m);
    double most = 0.0;
    for (std::size_t j = 0; j < m.skins[0].joints.size(); ++j) {
      const glm::dmat4 product =
          world[static_cast<std::size_t>(m.skins[0].joints[j])] * inverse_binds[j];
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          most = std::max(most, std::abs(product[c][r] - (c == r ? 1.0 : 0.0)));
    }
    CHECK(most < 1e-5);  // world times inverse bind is the identity: the same pose (float IBMs)
    const std::string bytes = Glb(m), roles = RolesText(name);
    CharacterOptions node;
    node.node_pose = true;
    const Character bind = MustLoad(bytes, roles), nodes = MustLoad(bytes, roles, node);
    CHECK(bind.bind_pose);
    CHECK_FALSE(nodes.bind_pose);
    CHECK(SameJoints(bind, nodes));  // bit for bit: the node pose's matrices are kept
    CHECK(bind.notes.empty());
    CHECK(bind.inferred.empty());
  }
}

TEST_CASE("A node pose crouched away from the bind pose: the bind pose is read, and noted",
          "[role-map]") {
  const std::string roles = RolesText("tall");
  const Character plain = MustLoad(Glb(Model("tall")), roles);
  const std::string crouched = Glb(Crouched());
  const Character bind = MustLoad(crouched, roles);
  CHECK(RestGap(bind.rig, plain.rig) < 1e-4f);
  CHECK(bind.height == Approx(plain.height).margin(1e-4));
  REQUIRE(bind.notes.size() == 1);
  CHECK(bind.notes[0].find("node pose is not its bind pose") != std::string::npos);
  CHECK(bind.notes[0].find("the bind pose is the rest pose") != std::string::npos);
  // The rig solves the same as its T-pose twin's: the same joints within 1e-4 m, the same
  // chains and limits.
  REQUIRE(bind.rig.chains.size() == plain.rig.chains.size());
  for (std::size_t c = 0; c < plain.rig.chains.size(); ++c)
    CHECK(glm::length(bind.rig.chains[c].heel_ls - plain.rig.chains[c].heel_ls) < 1e-6f);
  // The node pose on request: the knees forward of the hips, also noted.
  CharacterOptions node;
  node.node_pose = true;
  const Character nodes = MustLoad(crouched, roles, node);
  CHECK(RestGap(nodes.rig, plain.rig) > 0.1f);
  REQUIRE(nodes.notes.size() == 1);
  CHECK(nodes.notes[0].find("as the scene asks") != std::string::npos);
}

TEST_CASE("Sizes come from the file, in metres; a height in metres scales the character",
          "[role-map]") {
  const std::string roles = RolesText("tall");
  const Character tall = MustLoad(Glb(Model("tall")), roles);
  CHECK(tall.units == Approx(0.01));  // centimetres under the armature's 0.01
  CHECK(tall.height == Approx(MeshHeight(Model("tall"))).epsilon(1e-6));  // its box body's
  CHECK(tall.leg_length == Approx(0.94).epsilon(1e-5));  // 0.47 m thigh and shin (tall.gltf)
  CHECK(tall.scale == 1.0f);
  // The same character in millimetres (an armature of 0.001 and joints ten times longer) is
  // the same rig, within 1e-4 of its height.
  tinygltf::Model mm = Model("tall");
  mm.nodes[0].scale = {0.001, 0.001, 0.001};
  for (tinygltf::Node& n : mm.nodes)
    if (n.name != "Armature" && n.translation.size() == 3)
      for (double& t : n.translation) t *= 10.0;
  Rebind(mm);
  const Character in_mm = MustLoad(Glb(mm), roles);
  CHECK(in_mm.units == Approx(0.001));
  CHECK(RestGap(in_mm.rig, tall.rig) < 1e-4f * tall.height);
  // A doll's size (an armature of 0.0001: 18.5 cm), scaled back to 1.85 m by its height.
  tinygltf::Model doll = Model("tall");
  doll.nodes[0].scale = {0.0001, 0.0001, 0.0001};
  ScalePositions(doll, 0.01);
  Rebind(doll);
  const std::string doll_bytes = Glb(doll);
  const Character small = MustLoad(doll_bytes, roles);
  CHECK(small.height == Approx(0.01 * tall.height).epsilon(1e-5));
  CharacterOptions tall_again;
  tall_again.height = tall.height;
  const Character scaled = MustLoad(doll_bytes, roles, tall_again);
  CHECK(scaled.height == Approx(tall.height).epsilon(1e-5));
  CHECK(scaled.scale == Approx(100.0).epsilon(1e-4));
  CHECK(RestGap(scaled.rig, tall.rig) < 1e-4f * tall.height);
  // Heel and toe, tolerances and grounding lengths scale with it (the role map's are the
  // file's lengths): the same as the tall one's.
  CHECK(glm::length(scaled.rig.chains[0].heel_ls - small.rig.chains[0].heel_ls * 100.0f) < 1e-5f);
  CHECK(scaled.rig.info.max_step == Approx(small.rig.info.max_step * 100.0f));
  CHECK(scaled.rig.chains[0].tolerance == Approx(small.rig.chains[0].tolerance * 100.0f));
  const std::vector<std::string> report = CharacterReport(scaled);
  REQUIRE_FALSE(report.empty());
  CHECK(report[0].find("1.76 m tall at its bind pose") != std::string::npos);
  CHECK(report[0].find("scaled by 100") != std::string::npos);
  // A height no person has is refused.
  CharacterOptions giant;
  giant.height = 50.0f;
  Character c;
  const Error error = Load(doll_bytes, roles, c, giant);
  CHECK(error.message.find("character height must be in [0.1, 10] m") != std::string::npos);
}

TEST_CASE("The role map of the test characters is inferred as the committed ones", "[role-map]") {
  for (const char* name : {"tall", "stocky"}) {
    INFO(name);
    const std::string bytes = Glb(Model(name));
    const Character given = MustLoad(bytes, RolesText(name));
    const Character inferred = MustLoad(bytes, "");
    CHECK(inferred.inferred.size() == 5);  // two legs, the spine, two arms
    REQUIRE(inferred.rig.chains.size() == given.rig.chains.size());
    CHECK(inferred.rig.joint_names[0] == given.rig.joint_names[0]);
    for (std::size_t c = 0; c < given.rig.chains.size(); ++c) {
      INFO("chain " << c);
      CHECK(inferred.rig.chains[c].role == given.rig.chains[c].role);
      CHECK(ChainJoints(inferred.rig, c) == ChainJoints(given.rig, c));
      CHECK(inferred.rig.chains[c].effector == given.rig.chains[c].effector);
      // Heel and toe from the box body's feet (which begin at the ankle and end short of the
      // toe points measured by hand), within 3 cm of the role map's.
      CHECK(glm::length(inferred.rig.chains[c].heel_ls - given.rig.chains[c].heel_ls) < 0.03f);
      CHECK(glm::length(inferred.rig.chains[c].toe_ls - given.rig.chains[c].toe_ls) < 0.03f);
    }
    CHECK(inferred.rig.info.sub_base == given.rig.info.sub_base);
    CHECK(inferred.to_crowdik == given.to_crowdik);  // the facing
    CHECK(std::memcmp(inferred.rig.joints.data(), given.rig.joints.data(),
                      given.rig.joints.size() * sizeof(RigJoint)) == 0);
    // The written role map reads back unchanged as an explicit one: the same rig.
    GltfInspection inspection;
    const json roles = Inspect(bytes, inspection);
    const Character again = MustLoad(bytes, roles.dump());
    CHECK(SameJoints(again, inferred));
    CHECK(std::memcmp(again.rig.chains.data(), inferred.rig.chains.data(),
                      inferred.rig.chains.size() * sizeof(RigChain)) == 0);
    CHECK(again.inferred.empty());
  }
}

TEST_CASE("Joints named as Mixamo, Unreal, Rigify or not at all are found", "[role-map]") {
  const std::map<std::string, std::string> unreal = {{"Hips", "pelvis"},
                                                     {"Spine", "spine_01"},
                                                     {"Spine1", "spine_02"},
                                                     {"Spine2", "spine_03"},
                                                     {"Neck", "neck_01"},
                                                     {"Head", "head"},
                                                     {"LeftUpLeg", "thigh_l"},
                                                     {"LeftLeg", "calf_l"},
                                                     {"LeftFoot", "foot_l"},
                                                     {"LeftToeBase", "ball_l"},
                                                     {"RightUpLeg", "thigh_r"},
                                                     {"RightLeg", "calf_r"},
                                                     {"RightFoot", "foot_r"},
                                                     {"RightToeBase", "ball_r"},
                                                     {"LeftShoulder", "clavicle_l"},
                                                     {"LeftArm", "upperarm_l"},
                                                     {"LeftForeArm", "lowerarm_l"},
                                                     {"LeftHand", "hand_l"},
                                                     {"RightShoulder", "clavicle_r"},
                                                     {"RightArm", "upperarm_r"},
                                                     {"RightForeArm", "lowerarm_r"},
                                                     {"RightHand", "hand_r"}};
  const std::map<std::string, std::string> rigify = {{"Hips", "DEF-spine"},
                                                     {"Spine", "DEF-spine.001"},
                                                     {"Spine1", "DEF-spine.002"},
                                                     {"Spine2", "DEF-spine.003"},
                                                     {"Neck", "DEF-spine.004"},
                                                     {"Head", "DEF-spine.006"},
                                                     {"LeftUpLeg", "DEF-thigh.L"},
                                                     {"LeftLeg", "DEF-shin.L"},
                                                     {"LeftFoot", "DEF-foot.L"},
                                                     {"LeftToeBase", "DEF-toe.L"},
                                                     {"RightUpLeg", "DEF-thigh.R"},
                                                     {"RightLeg", "DEF-shin.R"},
                                                     {"RightFoot", "DEF-foot.R"},
                                                     {"RightToeBase", "DEF-toe.R"},
                                                     {"LeftShoulder", "DEF-shoulder.L"},
                                                     {"LeftArm", "DEF-upper_arm.L"},
                                                     {"LeftForeArm", "DEF-forearm.L"},
                                                     {"LeftHand", "DEF-hand.L"},
                                                     {"RightShoulder", "DEF-shoulder.R"},
                                                     {"RightArm", "DEF-upper_arm.R"},
                                                     {"RightForeArm", "DEF-forearm.R"},
                                                     {"RightHand", "DEF-hand.R"}};
  const tinygltf::Model plain = Model("tall");
  const Character reference = MustLoad(Glb(plain), "");
  std::map<std::string, std::string> mixamo, unnamed;
  for (std::size_t i = 1; i < plain.nodes.size(); ++i) {
    mixamo[plain.nodes[i].name] = "mixamorig:" + plain.nodes[i].name;
    unnamed[plain.nodes[i].name] = "";
  }
  const auto renamed_to = [&](const std::map<std::string, std::string>& names,
                              const std::string& joint) {
    const auto found = names.find(joint);
    if (found == names.end()) return joint;
    if (!found->second.empty()) return found->second;
    return "node " + std::to_string(NodeIndex(plain, joint));  // unnamed: "node N"
  };
  using Names = const std::map<std::string, std::string>;
  for (Names* names : std::initializer_list<Names*>{&mixamo, &unreal, &rigify, &unnamed}) {
    tinygltf::Model m = plain;
    Rename(m, *names);
    const Character c = MustLoad(Glb(m), "");
    INFO(c.rig.joint_names[0]);
    REQUIRE(c.rig.chains.size() == reference.rig.chains.size());
    for (std::size_t k = 0; k < c.rig.chains.size(); ++k) {
      std::vector<std::string> expected;
      for (const std::string& joint : ChainJoints(reference.rig, k))
        expected.push_back(renamed_to(*names, joint));
      CHECK(ChainJoints(c.rig, k) == expected);
    }
    CHECK(c.rig.info.sub_base == reference.rig.info.sub_base);
  }
}

TEST_CASE("Fingers and twist bones are left out; an explicit role map wins key by key",
          "[role-map]") {
  tinygltf::Model m = Model("tall");
  Rename(m, {{"LeftHand", "mixamorig:LeftHand"}});
  for (const char* finger : {"Thumb", "Index", "Middle", "Ring", "Pinky"}) {
    std::string parent = "mixamorig:LeftHand";
    for (int k = 1; k <= 4; ++k) {
      const std::string name = std::string("mixamorig:LeftHand") + finger + std::to_string(k);
      AddJoint(m, parent, name, {0.0, 3.0, 0.0});
      parent = name;
    }
  }
  AddJoint(m, "LeftUpLeg", "LeftUpLegTwist", {0.0, 20.0, 0.0});
  AddJoint(m, "RightForeArm", "RightForeArmRoll", {0.0, 10.0, 0.0});
  for (int k = 0; k < 30; ++k)  // past a rig's 64 joints: the extra leaves go too
    AddJoint(m, "Head", "HeadProp" + std::to_string(k), {0.0, 1.0 + k, 0.0});
  Rebind(m);
  const std::string bytes = Glb(m);
  GltfInspection inspection;
  const json roles = Inspect(bytes, inspection);
  CHECK(inspection.joints.size() == 22 + 20 + 2 + 30);
  REQUIRE(roles.contains("leave_out"));
  const std::vector<std::string> left_out = roles["leave_out"].get<std::vector<std::string>>();
  CHECK(std::find(left_out.begin(), left_out.end(), "mixamorig:LeftHandThumb1") != left_out.end());
  CHECK(std::find(left_out.begin(), left_out.end(), "mixamorig:LeftHandThumb2") == left_out.end());
  CHECK(std::find(left_out.begin(), left_out.end(), "LeftUpLegTwist") != left_out.end());
  CHECK(std::find(left_out.begin(), left_out.end(), "RightForeArmRoll") != left_out.end());
  const Character c = MustLoad(bytes, "");
  CHECK(c.rig.joints.size() <= 64);
  CHECK(c.rig.JointIndex("LeftUpLegTwist") < 0);
  CHECK(c.rig.JointIndex("mixamorig:LeftHandIndex1") < 0);
  // Key by key: a grounding setting and a name given, the rest inferred.
  const Character merged = MustLoad(bytes, R"({"name": "mine", "grounding": {"max_step": 0.25}})");
  CHECK(merged.rig.info.max_step == Approx(0.25));
  CHECK(merged.rig.info.max_pelvis_drop == Approx(c.rig.info.max_pelvis_drop));
  CHECK(merged.rig.chains.size() == 5);
  CHECK(merged.inferred.size() == 5);
}

TEST_CASE("inspect reports the size, facing, units and animations of a file", "[role-map]") {
  GltfInspection tall;
  Inspect(Glb(Model("tall")), tall);
  CHECK(tall.skins == 1);
  CHECK(tall.joints.size() == 22);
  CHECK(tall.joints[0].name == "Hips");
  CHECK(tall.joints[0].parent == -1);
  CHECK(tall.units == Approx(0.01));
  CHECK(tall.height == Approx(MeshHeight(Model("tall"))).epsilon(1e-6));
  CHECK(tall.height_from_mesh);
  CHECK(tall.forward == "+z");
  CHECK(tall.bind_pose);
  REQUIRE(tall.animations.size() == 2);
  CHECK(tall.animations[0].name == "walk");
  CHECK(tall.animations[0].duration > 0.5);
  CHECK(tall.animations[0].keys > 2);
  CHECK_FALSE(tall.animations[0].in_place);  // the test characters' clips carry root motion
  CHECK(tall.animations[0].root_travel > 0.5);
  GltfInspection stocky;
  Inspect(Glb(Model("stocky")), stocky);
  CHECK(stocky.forward == "+x");
  CHECK(stocky.units == Approx(1.0));
  // The same walk with its root held in place: in place.
  tinygltf::Model m = Model("tall");
  for (tinygltf::Animation& a : m.animations)
    a.channels.erase(std::remove_if(a.channels.begin(), a.channels.end(),
                                    [](const tinygltf::AnimationChannel& c) {
                                      return c.target_path == "translation";
                                    }),
                     a.channels.end());
  GltfInspection in_place;
  Inspect(Glb(m), in_place);
  CHECK(in_place.animations[0].in_place);
  CHECK(in_place.animations[0].root_travel < 0.01);
}

TEST_CASE("Refusals of characters as they come name the cause and what to do", "[role-map]") {
  const std::string roles = RolesText("tall");
  Character c;
  // A foot that is an IK control outside the root's subtree.
  tinygltf::Model ik = Model("tall");
  AddJoint(ik, "Armature", "IK_Foot.L", {10.0, 0.0, 5.0});
  Rebind(ik);
  json map = json::parse(roles);
  map["chains"][0]["joints"][3] = "IK_Foot.L";
  Error error = Load(Glb(ik), map.dump(), c);
  CHECK(error.message.find("chain 'leg_l' names joint 'IK_Foot.L', which is not a joint of the "
                           "rig: it hangs from 'Armature', outside the subtree of the root "
                           "'Hips'") != std::string::npos);
  // No chains.
  map = json::parse(roles);
  map["chains"] = json::array();
  error = Load(Glb(Model("tall")), map.dump(), c);
  CHECK(error.message.find("role map chains is empty") != std::string::npos);
  // No legs to infer.
  tinygltf::Model legless = Model("tall");
  tinygltf::Node& hips = legless.nodes[static_cast<std::size_t>(NodeIndex(legless, "Hips"))];
  hips.children.resize(1);  // the spine only
  error = Load(Glb(legless), "", c);
  CHECK(error.message.find("no pelvis with two legs was found") != std::string::npos);
  // glTF 1.0.
  tinygltf::Model old = Model("tall");
  old.asset.version = "1.0";
  error = Load(Glb(old), roles, c);
  CHECK(error.message.find("glTF 1.0 is not supported") != std::string::npos);
  CHECK(c.rig.joints.empty());  // every refusal left the character as it was
}

TEST_CASE("A mesh crowdik cannot decode is skipped and noted; the skeleton is read", "[role-map]") {
  tinygltf::Model m = Model("tall");
  m.extensionsUsed.push_back("KHR_draco_mesh_compression");
  tinygltf::Value::Object draco;
  draco["bufferView"] = tinygltf::Value(0);
  m.meshes[0].primitives[0].extensions["KHR_draco_mesh_compression"] = tinygltf::Value(draco);
  // As a compressed primitive's are, its indices in no buffer view (tinygltf refuses those).
  m.accessors[static_cast<std::size_t>(m.meshes[0].primitives[0].indices)].bufferView = -1;
  const Character c = MustLoad(Glb(m), "");
  REQUIRE_FALSE(c.notes.empty());
  CHECK(c.notes[0].find("KHR_draco_mesh_compression, which crowdik does not decode: it was "
                        "skipped") != std::string::npos);
  CHECK(c.rig.chains.size() == 5);
  CHECK(c.height == Approx(1.7).margin(0.15));  // from the joints
}

TEST_CASE("A scene may name a character by its glTF file alone, with its height", "[role-map]") {
  Scene scene;
  const std::string gltf = "tall.gltf";  // beside the scene, in its folder
  Error error = LoadScene(R"({"terrain": {"type": "plane"}, "character": {"gltf": ")" + gltf +
                              R"("}, "motion": {"clip": 0}})",
                          kCharacters, scene);
  INFO(error.message);
  REQUIRE_FALSE(error);
  CHECK(scene.rig.chains.size() == 5);
  REQUIRE(scene.character_report.size() == 6);  // the size, then five inferred chains
  CHECK(scene.character_report[1].find("inferred leg_l: LeftUpLeg > LeftLeg > LeftFoot") == 0);
  REQUIRE(scene.clip);  // "walk", by its index
  error = LoadScene(R"({"terrain": {"type": "plane"}, "character": {"gltf": ")" + gltf +
                        R"(", "height": 1.6, "pose": "bind"}})",
                    kCharacters, scene);
  REQUIRE_FALSE(error);
  CHECK(scene.character_report[0].find("1.6 m tall") != std::string::npos);
  error = LoadScene(
      R"({"terrain": {"type": "plane"}, "character": {"gltf": ")" + gltf + R"(", "pose": "rest"}})",
      kCharacters, scene);
  CHECK(error.message.find("character pose must be \"bind\" or \"node\"") != std::string::npos);
  // A doll's size walks the built-in walk only at its height in metres.
  tinygltf::Model doll = Model("tall");
  doll.nodes[0].scale = {0.0001, 0.0001, 0.0001};
  ScalePositions(doll, 0.01);
  Rebind(doll);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "crowdik_role_map_test";
  std::filesystem::create_directories(dir);
  tinygltf::TinyGLTF writer;
  REQUIRE(writer.WriteGltfSceneToFile(&doll, (dir / "doll.glb").string(), true, true, false, true));
  error =
      LoadScene(R"({"terrain": {"type": "plane"}, "character": {"gltf": "doll.glb"}})", dir, scene);
  CHECK(error.message.find("beyond the reach of the character's legs") != std::string::npos);
  error = LoadScene(
      R"({"terrain": {"type": "plane"}, "character": {"gltf": "doll.glb", "height": 1.75}})", dir,
      scene);
  CHECK_FALSE(error);
  std::filesystem::remove_all(dir);
}
