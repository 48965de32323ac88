// Tests of the humanoid rig loader (LoadRig and its messages, ValidateRig): the default rig, and
// bad rigs made from its JSON (rigs/humanoid.json) edited with nlohmann::json.
#include "humanoid_test_support.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

// ---- Rig JSON ---------------------------------------------------------------------------------

std::string DefaultRigText() {
  const std::filesystem::path path = std::filesystem::path(CROWDIK_RIG_DIR) / "humanoid.json";
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

json DefaultRigJson() { return json::parse(DefaultRigText()); }

json& JointNamed(json& doc, const std::string& name) {
  for (json& j : doc["joints"])
    if (j["name"] == name) return j;
  FAIL("no joint " << name);
  return doc;
}

json& ChainNamed(json& doc, const std::string& name) {
  for (json& c : doc["chains"])
    if (c["name"] == name) return c;
  FAIL("no chain " << name);
  return doc;
}

// Loads the edited rig: it must be refused, with a message containing every one of `names`.
void RequireRefused(const std::string& text, const std::vector<std::string>& names) {
  Rig rig;
  const Error error = LoadRig(text, rig);
  INFO("LoadRig said: " << error.message);
  REQUIRE(error.code == ErrorCode::kInvalidInput);
  for (const std::string& name : names) CHECK_THAT(error.message, Catch::Contains(name));
  CHECK(rig.joints.empty());
  CHECK(rig.chains.empty());
}

}  // namespace

// ---- Rig loading ------------------------------------------------------------------------------

TEST_CASE("The default humanoid rig has 22 joints and the 5 chains in solve order",
          "[humanoid][rig]") {
  const Rig& rig = DefaultHumanoidRig();
  REQUIRE(rig.joints.size() == 22);
  REQUIRE(rig.joint_names.size() == 22);
  REQUIRE(rig.chains.size() == 5);
  const std::vector<std::string> names{"leg_l", "leg_r", "spine", "arm_l", "arm_r"};
  const std::vector<std::uint32_t> roles{CROWDIK_ROLE_LEG, CROWDIK_ROLE_LEG, CROWDIK_ROLE_SPINE,
                                         CROWDIK_ROLE_ARM, CROWDIK_ROLE_ARM};
  for (std::size_t c = 0; c < 5; ++c) {
    CHECK(rig.chain_names[c] == names[c]);
    CHECK(rig.chains[c].role == roles[c]);
    CHECK(rig.ChainIndex(names[c]) == static_cast<int>(c));
  }
  CHECK(rig.info.joint_count == 22);
  CHECK(rig.info.chain_count == 5);
  CHECK(rig.info.leg_count == 2);
  CHECK(rig.info.sub_base == JointId("chest"));
  CHECK(rig.joints[0].parent == CROWDIK_NO_PARENT);
  for (std::size_t j = 1; j < rig.joints.size(); ++j) CHECK(rig.joints[j].parent < j);
  CHECK(rig.info.max_ankle_cos == Approx(std::cos(45.0 * std::numbers::pi / 180.0)).margin(1e-6));
  // Offsets are the differences of the JSON's rest positions.
  const json doc = DefaultRigJson();
  for (const json& j : doc["joints"]) {
    if (j["parent"].is_null()) continue;
    const std::uint32_t index = JointId(j["name"].get<std::string>().c_str());
    const json& parent = JointNamed(const_cast<json&>(doc), j["parent"].get<std::string>());
    for (int axis = 0; axis < 3; ++axis)
      CHECK(rig.joints[index].offset_ls[axis] ==
            Approx(j["position"][axis].get<double>() - parent["position"][axis].get<double>())
                .margin(1e-6));
  }
  // Loading the source file gives the built-in rig.
  Rig loaded;
  REQUIRE_FALSE(LoadRig(DefaultRigText(), loaded));
  CHECK(loaded.joints.size() == rig.joints.size());
  CHECK(std::memcmp(loaded.chains.data(), rig.chains.data(),
                    rig.chains.size() * sizeof(RigChain)) == 0);
}

TEST_CASE("LoadRig refuses a rig whose chains iterate past the kernels' loop budget",
          "[humanoid][rig]") {
  // The default rig with every chain at 1,024 iterations: up to ~80,000 loop trips per
  // humanoid, which llvmpipe would cut short at 65,535 without a word.
  json doc = json::parse(DefaultRigText());
  for (json& c : doc["chains"]) c["iterations"] = CROWDIK_MAX_ITERATIONS;
  RequireRefused(doc.dump(), {"loop trips", "'leg_l' 1024 x effector 2", "lower the iterations"});
}

TEST_CASE("LoadRig refuses bad rigs and names the culprit", "[humanoid][rig]") {
  json doc = DefaultRigJson();
  SECTION("a parent listed after its child (a cycle)") {
    JointNamed(doc, "spine_01")["parent"] = "chest";  // spine_01 -> chest -> spine_02 -> spine_01
    RequireRefused(doc.dump(), {"spine_01", "chest"});
  }
  SECTION("an unknown parent") {
    JointNamed(doc, "thigh_l")["parent"] = "hips";
    RequireRefused(doc.dump(), {"thigh_l", "hips"});
  }
  SECTION("a duplicate joint name") {
    JointNamed(doc, "toe_r")["name"] = "toe_l";
    RequireRefused(doc.dump(), {"toe_l", "twice"});
  }
  SECTION("a chain that is not a parent path") {
    ChainNamed(doc, "leg_r")["joints"] = json::array({"thigh_r", "calf_r", "toe_r"});
    RequireRefused(doc.dump(), {"leg_r", "toe_r", "calf_r"});
  }
  SECTION("a zero-length bone in a chain") {
    JointNamed(doc, "lowerarm_l")["position"] = JointNamed(doc, "upperarm_l")["position"];
    RequireRefused(doc.dump(), {"arm_l", "lowerarm_l", "zero length"});
  }
  SECTION("an effector not in the chain") {
    ChainNamed(doc, "arm_l")["effector"] = "hand_r";
    RequireRefused(doc.dump(), {"arm_l", "hand_r"});
  }
  SECTION("an effector that is the chain's first joint") {
    ChainNamed(doc, "leg_l")["effector"] = "thigh_l";
    RequireRefused(doc.dump(), {"leg_l", "thigh_l"});
  }
  SECTION("a joint in two chains") {
    doc["chains"].push_back(json{{"name", "extra"},
                                 {"role", "arm"},
                                 {"joints", json::array({"lowerarm_l", "hand_l"})},
                                 {"effector", "hand_l"}});
    RequireRefused(doc.dump(), {"extra", "lowerarm_l", "arm_l"});
  }
  SECTION("a spine whose effector is not the sub_base") {
    ChainNamed(doc, "spine")["effector"] = "neck";
    RequireRefused(doc.dump(), {"spine", "sub_base"});
  }
  SECTION("an arm that does not hang below the sub_base") {
    JointNamed(doc, "clavicle_r")["parent"] = "pelvis";
    RequireRefused(doc.dump(), {"arm_r", "sub_base"});
  }
  SECTION("a tilt fade height of 0") {
    doc["grounding"]["tilt_fade_height"] = 0.0;
    RequireRefused(doc.dump(), {"tilt_fade_height"});
  }
  SECTION("a soft reach outside (0, 1]") {
    for (const double soft_reach : {0.0, 1.5}) {
      doc["grounding"]["soft_reach"] = soft_reach;
      RequireRefused(doc.dump(), {"soft_reach"});
    }
  }
  SECTION("a tilt speed of 0") {
    doc["grounding"]["max_tilt_speed"] = 0.0;
    RequireRefused(doc.dump(), {"max_tilt_speed"});
  }
  SECTION("bad JSON") {
    std::string text = DefaultRigText();
    text.resize(text.size() / 2);
    RequireRefused(text, {"rig JSON"});
  }
  SECTION("a hinge reference not perpendicular to its axis") {
    ChainNamed(doc, "leg_l")["limits"]["calf_l"]["hinge"]["reference"] = json::array({1, 0.2, 0});
    RequireRefused(doc.dump(), {"leg_l", "calf_l", "perpendicular"});
  }
  SECTION("a misspelt key") {
    json& leg = ChainNamed(doc, "leg_l");
    leg["pole_wieght"] = leg["pole_weight"];
    leg.erase("pole_weight");
    RequireRefused(doc.dump(), {"leg_l", "pole_wieght", "unknown"});
  }
  SECTION("a misspelt grounding or top-level key") {
    doc["grounding"]["max_stpe"] = 0.3;
    RequireRefused(doc.dump(), {"grounding", "max_stpe"});
    doc["grounding"].erase("max_stpe");
    doc["chians"] = json::array();
    RequireRefused(doc.dump(), {"chians"});
  }
  SECTION("a key given twice in one object") {
    std::string text = doc.dump();
    const std::string once = "\"iterations\":32";
    REQUIRE(text.find(once) != std::string::npos);
    text.replace(text.find(once), once.size(), once + ",\"iterations\":4");
    RequireRefused(text, {"iterations", "twice"});
  }
  SECTION("iterations that are no whole number in range") {
    for (const json& bad :
         {json(4294967296ull), json(1e19), json(2.9), json(-1), json(1025), json("8")}) {
      INFO("iterations " << bad.dump());
      ChainNamed(doc, "leg_l")["iterations"] = bad;
      RequireRefused(doc.dump(), {"leg_l", "iterations", "whole number"});
    }
  }
  SECTION("a number beyond float's range") {
    ChainNamed(doc, "arm_l")["tolerance"] = 1e300;
    RequireRefused(doc.dump(), {"arm_l", "tolerance"});
  }
  SECTION("a misspelt limit kind, a limit that is no object, an empty limit") {
    json& limits = ChainNamed(doc, "leg_l")["limits"];
    limits["calf_l"] = {{"hnige", limits["calf_l"]["hinge"]}};
    RequireRefused(doc.dump(), {"calf_l", "hnige"});
    limits["calf_l"] = 90;
    RequireRefused(doc.dump(), {"calf_l", "object"});
    limits["calf_l"] = json::object();
    RequireRefused(doc.dump(), {"calf_l", "hinge, cone or twist"});
  }
  SECTION("a limit that could never act: after the effector, or on a last-joint effector") {
    ChainNamed(doc, "leg_l")["limits"]["toe_l"] = {{"twist", {-10, 10}}};
    RequireRefused(doc.dump(), {"leg_l", "toe_l", "could never act", "after the effector"});
    ChainNamed(doc, "leg_l")["limits"].erase("toe_l");
    ChainNamed(doc, "arm_l")["limits"]["hand_l"] = {{"cone", {{"axis", {1, 0, 0}}, {"angle", 40}}}};
    RequireRefused(doc.dump(), {"arm_l", "hand_l", "could never act", "last joint"});
  }
  SECTION("a document nested a million levels deep") {
    std::string text = doc.dump();
    text.insert(text.size() - 1,
                ",\"deep\":" + std::string(1000000, '[') + std::string(1000000, ']'));
    RequireRefused(text, {"nests deeper"});
  }
  SECTION("a file of more than 16 MiB") {
    std::string text = doc.dump();
    text.append(std::size_t{17} << 20, ' ');
    RequireRefused(text, {"16 MiB"});
  }
  SECTION("the unedited document loads (the edits above are what breaks it)") {
    Rig rig;
    CHECK_FALSE(LoadRig(doc.dump(), rig));
    CHECK(rig.joints.size() == 22);
  }
}

TEST_CASE("Rest rotations load per joint, normalised, the others the identity, and are checked",
          "[humanoid][rig]") {
  json doc = DefaultRigJson();
  // glTF's order: [x, y, z, w]; a quarter turn about z, 0.05 % off unit length.
  JointNamed(doc, "calf_l")["rotation"] = {0.0, 0.0, 0.70746, 0.70746};
  Rig rig;
  const Error error = LoadRig(doc.dump(), rig);
  INFO(error.message);
  REQUIRE_FALSE(error);
  REQUIRE(rig.rest_rotations.size() == rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const glm::quat q = rig.rest_rotations[j];
    if (rig.joint_names[j] == "calf_l") {
      CHECK(q.z == Approx(std::sqrt(0.5)).epsilon(1e-6));
      CHECK(q.w == Approx(std::sqrt(0.5)).epsilon(1e-6));
    } else {
      CHECK(q == glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    }
  }
  // A rig without any keeps none: every rest rotation the identity.
  CHECK(DefaultHumanoidRig().rest_rotations.empty());

  JointNamed(doc, "calf_l")["rotation"] = {0.0, 0.0, 1.0};
  RequireRefused(doc.dump(), {"joint 'calf_l' rotation must be a quaternion [x, y, z, w]"});
  JointNamed(doc, "calf_l")["rotation"] = {0.0, 0.0, 0.0, 1.01};
  RequireRefused(doc.dump(), {"joint 'calf_l' rotation must be a unit quaternion"});
  JointNamed(doc, "calf_l")["rotation"] = {0.0, 0.0, 0.0, "1"};
  RequireRefused(doc.dump(), {"joint 'calf_l' rotation must be a number"});

  Rig edited = DefaultHumanoidRig();
  edited.rest_rotations.assign(3, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  CHECK_THAT(
      ValidateRig(edited).message,
      Catch::Contains("a rig's rest_rotations hold 3 rotations, one per joint (22) or none"));
  edited.rest_rotations.assign(edited.joints.size(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  edited.rest_rotations[5] = glm::quat(0.9f, 0.0f, 0.0f, 0.0f);
  CHECK_THAT(ValidateRig(edited).message,
             Catch::Contains("joint 'head' rest rotation must be a unit quaternion"));
}

TEST_CASE("A rig edited through the API is checked on every solve, the field named",
          "[humanoid][rig]") {
  // Rig's fields are public: each edit below would reach an index out of range or a silently
  // wrong solve if the solvers trusted the struct.
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Frame f = Animate(DefaultHumanoidRig(), flat, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  struct Edit {
    const char* name;
    std::function<void(Rig&)> apply;
    const char* named;  // what the message must name
  };
  const std::uint32_t leg_l = ChainOf("leg_l");
  const std::vector<Edit> edits = {
      {"leg_count 5", [](Rig& r) { r.info.leg_count = 5; }, "leg_count"},
      {"joint_count 40", [](Rig& r) { r.info.joint_count = 40; }, "joint_count"},
      {"a parent of 1000", [](Rig& r) { r.joints[5].parent = 1000; }, "joint 'head'"},
      {"a parent after its child", [](Rig& r) { r.joints[1].parent = 3; }, "joint 'spine_01'"},
      {"sub_base no joint", [](Rig& r) { r.info.sub_base = 99; }, "sub_base"},
      {"a chain joint of 200", [=](Rig& r) { r.chains[leg_l].joint[1] = 200; }, "chain 'leg_l'"},
      {"a chain through the root", [=](Rig& r) { r.chains[leg_l].joint[0] = 0; }, "chain 'leg_l'"},
      {"effector 0", [=](Rig& r) { r.chains[leg_l].effector = 0; }, "effector"},
      {"17 chain joints", [=](Rig& r) { r.chains[leg_l].joint_count = 17; }, "chain 'leg_l'"},
      {"a role of 7", [=](Rig& r) { r.chains[leg_l].role = 7; }, "role"},
      {"a limit past the end", [=](Rig& r) { r.chains[leg_l].limit[1] = 50; }, "limit"},
      {"a limit of unknown type", [](Rig& r) { r.limits[0].type = 64; }, "limit"},
      {"2000 iterations", [=](Rig& r) { r.chains[leg_l].max_iterations = 2000; }, "max_iterations"},
      {"a NaN tolerance", [=](Rig& r) { r.chains[leg_l].tolerance = kNaN; }, "tolerance"},
      {"a NaN pole", [=](Rig& r) { r.chains[leg_l].pole_ms.x = kNaN; }, "pole"},
      {"a joint claiming a chain", [](Rig& r) { r.joints[6].chain = 2; }, "chain 'spine'"},
      {"a NaN max_offset_speed", [](Rig& r) { r.info.max_offset_speed = kNaN; },
       "max_offset_speed"},
      {"soft_reach 2", [](Rig& r) { r.info.soft_reach = 2.0f; }, "soft_reach"},
      {"a NaN offset", [](Rig& r) { r.joints[3].offset_ls.y = kNaN; }, "joint 'chest'"},
  };
  for (const Edit& edit : edits) {
    INFO(edit.name);
    Rig rig = DefaultHumanoidRig();
    edit.apply(rig);
    const Error checked = ValidateRig(rig);
    INFO("ValidateRig said: " << checked.message);
    CHECK(checked.code == ErrorCode::kInvalidInput);
    CHECK_THAT(checked.message, Catch::Contains(edit.named));
    std::vector<JointPose> poses(rig.joints.size());
    std::vector<ChainStatus> chains(rig.chains.size());
    std::vector<HumanoidStatus> statuses(1);
    const HumanoidBatch batch{&rig, &flat, f.humanoids, f.locals, f.targets, f.states};
    const Error error = cpu::SolveHumanoids(batch, {poses, chains, statuses});
    CHECK(error.code == ErrorCode::kInvalidInput);
    CHECK(error.message == "rig: " + checked.message);
  }
  CHECK_FALSE(ValidateRig(DefaultHumanoidRig()));
}
