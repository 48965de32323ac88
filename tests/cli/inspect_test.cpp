// `crowdik inspect` (tools/inspect.h): its text and JSON on the committed tall character, the
// role map it writes read back unchanged; and, where crowdik_make_characters --wild has written
// the characters as they come, each file's inspection against the truth file beside it and
// its inferred chains against the role map written by hand beside it.
#include "inspect.h"

#include <crowdik/character.h>
#include <crowdik/scene.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

using namespace crowdik;
using nlohmann::json;

namespace {

const std::filesystem::path kCharacters = CROWDIK_CHARACTER_DIR;

GltfInspection MustInspect(const std::filesystem::path& file) {
  GltfInspection g;
  const Error error = ReadGltfInspection(file, 0, g);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return g;
}

std::vector<std::vector<std::string>> ChainJoints(const json& roles) {
  std::vector<std::vector<std::string>> out;
  for (const json& chain : roles["chains"]) out.push_back(chain["joints"]);
  return out;
}

}  // namespace

TEST_CASE("inspect prints a person's text and a script's JSON", "[inspect]") {
  const GltfInspection g = MustInspect(kCharacters / "tall.gltf");
  const std::string text = InspectionText(g, "tall.gltf");
  for (const char* line :
       {"tall.gltf: skin 0 of 1, 22 joints\n", "units: 0.01 m", "facing: +z\n",
        "joints:\n  Hips\n    Spine\n",
        "  'walk': 1.250 s, 76 keys, root travel 1.436 m per loop, with root motion\n",
        "  leg_l: LeftUpLeg > LeftLeg > LeftFoot > LeftToeBase (by name; heel and toe from the "
        "mesh)\n",
        "role map:\n{\n"})
    CHECK(text.find(line) != std::string::npos);
  CHECK(text.find("leg length: 94 units, 0.940 m") != std::string::npos);
  const json j = InspectionJson(g);
  CHECK(j["joints"].size() == 22);
  CHECK(j["joints"][1]["parent"] == "Hips");
  CHECK(j["forward"] == "+z");
  CHECK(j["units"].get<double>() == Approx(0.01));
  CHECK(j["height"]["file_units"].get<double>() ==
        Approx(100.0 * j["height"]["metres"].get<double>()));
  CHECK(j["animations"][1]["name"] == "run");
  CHECK(j["roles"]["root"] == "Hips");
  // The written role map is read unchanged: the same rig as the inferred one.
  Character inferred, written;
  REQUIRE_FALSE(ReadGltfCharacter(kCharacters / "tall.gltf", "", inferred));
  const std::filesystem::path roles =
      std::filesystem::temp_directory_path() / "crowdik_inspect_test.roles.json";
  InspectOptions options;
  options.file = (kCharacters / "tall.gltf").string();
  options.json = true;
  options.roles_out = roles.string();
  REQUIRE(RunInspect(options) == 0);
  const Error error = ReadGltfCharacter(kCharacters / "tall.gltf", roles, written);
  INFO(error.message);
  REQUIRE_FALSE(error);
  CHECK(written.rig.joint_names == inferred.rig.joint_names);
  CHECK(std::memcmp(written.rig.chains.data(), inferred.rig.chains.data(),
                    inferred.rig.chains.size() * sizeof(RigChain)) == 0);
  std::filesystem::remove(roles);
  // A file that is not there: 1, and the sentence on stderr.
  options.file = (kCharacters / "no_such.glb").string();
  options.roles_out.clear();
  CHECK(RunInspect(options) == 1);
}

#ifdef CROWDIK_WILD_CHARACTER_DIR
TEST_CASE("inspect on the characters as they come agrees with their truth files",
          "[wild-inspect]") {
  const std::filesystem::path dir = CROWDIK_WILD_CHARACTER_DIR;
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!name.ends_with(".truth.json")) continue;
    const std::string stem = name.substr(0, name.size() - 11);
    INFO(stem);
    ++files;
    std::string text;
    REQUIRE_FALSE(ReadFile(entry.path(), 1 << 24, text));
    const json truth = json::parse(text);
    const GltfInspection g = MustInspect(dir / (stem + ".glb"));
    const json j = InspectionJson(g);
    CHECK(j["joints"].size() == truth["joints"].get<std::size_t>());
    CHECK(j["forward"] == truth["facing"]);
    CHECK(j["units"].get<double>() == Approx(truth["unit_scale"].get<double>()));
    // The height from the mesh where it can be decoded, else from the joints: from the
    // ground they stand on (the toes' joints stand 2 cm above it), within 3 cm of the lowest
    // joint to the highest.
    const bool compressed = !truth["mesh_compression"].is_null();
    if (compressed)
      CHECK(j["height"]["metres"].get<double>() ==
            Approx(truth["height_m"].get<double>()).margin(0.03));
    else
      CHECK(j["height"]["metres"].get<double>() ==
            Approx(truth["mesh_height_m"].get<double>()).epsilon(1e-4));
    CHECK(j["height_from"] == (compressed ? "joints" : "mesh"));
    const bool noted_pose = std::any_of(g.notes.begin(), g.notes.end(), [](const std::string& n) {
      return n.find("node pose is not the bind pose") != std::string::npos;
    });
    CHECK(noted_pose == !truth["node_pose_is_bind_pose"].get<bool>());
    const bool noted_mesh = std::any_of(g.notes.begin(), g.notes.end(), [](const std::string& n) {
      return n.find("KHR_draco_mesh_compression, which crowdik does not decode") !=
             std::string::npos;
    });
    CHECK(noted_mesh == compressed);
    REQUIRE(j["animations"].size() == truth["animations"].size());
    for (std::size_t a = 0; a < truth["animations"].size(); ++a) {
      const json& want = truth["animations"][a];
      const json& got = j["animations"][a];
      CHECK(got["name"] == want["name"]);
      CHECK(got["keys"] == want["keys"]);
      CHECK(got["duration"].get<double>() == Approx(want["duration_s"].get<double>()).margin(1e-5));
      CHECK(got["root_travel"].get<double>() ==
            Approx(want["root_travel_m"].get<double>()).margin(1e-4));
      CHECK(got["in_place"] == want["in_place"]);
    }
    // The inferred chains are the ones the generator's role map names, and the inferred role
    // map loads as it is written.
    std::string roles;
    REQUIRE_FALSE(ReadFile(dir / (stem + ".roles.json"), 1 << 24, roles));
    CHECK(ChainJoints(j["roles"]) == ChainJoints(json::parse(roles)));
    Character character;
    const Error error = ReadGltfCharacter(dir / (stem + ".glb"), "", character);
    INFO(error.message);
    CHECK_FALSE(error);
  }
  CHECK(files >= 7);
}
#endif
