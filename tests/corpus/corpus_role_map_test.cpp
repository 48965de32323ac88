// Corpus rows of characters as they come (corpus.h): the bind pose, heights, the inferred role
// map and the refusals that came with them, each row a ctest test (corpus.<row>) of the
// character_corpus_tests executable (tests/io/characters.cmake). The files are the committed
// tall character edited with tinygltf (tests/io/character_files.h).
#include "corpus.h"

#include <crowdik/character.h>
#include <crowdik/scene.h>

#include "character_files.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>

using namespace crowdik;
using namespace crowdik::corpus;
using namespace crowdik::test_characters;
using nlohmann::json;

namespace {

struct Row {
  std::string name;
  std::function<std::string()> gltf;   // the file's bytes
  std::function<std::string()> roles;  // the role map's text ("" for none)
  CharacterOptions options;
  Expected expected;
};

using ModelEdit = std::function<void(tinygltf::Model&)>;
std::function<std::string()> Tall(ModelEdit edit = {}) {
  return [edit] {
    tinygltf::Model m = Model("tall");
    if (edit) edit(m);
    return Glb(m);
  };
}
std::function<std::string()> TallRoles(std::function<void(json&)> edit = {}) {
  return [edit] {
    json roles = json::parse(RolesText("tall"));
    if (edit) edit(roles);
    return roles.dump();
  };
}
std::function<std::string()> NoRoles() {
  return [] { return std::string(); };
}
CharacterOptions Height(float metres) {
  CharacterOptions o;
  o.height = metres;
  return o;
}

std::string Check(const Row& row) {
  const std::string file = row.gltf(), roles = row.roles();
  Character character;
  character.nodes = {-7};
  const Error error = Load(file, roles, character, row.options);
  Report report;
  if (row.expected.outcome == Outcome::kRefused) {
    if (!error)
      report.Add("LoadGltfCharacter: accepted what it must refuse");
    else
      CheckRefusal(row.expected, error, "LoadGltfCharacter", report);
    if (error && character.nodes != std::vector<int>{-7})
      report.Add("the refused load changed the character");
  } else if (error) {
    report.Add("LoadGltfCharacter: refused (\"", error.message, "\")");
  } else if (const Error problem = ValidateRig(character.rig)) {
    report.Add("the character's rig does not validate: ", problem.message);
  } else if (!row.expected.names.empty()) {  // a solved row may name a note it must have
    bool noted = false;
    for (const std::string& note : character.notes)
      noted = noted || note.find(row.expected.names) != std::string::npos;
    if (!noted) report.Add("no note names '", row.expected.names, "'");
  }
  return report.text();
}

Expected SolvedNoting(std::string note) {
  Expected e;
  e.names = std::move(note);
  return e;
}

std::vector<Row> Rows() {
  return {
      {"character.inferred.tall", Tall(), NoRoles(), {}, Solved()},
      {"character.inferred.mixamo_names",
       Tall([](tinygltf::Model& m) {
         for (std::size_t i = 1; i < m.nodes.size(); ++i)
           m.nodes[i].name = "mixamorig:" + m.nodes[i].name;
       }),
       NoRoles(),
       {},
       Solved()},
      {"character.inferred.unnamed_joints",
       Tall([](tinygltf::Model& m) {
         for (tinygltf::Node& n : m.nodes) n.name.clear();
       }),
       NoRoles(),
       {},
       Solved()},
      {"character.inferred.no_pelvis",
       Tall([](tinygltf::Model& m) {
         m.nodes[static_cast<std::size_t>(NodeIndex(m, "Hips"))].children.resize(1);
       }),
       NoRoles(),
       {},
       Refused("no pelvis with two legs was found in the skin")},
      {"character.crouched_node_pose",
       Tall([](tinygltf::Model& m) {
         tinygltf::Node& knee = m.nodes[static_cast<std::size_t>(NodeIndex(m, "LeftLeg"))];
         knee.rotation = {-0.5, 0.0, 0.0, 0.8660254037844386};
       }),
       TallRoles(),
       {},
       SolvedNoting("the file's node pose is not its bind pose")},
      {"character.draco_mesh_skipped",
       Tall([](tinygltf::Model& m) {
         m.extensionsUsed.push_back("KHR_draco_mesh_compression");
         m.extensionsRequired.push_back("KHR_draco_mesh_compression");
         tinygltf::Value::Object draco;
         draco["bufferView"] = tinygltf::Value(0);
         m.meshes[0].primitives[0].extensions["KHR_draco_mesh_compression"] =
             tinygltf::Value(draco);
         m.accessors[static_cast<std::size_t>(m.meshes[0].primitives[0].indices)].bufferView = -1;
       }),
       NoRoles(),
       {},
       SolvedNoting("KHR_draco_mesh_compression, which crowdik does not decode")},
      {"character.gltf_1",
       Tall([](tinygltf::Model& m) { m.asset.version = "1.0"; }),
       TallRoles(),
       {},
       Refused("glTF 1.0 is not supported")},
      {"character.roles.chain_joint_outside_root",
       Tall([](tinygltf::Model& m) {
         AddJoint(m, "Armature", "IK_Foot.L", {10.0, 0.0, 5.0});
         Rebind(m);
       }),
       TallRoles([](json& r) { r["chains"][0]["joints"][3] = "IK_Foot.L"; }),
       {},
       Refused("names joint 'IK_Foot.L', which is not a joint of the rig: it hangs from "
               "'Armature', outside the subtree of the root 'Hips'")},
      {"character.roles.chains_empty",
       Tall(),
       TallRoles([](json& r) { r["chains"] = json::array(); }),
       {},
       Refused("role map chains is empty: a character needs at least its legs")},
      {"character.roles.completed_key_by_key",
       Tall(),
       [] { return std::string(R"({"name": "mine", "grounding": {"max_step": 0.3}})"); },
       {},
       Solved()},
      {"character.height_scaled", Tall(), TallRoles(), Height(1.6f), Solved()},
      {"character.height_too_large", Tall(), TallRoles(), Height(11.0f),
       Refused("character height must be in [0.1, 10] m")},
      {"character.height_too_small", Tall(), TallRoles(), Height(0.05f),
       Refused("character height must be in [0.1, 10] m")},
      {"character.inverse_binds_too_few",
       Tall([](tinygltf::Model& m) {
         m.accessors[static_cast<std::size_t>(m.skins[0].inverseBindMatrices)].count = 3;
       }),
       TallRoles(),
       {},
       Refused("has fewer inverse bind matrices than joints")},
      {"character.inverse_binds_singular",
       Tall([](tinygltf::Model& m) {
         const tinygltf::Accessor& a =
             m.accessors[static_cast<std::size_t>(m.skins[0].inverseBindMatrices)];
         const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
         std::fill_n(m.buffers[0].data.begin() + static_cast<std::ptrdiff_t>(v.byteOffset), 64,
                     std::uint8_t{0});
       }),
       TallRoles(),
       {},
       Refused("has inverse bind matrices that cannot be inverted")},
  };
}

// Scene rows: the character's new keys.
struct SceneRow {
  std::string name;
  std::string character;  // the scene's "character" object
  std::string motion;     // its "motion" object, or empty
  Expected expected;
};

std::vector<SceneRow> SceneRows() {
  return {
      {"scene.character.gltf_alone", R"({"gltf": "tall.gltf"})", "", Solved()},
      {"scene.character.height_and_pose", R"({"gltf": "tall.gltf", "height": 1.7, "pose": "node"})",
       "", Solved()},
      {"scene.character.height_beside_rig", R"({"rig": "../../rigs/humanoid.json", "height": 1.7})",
       "", Refused("character height and pose are a glTF character's")},
      {"scene.character.height_not_a_size", R"({"gltf": "tall.gltf", "height": 0})", "",
       Refused("character height must be in [0.1, 10] m")},
      {"scene.character.pose_unknown", R"({"gltf": "tall.gltf", "pose": "rest"})", "",
       Refused("character pose must be \"bind\" or \"node\", not 'rest'")},
      {"scene.character.roles_without_gltf", R"({"roles": "tall.roles.json"})", "",
       Refused("character roles needs the character's glTF file (character gltf)")},
      {"scene.motion.clip_index", R"({"gltf": "tall.gltf"})", R"({"clip": 1})", Solved()},
      {"scene.motion.clip_index_negative", R"({"gltf": "tall.gltf"})", R"({"clip": -1})",
       Refused("motion clip must be an animation's name or its index, a whole number from 0")},
  };
}

std::string CheckScene(const SceneRow& row) {
  // One walker: the default plane holds one however far a clip's walk goes.
  std::string text =
      R"({"terrain": {"type": "plane"}, "crowd": {"count": 1}, "character": )" + row.character;
  if (!row.motion.empty()) text += R"(, "motion": )" + row.motion;
  text += "}";
  Scene scene;
  scene.name = "untouched";
  const Error error = LoadScene(text, kCharacters, scene);
  Report report;
  if (row.expected.outcome == Outcome::kRefused) {
    if (!error)
      report.Add("LoadScene: accepted what it must refuse");
    else
      CheckRefusal(row.expected, error, "LoadScene", report);
    if (error && scene.name != "untouched") report.Add("the refused load changed the scene");
  } else if (error) {
    report.Add("LoadScene: refused (\"", error.message, "\")");
  } else if (scene.character_report.empty()) {
    report.Add("a glTF character without its report lines");
  }
  return report.text();
}

const bool registered = [] {
  for (const Row& row : Rows())
    RegisterRow({row.name, "characters", row.expected.outcome, nullptr},
                [row] { return Check(row); });
  for (const SceneRow& row : SceneRows())
    RegisterRow({row.name, "scenes", row.expected.outcome, nullptr},
                [row] { return CheckScene(row); });
  return true;
}();

}  // namespace
