// The characters "as they come" (crowdik_make_characters --wild, written into the build tree
// at CROWDIK_WILD_CHARACTER_DIR): each file, read with tinygltf alone, has the trait it is
// made for, its twin tpose_metres.glb has none, and each NAME.truth.json says what the file
// holds. Every figure is measured here from the file's own nodes, skin and keys, by forward
// kinematics of the tests' own, not taken from the generator.
#include "wild_support.h"

#include <map>

using namespace wild;

TEST_CASE("Each character as it comes holds what its truth file says", "[wild]") {
  const std::string name = GENERATE(from_range(std::begin(kNames), std::end(kNames)));
  INFO(name);
  const tinygltf::Model m = Load(name);
  const json t = Truth(name);
  const tinygltf::Skin& skin = m.skins.at(0);
  CHECK(skin.joints.size() == t["joints"].get<std::size_t>());
  const std::vector<glm::dmat4> bind = BindPose(m);
  double lo = 1e30, hi = -1e30;
  for (const glm::dmat4& b : bind) lo = std::min(lo, b[3].y), hi = std::max(hi, b[3].y);
  CHECK(hi - lo == Approx(t["height_m"].get<double>()).margin(1e-4));
  // The units: the scale of the skeleton's parent (an armature), or 1.
  const std::vector<glm::dmat4> rest = World(m, NodePose(m));
  const auto root = static_cast<std::size_t>(skin.joints[0]);
  double unit = 1.0;
  for (std::size_t k = 0; k < m.nodes.size(); ++k)
    for (const int c : m.nodes[k].children)
      if (static_cast<std::size_t>(c) == root) unit = glm::length(glm::dvec3(rest[k][0]));
  CHECK(unit == Approx(t["unit_scale"].get<double>()).epsilon(1e-6));
  CHECK((hi - lo) / unit == Approx(t["file_height"].get<double>()).epsilon(1e-6));
  // Facing +z: the lowest joint (a toe) lies ahead of its parent (the foot).
  const auto toe = static_cast<std::size_t>(
      std::min_element(bind.begin(), bind.end(),
                       [](const glm::dmat4& a, const glm::dmat4& b) { return a[3].y < b[3].y; }) -
      bind.begin());
  std::size_t foot = 0;
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    for (const int c : m.nodes[static_cast<std::size_t>(skin.joints[j])].children)
      if (c == skin.joints[toe]) foot = j;
  CHECK(t["facing"] == "+z");
  CHECK(bind[toe][3].z - bind[foot][3].z > 0.1);
  CHECK(std::abs(bind[toe][3].x - bind[foot][3].x) < 0.01);
  REQUIRE(m.animations.size() == 2);
  REQUIRE(t["animations"].size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const tinygltf::Animation& a = m.animations[k];
    const json& ta = t["animations"][k];
    INFO("animation " << k);
    CHECK((ta["name"].is_null() ? std::string() : ta["name"].get<std::string>()) == a.name);
    const std::size_t keys = Keys(m, a);
    CHECK(keys == ta["keys"].get<std::size_t>());
    const std::vector<float> times = Floats(m, a.samplers[0].input);
    CHECK(times.back() - times.front() == Approx(ta["duration_s"].get<double>()).margin(1e-6));
    // In place: the root's world position travels 0-2 mm over the loop.
    const glm::dvec3 d = Position(World(m, PoseAt(m, a, keys - 1))[root]) -
                         Position(World(m, PoseAt(m, a, 0))[root]);
    CHECK(std::hypot(d.x, d.z) < 0.002);
    CHECK(std::hypot(d.x, d.z) == Approx(ta["root_travel_m"].get<double>()).margin(1e-5));
    CHECK(ta["in_place"] == true);
    double worst = 0.0;
    const std::vector<Trs> first = PoseAt(m, a, 0), last = PoseAt(m, a, keys - 1);
    for (const int j : skin.joints)
      worst = std::max(worst, AngleDegrees(first[static_cast<std::size_t>(j)].r,
                                           last[static_cast<std::size_t>(j)].r));
    CHECK(worst == Approx(ta["loop_error_deg"].get<double>()).margin(0.01));
  }
}

TEST_CASE("mixamo.glb has Mixamo's names, fingers and twist bones", "[wild]") {
  const tinygltf::Model m = Load("mixamo");
  const tinygltf::Skin& skin = m.skins.at(0);
  CHECK(skin.joints.size() >= 49);
  CHECK(skin.joints.size() <= 67);
  std::map<std::string, int> joint;
  for (const int j : skin.joints) {
    const std::string& name = m.nodes[static_cast<std::size_t>(j)].name;
    CHECK(name.rfind("mixamorig:", 0) == 0);
    joint[name] = j;
  }
  const auto parent_of = [&](int node) {
    for (std::size_t k = 0; k < m.nodes.size(); ++k)
      for (const int c : m.nodes[k].children)
        if (c == node) return static_cast<int>(k);
    return -1;
  };
  for (const std::string side : {"Left", "Right"}) {
    for (const char* part : {"UpLeg", "Leg", "Foot", "ToeBase", "Shoulder", "Arm", "ForeArm",
                             "Hand", "UpLegTwist", "ForeArmTwist"})
      CHECK(joint.count("mixamorig:" + side + part) == 1);
    CHECK(parent_of(joint["mixamorig:" + side + "UpLegTwist"]) ==
          joint["mixamorig:" + side + "UpLeg"]);
    for (const char* finger : {"Thumb", "Index", "Middle", "Ring", "Pinky"}) {
      int above = joint["mixamorig:" + side + "Hand"];
      for (int k = 1; k <= 3; ++k) {
        const std::string name = "mixamorig:" + side + "Hand" + finger + std::to_string(k);
        INFO(name);
        REQUIRE(joint.count(name) == 1);
        CHECK(parent_of(joint[name]) == above);
        above = joint[name];
      }
    }
  }
  for (const char* part : {"Hips", "Spine", "Spine1", "Spine2", "Neck", "Head"})
    CHECK(joint.count(std::string("mixamorig:") + part) == 1);
}

TEST_CASE("centimetres.glb is its twin in centimetres under a 0.01 armature", "[wild]") {
  const tinygltf::Model m = Load("centimetres"), twin = Load("tpose_metres");
  REQUIRE(m.animations.size() == 2);
  REQUIRE(twin.animations.size() == 2);
  const int armature = NodeNamed(m, "Armature");
  const tinygltf::Node& a = m.nodes[static_cast<std::size_t>(armature)];
  REQUIRE(a.scale.size() == 3);
  for (const double s : a.scale) CHECK(s == Approx(0.01));
  const tinygltf::Skin& skin = m.skins.at(0);
  CHECK(std::find(a.children.begin(), a.children.end(), skin.joints[0]) != a.children.end());
  const auto& t = m.nodes[static_cast<std::size_t>(skin.joints[0])].translation;
  CHECK(glm::length(glm::dvec3(t[0], t[1], t[2])) > 50.0);  // the hips, about a metre up
  // The same skeleton in the world, at rest and in every key of both clips.
  const std::vector<glm::dmat4> bind = BindPose(m), twin_bind = BindPose(twin);
  REQUIRE(bind.size() == twin_bind.size());
  for (std::size_t j = 0; j < bind.size(); ++j)
    CHECK(glm::length(Position(bind[j]) - Position(twin_bind[j])) < 1e-5);
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t key = 0; key < Keys(m, m.animations[k]); key += 7) {
      const std::vector<glm::dmat4> w = World(m, PoseAt(m, m.animations[k], key));
      const std::vector<glm::dmat4> tw = World(twin, PoseAt(twin, twin.animations[k], key));
      for (std::size_t j = 0; j < skin.joints.size(); ++j)
        CHECK(glm::length(Position(w[static_cast<std::size_t>(skin.joints[j])]) -
                          Position(tw[static_cast<std::size_t>(twin.skins[0].joints[j])])) < 1e-4);
    }
}

TEST_CASE("crouch_rest.glb's nodes stand in a crouch, its skin and clips in the T-pose", "[wild]") {
  const tinygltf::Model m = Load("crouch_rest"), twin = Load("tpose_metres");
  const std::vector<float> ibm = Floats(m, m.skins[0].inverseBindMatrices);
  CHECK(ibm == Floats(twin, twin.skins[0].inverseBindMatrices));
  const std::vector<glm::dmat4> bind = BindPose(m), rest = World(m, NodePose(m));
  const std::vector<glm::dmat4> twin_rest = World(twin, NodePose(twin));
  const auto at = [&](const std::vector<glm::dmat4>& w, const std::string& name) {
    return Position(w[static_cast<std::size_t>(NodeNamed(m, name))]);
  };
  // The twin's nodes stand in its bind pose; these do not.
  double moved = 0.0;
  for (std::size_t j = 0; j < bind.size(); ++j) {
    const auto node = static_cast<std::size_t>(m.skins[0].joints[j]);
    CHECK(glm::length(Position(twin_rest[node]) - Position(bind[j])) < 1e-5);
    moved = std::max(moved, glm::length(Position(rest[node]) - Position(bind[j])));
  }
  CHECK(moved > 0.2);
  const std::vector<glm::dmat4> bound = BindByNode(m);
  const glm::dvec3 hips = at(rest, "Hips"), knee = at(rest, "LeftLeg");
  CHECK(at(bound, "Hips").y - hips.y > 0.3);                                 // lowered
  CHECK(knee.z - hips.z > 0.3);                                              // thighs forward
  CHECK(std::abs(at(rest, "LeftFoot").y - at(bound, "LeftFoot").y) < 1e-3);  // on the floor
  // The clips are the twin's, key for key.
  REQUIRE(m.animations.size() == 2);
  REQUIRE(twin.animations.size() == 2);
  for (std::size_t k = 0; k < m.animations.size(); ++k)
    for (std::size_t c = 0; c < m.animations[k].channels.size(); ++c)
      CHECK(Floats(m, m.animations[k].samplers[c].output) ==
            Floats(twin, twin.animations[k].samplers[c].output));
}

TEST_CASE("unnamed.glb names no node and no animation", "[wild]") {
  const tinygltf::Model m = Load("unnamed"), twin = Load("tpose_metres");
  CHECK(m.nodes.size() == twin.nodes.size());
  for (const tinygltf::Node& n : m.nodes) CHECK(n.name.empty());
  REQUIRE(m.animations.size() == 2);
  for (const tinygltf::Animation& a : m.animations) CHECK(a.name.empty());
  CHECK(twin.animations[0].name == "walk");
  CHECK(twin.animations[1].name == "run");
  // Its role map names the joints as crowdik names a node without a name, "node N", each the
  // twin's joint of that role.
  std::ifstream in(kDir + "/unnamed.roles.json");
  REQUIRE(in);
  const json roles = json::parse(in);
  REQUIRE(roles["root"] == "node " + std::to_string(m.skins[0].joints[0]));
  std::size_t named = 0;
  for (const json& chain : roles["chains"])
    for (const json& joint : chain["joints"]) {
      const std::string text = joint.get<std::string>();
      REQUIRE(text.rfind("node ", 0) == 0);
      const std::size_t k = std::stoul(text.substr(5));
      REQUIRE(k < twin.nodes.size());
      CHECK(std::find(m.skins[0].joints.begin(), m.skins[0].joints.end(), static_cast<int>(k)) !=
            m.skins[0].joints.end());
      if (chain["name"] == "leg_l") CHECK(twin.nodes[k].name.rfind("Left", 0) == 0);
      ++named;
    }
  CHECK(named == 4 + 4 + 5 + 3 + 3);
}

namespace {

// Each joint's local rotation at a clip's last key against its first, degrees, by name.
std::map<std::string, double> LoopErrors(const tinygltf::Model& m, const tinygltf::Animation& a) {
  const std::vector<Trs> first = PoseAt(m, a, 0), last = PoseAt(m, a, Keys(m, a) - 1);
  std::map<std::string, double> out;
  for (const int j : m.skins[0].joints) {
    const auto k = static_cast<std::size_t>(j);
    out[m.nodes[k].name] = AngleDegrees(first[k].r, last[k].r);
  }
  return out;
}

}  // namespace

TEST_CASE("arm_loop.glb's run ends its left arm 20 degrees off, its feet and pelvis loop",
          "[wild]") {
  const tinygltf::Model m = Load("arm_loop"), twin = Load("tpose_metres");
  REQUIRE(m.animations.size() == 2);
  REQUIRE(twin.animations.size() == 2);
  const std::map<std::string, double> run = LoopErrors(m, m.animations.at(1));
  CHECK(m.animations[1].name == "run");
  CHECK(run.at("LeftArm") == Approx(20.0).margin(0.5));
  for (const auto& [joint, degrees] : run) {
    INFO(joint << " " << degrees);
    if (joint != "LeftArm") CHECK(degrees < 1.0);
  }
  // The walk, and the twin's run, loop everywhere.
  for (const auto& errors : {LoopErrors(m, m.animations[0]), LoopErrors(twin, twin.animations[1])})
    for (const auto& [joint, degrees] : errors) {
      INFO(joint << " " << degrees);
      CHECK(degrees < 1.0);
    }
}

TEST_CASE("draco.glb declares Draco compression on its mesh; its skeleton is plain", "[wild]") {
  const Glb glb = ReadGlb("draco");
  const json& g = glb.gltf;
  const std::string draco = "KHR_draco_mesh_compression";
  CHECK(g["extensionsUsed"] == json::array({draco}));
  CHECK(g["extensionsRequired"] == json::array({draco}));
  const json& p = g["meshes"].at(0)["primitives"].at(0);
  const json& e = p["extensions"].at(draco);
  CHECK(e["bufferView"].get<std::size_t>() < g["bufferViews"].size());
  for (const char* attribute : {"POSITION", "JOINTS_0", "WEIGHTS_0"}) {
    CHECK(e["attributes"][attribute].is_number_integer());
    CHECK(!g["accessors"].at(p["attributes"][attribute].get<std::size_t>()).contains("bufferView"));
  }
  CHECK(!g["accessors"].at(p["indices"].get<std::size_t>()).contains("bufferView"));
  CHECK(!ReadGlb("tpose_metres").gltf.contains("extensionsRequired"));
  // Without its mesh, the twin's skeleton and clips.
  const tinygltf::Model m = Load("draco"), twin = Load("tpose_metres");
  REQUIRE(m.animations.size() == 2);
  REQUIRE(twin.animations.size() == 2);
  CHECK(Floats(m, m.skins[0].inverseBindMatrices) ==
        Floats(twin, twin.skins[0].inverseBindMatrices));
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t c = 0; c < m.animations[k].channels.size(); ++c)
      CHECK(Floats(m, m.animations[k].samplers[c].output) ==
            Floats(twin, twin.animations[k].samplers[c].output));
}

namespace {

// The ankles' world positions at each key of a clip of the twin.
std::vector<std::vector<glm::dvec3>> Ankles(const tinygltf::Model& m,
                                            const tinygltf::Animation& a) {
  std::vector<std::vector<glm::dvec3>> out(2);
  const int left = NodeNamed(m, "LeftFoot"), right = NodeNamed(m, "RightFoot");
  for (std::size_t key = 0; key < Keys(m, a); ++key) {
    const std::vector<glm::dmat4> w = World(m, PoseAt(m, a, key));
    out[0].push_back(Position(w[static_cast<std::size_t>(left)]));
    out[1].push_back(Position(w[static_cast<std::size_t>(right)]));
  }
  return out;
}

}  // namespace

TEST_CASE("The in-place walk plants each foot for 60 % of its cycle, sliding back at its speed",
          "[wild]") {
  const tinygltf::Model m = Load("tpose_metres");
  const json t = Truth("tpose_metres");
  const std::string motion = GENERATE("walk", "run");
  INFO(motion);
  const std::size_t k = motion == "walk" ? 0 : 1;
  const tinygltf::Animation& a = m.animations.at(k);
  REQUIRE(a.name == motion);
  const double speed = t["animations"][k]["speed_m_s"].get<double>();
  const std::vector<std::vector<glm::dvec3>> ankles = Ankles(m, a);
  const std::size_t keys = ankles[0].size();
  std::vector<std::vector<char>> planted(2, std::vector<char>(keys, 0));
  for (std::size_t side = 0; side < 2; ++side) {
    double floor = 1e30;
    for (const glm::dvec3& p : ankles[side]) floor = std::min(floor, p.y);
    std::size_t count = 0, slides = 0;
    for (std::size_t key = 0; key + 1 < keys; ++key) {  // the last key is the first again
      planted[side][key] = ankles[side][key].y < floor + 0.003;
      count += planted[side][key];
    }
    const double fraction = static_cast<double>(count) / static_cast<double>(keys - 1);
    INFO("side " << side << " planted " << fraction);
    CHECK(fraction == Approx(motion == "walk" ? 0.6 : 0.3).margin(0.05));
    for (std::size_t key = 0; key + 2 < keys; ++key)
      if (planted[side][key] && planted[side][key + 1]) {
        const glm::dvec3 v = (ankles[side][key + 1] - ankles[side][key]) * 60.0;
        CHECK(v.z == Approx(-speed).epsilon(0.05));  // backward at the clip's speed
        CHECK(std::abs(v.x) < 0.05 * speed);
        ++slides;
      }
    CHECK(slides > 5);
  }
  // The walk has double support, the run a flight; the loop closes (the root drifts 1 mm).
  std::size_t both = 0, none = 0;
  for (std::size_t key = 0; key + 1 < keys; ++key) {
    both += planted[0][key] && planted[1][key];
    none += !planted[0][key] && !planted[1][key];
  }
  CHECK((motion == "walk" ? both : none) > 0);
  CHECK((motion == "walk" ? none : both) == 0);
  for (std::size_t side = 0; side < 2; ++side)
    CHECK(glm::length(ankles[side].back() - ankles[side].front()) < 0.002);
}
