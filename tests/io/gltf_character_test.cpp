// Tests of glTF characters (crowdik/character.h) on the two test characters of
// scenes/characters/: their rigs in crowdik's frame, their joints' own frames kept as rest
// rotations (WorldToLocal gives the file's local transforms back), .gltf and .glb alike. The
// refusals are corpus rows (tests/corpus/corpus_scenes_test.cpp).
#include <crowdik/character.h>
#include <crowdik/scene.h>

#include <tiny_gltf.h>
#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <sstream>

using namespace crowdik;

namespace {

const std::filesystem::path kCharacters = CROWDIK_CHARACTER_DIR;

Character Read(const std::string& name) {
  Character c;
  const Error error =
      ReadGltfCharacter(kCharacters / (name + ".gltf"), kCharacters / (name + ".roles.json"), c);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return c;
}

glm::vec3 Rest(const Rig& rig, const std::string& joint) {
  glm::vec3 p(0.0f);
  for (int j = rig.JointIndex(joint); j > 0;
       j = static_cast<int>(rig.joints[static_cast<std::size_t>(j)].parent))
    p += rig.joints[static_cast<std::size_t>(j)].offset_ls;
  return p;  // from the root; the root's own position is not kept
}

tinygltf::Model Model(const std::string& name) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  REQUIRE(loader.LoadASCIIFromFile(&m, &err, &warn, (kCharacters / (name + ".gltf")).string()));
  return m;
}

}  // namespace

TEST_CASE("The test characters load as humanoid rigs in crowdik's frame", "[character]") {
  const Character tall = Read("tall"), stocky = Read("stocky");
  CHECK(tall.rig.joints.size() == 22);
  CHECK(stocky.rig.joints.size() == 22);  // the file's 23 less its floor joint above the pelvis
  CHECK(tall.rig.joint_names[0] == "Hips");
  CHECK(stocky.rig.joint_names[0] == "pelvis");
  CHECK(stocky.rig.JointIndex("root") < 0);
  for (const Character* c : {&tall, &stocky}) {
    REQUIRE(c->rig.rest_rotations.size() == c->rig.joints.size());
    CHECK(c->rig.chains.size() == 5);
    CHECK(c->rig.info.leg_count == 2);
  }
  // Facing +z with the left at +x in crowdik's frame, whichever way the file faced: the left
  // hip at +x, the toes in front of the ankles.
  const auto check_frame = [](const Rig& rig, const char* hip, const char* ankle, const char* toe) {
    CHECK(Rest(rig, hip).x > 0.05f);
    CHECK(Rest(rig, toe).z - Rest(rig, ankle).z > 0.1f);
    CHECK(std::abs(Rest(rig, toe).x - Rest(rig, ankle).x) < 1e-5f);
  };
  check_frame(tall.rig, "LeftUpLeg", "LeftFoot", "LeftToeBase");
  check_frame(stocky.rig, "hip_l", "ankle_l", "ball_l");
  // Proportions, metres (the tall one's file is in centimetres under a 0.01 armature scale).
  CHECK(Rest(tall.rig, "LeftFoot").y == Approx(0.085 - 1.055).margin(1e-5));
  CHECK(Rest(stocky.rig, "ankle_l").y == Approx(0.07 - 0.73).margin(1e-5));
  CHECK(Rest(tall.rig, "LeftFoot").x == Approx(0.11).margin(1e-5));
  CHECK(Rest(stocky.rig, "ankle_l").x == Approx(0.13).margin(1e-5));
  // The joints' own frames: tall's +y runs along each bone (Blender), stocky's +x (Maya).
  const auto along = [](const Rig& rig, const char* joint, const char* child, glm::vec3 axis) {
    const glm::quat q = rig.rest_rotations[static_cast<std::size_t>(rig.JointIndex(joint))];
    const glm::vec3 bone = glm::normalize(Rest(rig, child) - Rest(rig, joint));
    CHECK(glm::dot(q * axis, bone) == Approx(1.0).margin(1e-5));
  };
  along(tall.rig, "LeftLeg", "LeftFoot", {0, 1, 0});
  along(tall.rig, "RightForeArm", "RightHand", {0, 1, 0});
  along(stocky.rig, "knee_l", "ankle_l", {1, 0, 0});
  along(stocky.rig, "elbow_r", "wrist_r", {1, 0, 0});
}

TEST_CASE("WorldToLocal of a character's rest pose gives the file's joint transforms back",
          "[character]") {
  for (const char* name : {"tall", "stocky"}) {
    INFO(name);
    const Character c = Read(name);
    const tinygltf::Model m = Model(name);
    // The rest pose: no turn from rest, the rig's rest positions (scale 1).
    std::vector<JointPose> rest(c.rig.joints.size());
    for (std::size_t j = 1; j < rest.size(); ++j)
      rest[j].position_ws = rest[c.rig.joints[j].parent].position_ws + c.rig.joints[j].offset_ls;
    for (JointPose& p : rest) p.rotation_ws = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    std::vector<glm::quat> rotations(rest.size());
    std::vector<glm::vec3> translations(rest.size());
    WorldToLocal(c.rig, rest, rotations, translations);
    // The tall one's joints are in centimetres under its armature's 0.01.
    const double unit = std::string(name) == "tall" ? 0.01 : 1.0;
    for (std::size_t j = 1; j < rest.size(); ++j) {
      const tinygltf::Node& node = m.nodes[static_cast<std::size_t>(c.nodes[j])];
      REQUIRE(node.rotation.size() == 4);
      const glm::dquat file(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
      const glm::dquat got(rotations[j]);
      CHECK(std::abs(glm::dot(file, got)) == Approx(1.0).margin(1e-6));
      for (int k = 0; k < 3; ++k)
        CHECK(translations[j][k] ==
              Approx(node.translation[static_cast<std::size_t>(k)] * unit).margin(1e-6));
    }
  }
}

TEST_CASE("A character reads the same from .glb as from .gltf", "[character]") {
  tinygltf::Model m = Model("stocky");
  std::ostringstream glb;
  tinygltf::TinyGLTF writer;
  REQUIRE(writer.WriteGltfSceneToStream(&m, glb, false, true));
  const std::string bytes = glb.str();
  REQUIRE(bytes.substr(0, 4) == "glTF");
  std::string roles;
  REQUIRE_FALSE(ReadFile(kCharacters / "stocky.roles.json", 1 << 20, roles));
  Character from_glb;
  const Error error =
      LoadGltfCharacter({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                        kCharacters, roles, from_glb);
  INFO(error.message);
  REQUIRE_FALSE(error);
  const Character from_gltf = Read("stocky");
  CHECK(from_glb.rig.joint_names == from_gltf.rig.joint_names);
  CHECK(std::memcmp(from_glb.rig.joints.data(), from_gltf.rig.joints.data(),
                    from_gltf.rig.joints.size() * sizeof(RigJoint)) == 0);
  CHECK(from_glb.nodes == from_gltf.nodes);
}

TEST_CASE("A scene walks a glTF character", "[character]") {
  Scene scene;
  // The scene's files are named relative to its folder, inside it (docs/SECURITY.md).
  const std::string text =
      R"({"terrain": {"type": "plane"}, "character": {"gltf": "tall.gltf", "roles": "tall.roles.json"}})";
  const Error error = LoadScene(text, kCharacters, scene);
  INFO(error.message);
  REQUIRE_FALSE(error);
  CHECK(scene.rig.joint_names[0] == "Hips");
  CHECK(scene.rig.rest_rotations.size() == 22);
}

TEST_CASE("A helper node between two joints is walked through: the same rig", "[character]") {
  std::string text, roles;
  REQUIRE_FALSE(ReadFile(kCharacters / "tall.gltf", kMaxGltfBytes, text));
  REQUIRE_FALSE(ReadFile(kCharacters / "tall.roles.json", 1 << 20, roles));
  // Between the hips and the spine: an empty at the origin of its parent, not in the skin.
  nlohmann::json doc = nlohmann::json::parse(text);
  for (nlohmann::json& node : doc["nodes"])
    if (node.value("name", "") == "Hips") {
      const int spine = node["children"][0];
      node["children"][0] = static_cast<int>(doc["nodes"].size());
      doc["nodes"].push_back({{"name", "Spine_ctrl"}, {"children", {spine}}});
      break;
    }
  const std::string edited = doc.dump();
  Character with_helper;
  const Error error =
      LoadGltfCharacter({reinterpret_cast<const std::uint8_t*>(edited.data()), edited.size()},
                        kCharacters, roles, with_helper);
  INFO(error.message);
  REQUIRE_FALSE(error);
  const Character plain = Read("tall");
  CHECK(with_helper.rig.joint_names == plain.rig.joint_names);
  CHECK(std::memcmp(with_helper.rig.joints.data(), plain.rig.joints.data(),
                    plain.rig.joints.size() * sizeof(RigJoint)) == 0);
}
