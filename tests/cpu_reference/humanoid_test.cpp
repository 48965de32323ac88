// Tests of the humanoid part of the CPU reference: the rig loader (LoadRig and its messages),
// terrain sampling (TerrainHeight, TerrainNormal, Terrain::Validate) and the edge cases of
// crowdik::cpu::SolveHumanoids on the default rig. Expected values are computed here with GLM
// and double-precision arithmetic, independently of the solver's helpers; the bad rigs are the
// default rig's JSON (cpu_reference/rigs/humanoid.json) edited with nlohmann::json.
#include <crowdik/crowd.h>
#include <crowdik/humanoid.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <catch2/catch.hpp>

#include "../test_support.h"
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace crowdik::test;

namespace {

using namespace crowdik;
using nlohmann::json;

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// ---- Rig JSON ---------------------------------------------------------------------------------

std::string DefaultRigText() {
  const std::filesystem::path path =
      std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "cpu_reference" / "rigs" /
      "humanoid.json";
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

// ---- Solving ----------------------------------------------------------------------------------

struct Frame {
  std::vector<Humanoid> humanoids;
  std::vector<glm::quat> locals;
  std::vector<HumanoidTarget> targets;
  std::vector<GroundState> states;
};

struct Solved {
  std::vector<JointPose> poses;
  std::vector<ChainStatus> chains;
  std::vector<HumanoidStatus> statuses;
};

// A rig with the terrain's grid applied, as a batch needs it.
Rig RigFor(const Terrain& terrain, const Rig& base = DefaultHumanoidRig()) {
  Rig rig = base;
  terrain.Apply(rig.info);
  return rig;
}

Frame Animate(const Rig& rig, const Terrain& terrain, const std::vector<Walker>& walkers,
              float time, float dt) {
  Frame f;
  AnimateCrowd(rig, terrain, walkers, time, dt, f.humanoids, f.locals, f.targets);
  f.states.assign(walkers.size(), GroundState{});
  return f;
}

Solved Solve(const Rig& rig, const Terrain& terrain, const Frame& f, unsigned threads = 1) {
  const std::size_t n = f.humanoids.size();
  Solved s{std::vector<JointPose>(n * rig.joints.size()),
           std::vector<ChainStatus>(n * rig.chains.size()), std::vector<HumanoidStatus>(n)};
  const HumanoidBatch batch{&rig, &terrain, f.humanoids, f.locals, f.targets, f.states};
  const Error error = cpu::SolveHumanoids(batch, {s.poses, s.chains, s.statuses}, threads);
  INFO(error.message);
  REQUIRE_FALSE(error);
  return s;
}

Walker StandingWalker(glm::vec2 start, float scale = 1.0f) {
  Walker w;
  w.start_xz = start;
  w.heading = 0.0f;
  w.phase = 0.0f;  // time 0: double support, both ankle targets on the floor (no lift)
  w.speed = 1.0f;
  w.stride = 1.25f;
  w.step_height = 0.12f;
  w.scale = scale;
  return w;
}

std::uint32_t JointId(const char* name) {
  const int j = DefaultHumanoidRig().JointIndex(name);
  REQUIRE(j >= 0);
  return static_cast<std::uint32_t>(j);
}
std::uint32_t ChainOf(const char* name) {
  const int c = DefaultHumanoidRig().ChainIndex(name);
  REQUIRE(c >= 0);
  return static_cast<std::uint32_t>(c);
}

const JointPose& PoseOf(const Solved& s, std::size_t humanoid, std::uint32_t joint) {
  return s.poses[humanoid * DefaultHumanoidRig().joints.size() + joint];
}

template <class T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}



// Independent bilinear height of a terrain, in double: (x, z) clamped to the grid.
double ReferenceHeight(const Terrain& t, double x, double z) {
  const double max_x = t.samples_x - 1.0, max_z = t.samples_z - 1.0;
  const double gx = std::clamp((x - t.origin_ws.x) / t.cell, 0.0, max_x);
  const double gz = std::clamp((z - t.origin_ws.z) / t.cell, 0.0, max_z);
  const double ix = std::min(std::floor(gx), max_x - 1.0), iz = std::min(std::floor(gz), max_z - 1.0);
  const double fx = gx - ix, fz = gz - iz;
  const auto h = [&](double sx, double sz) {
    return static_cast<double>(
        t.heights[static_cast<std::size_t>(sz) * t.samples_x + static_cast<std::size_t>(sx)]);
  };
  const double h0 = h(ix, iz) * (1 - fx) + h(ix + 1, iz) * fx;
  const double h1 = h(ix, iz + 1) * (1 - fx) + h(ix + 1, iz + 1) * fx;
  return t.origin_ws.y + h0 * (1 - fz) + h1 * fz;
}

float Ground(const Rig& rig, const Terrain& t, glm::vec3 p) {
  bool outside = false;
  return TerrainHeight(rig.info, t.heights, p.x, p.z, outside);
}

// The sole points (heel, toe) of leg chain c under the output foot pose.
void SolePoints(const Rig& rig, const Solved& s, std::size_t h, std::uint32_t c, float scale,
                glm::vec3& heel, glm::vec3& toe) {
  const RigChain& chain = rig.chains[c];
  const JointPose& foot = s.poses[h * rig.joints.size() + chain.joint[chain.effector]];
  heel = foot.position_ws + foot.rotation_ws * (chain.heel_ls * scale);
  toe = foot.position_ws + foot.rotation_ws * (chain.toe_ls * scale);
}

// Lowest clearance of the two sole points of leg chain c above the ground under each.
float SoleClearance(const Rig& rig, const Terrain& t, const Solved& s, std::size_t h,
                    std::uint32_t c, float scale) {
  glm::vec3 heel, toe;
  SolePoints(rig, s, h, c, scale, heel, toe);
  return std::min(heel.y - Ground(rig, t, heel), toe.y - Ground(rig, t, toe));
}

// The knee's offset from the hip-ankle line of leg chain c.
glm::vec3 KneeOffset(const Rig& rig, const Solved& s, std::size_t h, std::uint32_t c) {
  const RigChain& chain = rig.chains[c];
  const glm::vec3 hip = s.poses[h * rig.joints.size() + chain.joint[0]].position_ws;
  const glm::vec3 knee = s.poses[h * rig.joints.size() + chain.joint[1]].position_ws;
  const glm::vec3 ankle = s.poses[h * rig.joints.size() + chain.joint[chain.effector]].position_ws;
  const glm::vec3 u = glm::normalize(ankle - hip);
  const glm::vec3 k = knee - hip;
  return k - u * glm::dot(k, u);
}

// A terrain whose heights in the box |x - cx| <= hx, |z - cz| <= hz are set to `height`.
Terrain WithBox(Terrain t, float cx, float cz, float hx, float hz, float height) {
  for (std::uint32_t iz = 0; iz < t.samples_z; ++iz)
    for (std::uint32_t ix = 0; ix < t.samples_x; ++ix) {
      const float x = t.origin_ws.x + static_cast<float>(ix) * t.cell;
      const float z = t.origin_ws.z + static_cast<float>(iz) * t.cell;
      if (std::abs(x - cx) <= hx && std::abs(z - cz) <= hz)
        t.heights[std::size_t{iz} * t.samples_x + ix] = height;
    }
  return t;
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
  CHECK(std::memcmp(loaded.chains.data(), rig.chains.data(), rig.chains.size() * sizeof(RigChain)) == 0);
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
    for (const json& bad : {json(4294967296ull), json(1e19), json(2.9), json(-1), json(1025), json("8")}) {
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
  SECTION("a document nested a million levels deep") {
    std::string text = doc.dump();
    text.insert(text.size() - 1, ",\"deep\":" + std::string(1000000, '[') + std::string(1000000, ']'));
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

TEST_CASE("A rig edited through the API is checked on every solve, the field named", "[humanoid][rig]") {
  // Rig's fields are public: each edit below would reach an index out of range or a silently
  // wrong solve if the solvers trusted the struct.
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Frame f = Animate(RigFor(flat), flat, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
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
      {"a NaN max_offset_speed", [](Rig& r) { r.info.max_offset_speed = kNaN; }, "max_offset_speed"},
      {"soft_reach 2", [](Rig& r) { r.info.soft_reach = 2.0f; }, "soft_reach"},
      {"a NaN offset", [](Rig& r) { r.joints[3].offset_ls.y = kNaN; }, "joint 'chest'"},
  };
  for (const Edit& edit : edits) {
    INFO(edit.name);
    Rig rig = RigFor(flat);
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
  CHECK_FALSE(ValidateRig(RigFor(flat)));
}

// ---- Terrain ----------------------------------------------------------------------------------

TEST_CASE("TerrainHeight is bilinear in the grid", "[humanoid][terrain]") {
  std::mt19937 rng(20260101);
  std::uniform_real_distribution<float> height(-0.7f, 1.3f);
  Terrain t;
  t.origin_ws = glm::vec3(1.25f, 0.5f, -0.75f);
  t.cell = 0.37f;
  t.samples_x = 7;
  t.samples_z = 5;
  t.heights.resize(35);
  for (float& h : t.heights) h = height(rng);
  REQUIRE_FALSE(t.Validate());
  RigInfo info{};
  t.Apply(info);
  std::uniform_real_distribution<float> x(t.origin_ws.x, t.origin_ws.x + 6 * t.cell);
  std::uniform_real_distribution<float> z(t.origin_ws.z, t.origin_ws.z + 4 * t.cell);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const float px = x(rng), pz = z(rng);
    bool outside = true;
    const float got = TerrainHeight(info, t.heights, px, pz, outside);
    CHECK_FALSE(outside);
    worst = std::max(worst, std::abs(got - ReferenceHeight(t, px, pz)));
  }
  // At the samples themselves: the sample plus origin.y.
  for (std::uint32_t iz = 0; iz < t.samples_z; ++iz)
    for (std::uint32_t ix = 0; ix < t.samples_x; ++ix) {
      bool outside = true;
      const float got = TerrainHeight(info, t.heights, t.origin_ws.x + static_cast<float>(ix) * t.cell,
                                      t.origin_ws.z + static_cast<float>(iz) * t.cell, outside);
      CHECK(got == Approx(t.origin_ws.y + t.heights[iz * 7u + ix]).margin(1e-5));
    }
  std::printf("terrain bilinear: largest difference from a double bilinear %.3g m over 2000 points\n",
              worst);
  CHECK(worst <= 1e-5);
}

TEST_CASE("A plane tilted along x samples as the analytic plane, with its normal",
          "[humanoid][terrain]") {
  const float angle = GENERATE(5.0f, 12.0f, 30.0f, 44.0f);
  const double a = angle * std::numbers::pi / 180.0;
  // A slope from x = 0 with a 10 cm cell: heights stay small enough for float differences.
  const Terrain t = SlopeTerrain(4.0f, 2.0f, 0.1f, 0.0f, angle);
  RigInfo info{};
  t.Apply(info);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(0.0f, 4.0f), z(-1.0f, 1.0f);
  double worst_height = 0.0, worst_normal = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const float px = x(rng), pz = z(rng);
    bool outside = true;
    const float h = TerrainHeight(info, t.heights, px, pz, outside);
    CHECK_FALSE(outside);
    worst_height = std::max(worst_height, std::abs(h - px * std::tan(a)));
    const glm::vec3 n = TerrainNormal(info, t.heights, px, pz);
    worst_normal = std::max({worst_normal, std::abs(n.x + std::sin(a)), std::abs(n.y - std::cos(a)),
                             std::abs(static_cast<double>(n.z))});
  }
  std::printf("slope %.0f deg: largest height error %.3g m, normal component error %.3g\n",
              static_cast<double>(angle), worst_height, worst_normal);
  CHECK(worst_height <= 1e-5);
  CHECK(worst_normal <= 1e-5);
}

TEST_CASE("Points outside the grid are flagged and take the edge height", "[humanoid][terrain]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> height(0.0f, 1.0f);
  Terrain t;
  t.origin_ws = glm::vec3(-1.0f, 0.25f, 2.0f);
  t.cell = 0.5f;
  t.samples_x = 4;
  t.samples_z = 3;
  t.heights.resize(12);
  for (float& h : t.heights) h = height(rng);
  RigInfo info{};
  t.Apply(info);
  const float x0 = -1.0f, x1 = 0.5f, z0 = 2.0f, z1 = 3.0f;  // the grid's extent
  std::uniform_real_distribution<float> inside_x(x0, x1), inside_z(z0, z1);
  std::uniform_real_distribution<float> far(0.01f, 50.0f);
  for (int k = 0; k < 400; ++k) {
    float px = inside_x(rng), pz = inside_z(rng);
    switch (k % 4) {
      case 0: px = x0 - far(rng); break;
      case 1: px = x1 + far(rng); break;
      case 2: pz = z0 - far(rng); break;
      default: pz = z1 + far(rng); break;
    }
    if (k % 8 >= 4) pz = (k % 2) ? z0 - far(rng) : z1 + far(rng);  // corners too
    bool outside = false;
    const float h = TerrainHeight(info, t.heights, px, pz, outside);
    CHECK(outside);
    const double edge = ReferenceHeight(t, std::clamp(px, x0, x1), std::clamp(pz, z0, z1));
    CHECK(h == Approx(edge).margin(1e-5));
    CHECK(Finite(TerrainNormal(info, t.heights, px, pz)));
  }
  bool outside = true;
  TerrainHeight(info, t.heights, x1, z1, outside);  // the far corner is still inside
  CHECK_FALSE(outside);
}

TEST_CASE("A terrain of one cell (2 x 2 samples) is bilinear", "[humanoid][terrain]") {
  Terrain t;
  t.origin_ws = glm::vec3(0.0f, -0.5f, 0.0f);
  t.cell = 2.0f;
  t.heights = {0.0f, 1.0f, 2.0f, 4.0f};
  REQUIRE_FALSE(t.Validate());
  RigInfo info{};
  t.Apply(info);
  bool outside = true;
  CHECK(TerrainHeight(info, t.heights, 1.0f, 1.0f, outside) == Approx(-0.5 + 7.0 / 4.0).margin(1e-6));
  CHECK_FALSE(outside);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  for (int k = 0; k < 200; ++k) {
    const float x = u(rng), z = u(rng);
    CHECK(TerrainHeight(info, t.heights, x, z, outside) == Approx(ReferenceHeight(t, x, z)).margin(1e-5));
    // d/dx of the bilinear (h10 - h00)(1 - fz) + (h11 - h01) fz over the cell.
    const double fz = z / 2.0, fx = x / 2.0;
    const double dhdx = ((1.0 - 0.0) * (1 - fz) + (4.0 - 2.0) * fz) / 2.0;
    const double dhdz = ((2.0 - 0.0) * (1 - fx) + (4.0 - 1.0) * fx) / 2.0;
    const double l = std::sqrt(dhdx * dhdx + 1 + dhdz * dhdz);
    const glm::vec3 n = TerrainNormal(info, t.heights, x, z);
    CHECK(n.x == Approx(-dhdx / l).margin(1e-5));
    CHECK(n.y == Approx(1 / l).margin(1e-5));
    CHECK(n.z == Approx(-dhdz / l).margin(1e-5));
  }
}

TEST_CASE("Terrain::Validate rejects wrong sizes, non-finite values and coordinates out of range", "[humanoid][terrain]") {
  Terrain good = PlaneTerrain(1.0f, 1.0f, 0.25f);
  REQUIRE_FALSE(good.Validate());
  SECTION("one sample along x") {
    Terrain t = good;
    t.samples_x = 1;
    t.heights.resize(t.samples_z);
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
  }
  SECTION("heights of the wrong size") {
    Terrain t = good;
    t.heights.pop_back();
    CHECK_THAT(t.Validate().message, Catch::Contains(std::to_string(t.heights.size())));
  }
  SECTION("a NaN height") {
    Terrain t = good;
    t.heights[7] = kNaN;
    CHECK_THAT(t.Validate().message, Catch::Contains("7"));
  }
  SECTION("an infinite height") {
    Terrain t = good;
    t.heights[3] = std::numeric_limits<float>::infinity();
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
  }
  SECTION("a zero or NaN cell, a NaN origin") {
    Terrain t = good;
    t.cell = 0.0f;
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
    t.cell = kNaN;
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
    t = good;
    t.origin_ws.y = kNaN;
    CHECK(t.Validate().code == ErrorCode::kInvalidInput);
  }
  SECTION("an origin or a far corner beyond 1e9 m") {
    Terrain t = good;
    t.origin_ws.y = -1e30f;
    CHECK_THAT(t.Validate().message, Catch::Contains("origin"));
    t = good;
    t.origin_ws.x = 1e9f;  // on the range, the grid's far edge 1 m past it
    CHECK_THAT(t.Validate().message, Catch::Contains("extent"));
  }
  SECTION("SolveHumanoids refuses a batch on a bad terrain, solving nothing") {
    Terrain t = good;
    const Rig rig = RigFor(t);
    Frame f = Animate(rig, t, {StandingWalker({0.5f, 0.0f})}, 0.0f, 0.0f);
    t.heights[0] = kNaN;
    std::vector<JointPose> poses(rig.joints.size(), JointPose{glm::vec3(7.0f), glm::quat(1, 0, 0, 0)});
    std::vector<ChainStatus> chains(rig.chains.size());
    std::vector<HumanoidStatus> statuses(1);
    const HumanoidBatch batch{&rig, &t, f.humanoids, f.locals, f.targets, f.states};
    CHECK(cpu::SolveHumanoids(batch, {poses, chains, statuses}).code == ErrorCode::kInvalidInput);
    CHECK(poses[3].position_ws == glm::vec3(7.0f));
  }
}

// ---- SolveHumanoids edge cases ----------------------------------------------------------------

TEST_CASE("A platform under one foot folds that leg, knee forward, up to max_step",
          "[humanoid][grounding]") {
  const Rig& base = DefaultHumanoidRig();
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.01f);
  const Walker walker = StandingWalker({1.5f, 0.0f});
  const Frame f = Animate(RigFor(flat), flat, {walker}, 0.0f, 0.0f);
  const std::uint32_t leg_l = ChainOf("leg_l"), leg_r = ChainOf("leg_r");
  const HumanoidTarget target = f.targets[leg_l];
  REQUIRE(target.position_ws.y == Approx(0.08).margin(1e-6));  // planted: no lift at time 0
  const float max_step = base.info.max_step * walker.scale;
  const float platform = GENERATE(0.15f, 0.3f, 0.44f, 0.6f);
  const Terrain t = WithBox(flat, target.position_ws.x, target.position_ws.z, 0.3f, 0.06f, platform);
  const Rig rig = RigFor(t);
  const Solved s = Solve(rig, t, f);
  const HumanoidStatus& status = s.statuses[0];
  const float offset = status.state.foot_offset[leg_l];
  const glm::vec3 knee_offset = KneeOffset(rig, s, 0, leg_l);
  const glm::vec3 ankle = PoseOf(s, 0, JointId("foot_l")).position_ws;
  const float clearance = SoleClearance(rig, t, s, 0, leg_l, walker.scale);
  std::printf(
      "platform %.2f m: foot offset %.6f m, knee %.4f m ahead of the hip-ankle line, sole "
      "clearance %.6f m, flags %u, leg flags %u\n",
      static_cast<double>(platform), static_cast<double>(offset),
      static_cast<double>(knee_offset.x), static_cast<double>(clearance), status.flags,
      s.chains[leg_l].flags);
  CHECK(knee_offset.x > 0.02f);  // forward is +x for heading 0
  CHECK(std::abs(knee_offset.z) < 0.2f * knee_offset.x);
  const glm::vec3 leg_target = target.position_ws + glm::vec3(0.0f, offset, 0.0f);
  const float gap = glm::length(ankle - leg_target);
  // The chain status tells the truth about the gap, whether the leg reached or not.
  CHECK(s.chains[leg_l].distance == Approx(gap).margin(1e-5));
  CHECK(status.state.pelvis_offset == 0.0f);  // the other foot is on the animation's floor
  CHECK(SoleClearance(rig, t, s, 0, leg_r, walker.scale) == Approx(0.0).margin(1e-3));
  // The leg's thigh cone (100 degrees from down) lets the folded leg lift the ankle about 0.43 m
  // above its animated target at this hip height: below that the foot stands on the platform.
  const bool within_thigh_cone = platform <= 0.35f;
  if (within_thigh_cone) {
    CHECK((s.chains[leg_l].flags & CROWDIK_STATUS_REACHED) != 0);
    CHECK(gap <= base.chains[leg_l].tolerance * walker.scale * 1.001f);
  } else {
    // The thigh is held by its cone: flagged LIMITED, the ankle short of its target.
    CHECK((s.chains[leg_l].flags & CROWDIK_STATUS_LIMITED) != 0);
  }
  if (platform <= max_step) {
    CHECK((status.flags & CROWDIK_HUMANOID_STEP_TOO_HIGH) == 0);
    CHECK(offset == Approx(platform).margin(1e-4));
    CHECK(clearance == Approx(0.0).margin(within_thigh_cone ? 1e-3 : gap + 1e-3));
  } else {
    // Documented (humanoid.h): a foot climbs at most max_step; the step is flagged, the foot
    // stays inside the platform.
    CHECK((status.flags & CROWDIK_HUMANOID_STEP_TOO_HIGH) != 0);
    CHECK(offset == max_step);
    CHECK(clearance == Approx(max_step - platform).margin(gap + 1e-3));
    CHECK(clearance < 0.0f);
  }
  CHECK((status.flags & CROWDIK_HUMANOID_OFF_TERRAIN) == 0);
}

TEST_CASE("Each foot's floor says where its animation has the ground: a lifted foot keeps its lift above it",
          "[humanoid][grounding]") {
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.01f);
  const Walker walker = StandingWalker({1.5f, 0.0f});
  Frame f = Animate(RigFor(flat), flat, {walker}, 0.0f, 0.0f);
  const char* side = GENERATE("leg_l", "leg_r");
  const std::uint32_t leg = ChainOf(side), other = 1u - leg;
  const float box = 0.15f, lift = 0.05f;
  glm::vec3& target = f.targets[leg].position_ws;
  const Terrain t = WithBox(flat, target.x + 0.06f, target.z, 0.3f, 0.06f, box);
  const Rig rig = RigFor(t);
  REQUIRE(f.humanoids[0].floor_y[leg] == 0.0f);
  target.y += lift;  // the animation lifts the foot 5 cm above its floor
  // A walk made on flat ground: grounding carries the lift onto the box.
  const Solved on_flat = Solve(rig, t, f);
  // An animation that already has the box under this foot: its floor there is the box's top,
  // so grounding adds nothing and the foot stays where the animation holds it.
  f.humanoids[0].floor_y[leg] = box;
  target.y += box;
  const Solved knows_box = Solve(rig, t, f);
  const glm::vec3 ankle = PoseOf(knows_box, 0, rig.chains[leg].joint[rig.chains[leg].effector]).position_ws;
  std::printf("%s lifted over a %.2f m box: offset %.6f m with the flat floor, %.6f m with the "
              "box as its floor, ankle %.6f m from its target, sole %.6f m above the box\n",
              side, static_cast<double>(box),
              static_cast<double>(on_flat.statuses[0].state.foot_offset[leg]),
              static_cast<double>(knows_box.statuses[0].state.foot_offset[leg]),
              static_cast<double>(glm::length(ankle - target)),
              static_cast<double>(SoleClearance(rig, t, knows_box, 0, leg, walker.scale)));
  CHECK(on_flat.statuses[0].state.foot_offset[leg] == Approx(box).margin(1e-5));
  CHECK(knows_box.statuses[0].state.foot_offset[leg] == Approx(0.0).margin(1e-5));
  CHECK(glm::length(ankle - target) <= rig.chains[leg].tolerance * 1.001f);
  CHECK(SoleClearance(rig, t, on_flat, 0, leg, walker.scale) == Approx(lift).margin(1e-3));
  CHECK(SoleClearance(rig, t, knows_box, 0, leg, walker.scale) == Approx(lift).margin(1e-3));
  // The other foot, planted on its own (flat) floor, is not moved; neither moves the pelvis.
  for (const Solved* s : {&on_flat, &knows_box}) {
    CHECK(s->statuses[0].state.foot_offset[other] == Approx(0.0).margin(1e-6));
    CHECK(SoleClearance(rig, t, *s, 0, other, walker.scale) == Approx(0.0).margin(1e-3));
    CHECK(s->statuses[0].state.pelvis_offset == Approx(0.0).margin(1e-6));
  }
}

TEST_CASE("A lifted foot tilts to the ground less the higher it is, not at all from tilt_fade_height",
          "[humanoid][grounding]") {
  constexpr float kSlope = 20.0f;
  const Terrain t = SlopeTerrain(4.0f, 2.0f, 0.01f, 0.0f, kSlope);
  // The rule at a fade height of 5 cm: lifts up to twice that, which a standing leg reaches.
  Rig rig = RigFor(t);
  rig.info.tilt_fade_height = 0.05f;
  const float fade = rig.info.tilt_fade_height;
  const float lift = GENERATE_COPY(0.0f, 0.25f * fade, 0.5f * fade, fade, 2.0f * fade);
  // Animated on a level floor at the slope's height under the walker, so that both feet are
  // planted at lift 0: the left one is then lifted.
  const Terrain level = PlaneTerrain(4.0f, 2.0f, 0.01f, 1.5f * std::tan(kSlope * kDegree));
  Frame f = Animate(RigFor(level), level, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  const std::uint32_t leg_l = ChainOf("leg_l");
  f.targets[leg_l].position_ws.y += lift;
  const Solved s = Solve(rig, t, f);
  const glm::quat foot = PoseOf(s, 0, JointId("foot_l")).rotation_ws;
  const double tilt = std::acos(std::clamp(static_cast<double>((foot * glm::vec3(0, 1, 0)).y), -1.0, 1.0)) / kDegree;
  // The normal blended toward up by (1 - lift / fade), in double.
  const double w = std::max(1.0 - static_cast<double>(lift) / static_cast<double>(fade), 0.0);
  const double slope = static_cast<double>(kSlope) * std::numbers::pi / 180.0;
  const double expected = std::atan2(w * std::sin(slope), 1.0 + w * (std::cos(slope) - 1.0)) * 180.0 / std::numbers::pi;
  std::printf("foot lifted %.4f m on a %.0f degree slope: sole tilt %.4f deg, expected %.4f deg\n",
              static_cast<double>(lift), static_cast<double>(kSlope), tilt, expected);
  CHECK(tilt == Approx(expected).margin(0.01));
  CHECK(SoleClearance(rig, t, s, 0, leg_l, 1.0f) == Approx(lift).margin(1e-3));
}

TEST_CASE("A step down deeper than the leg: the leg stretches, softened and flagged, the pelvis drops at most max_pelvis_drop",
          "[humanoid][grounding]") {
  const Rig& base = DefaultHumanoidRig();
  const Terrain flat = PlaneTerrain(4.0f, 2.0f, 0.01f);
  const float scale = GENERATE(1.0f, 0.9f);
  const Walker walker = StandingWalker({1.5f, 0.0f}, scale);
  const Frame f = Animate(RigFor(flat), flat, {walker}, 0.0f, 0.0f);
  const std::uint32_t leg_l = ChainOf("leg_l"), leg_r = ChainOf("leg_r");
  const glm::vec3 target = f.targets[leg_l].position_ws;
  const float depth = 1.5f;
  const Terrain t = WithBox(flat, target.x, target.z, 0.3f, 0.06f, -depth);
  const Rig rig = RigFor(t);
  const Solved s = Solve(rig, t, f);
  const HumanoidStatus& status = s.statuses[0];
  const glm::vec3 hip = PoseOf(s, 0, JointId("thigh_l")).position_ws;
  const glm::vec3 ankle = PoseOf(s, 0, JointId("foot_l")).position_ws;
  const float reach = (glm::length(base.joints[JointId("calf_l")].offset_ls) +
                       glm::length(base.joints[JointId("foot_l")].offset_ls)) * scale;
  const glm::vec3 grounded = target + glm::vec3(0.0f, status.state.foot_offset[leg_l], 0.0f);
  const float off_line = std::acos(std::clamp(
      glm::dot(glm::normalize(ankle - hip), glm::normalize(grounded - hip)), -1.0f, 1.0f));
  std::printf(
      "step down %.1f m at scale %.2f: foot offset %.6f m, pelvis offset %.6f m, hip-ankle %.6f "
      "of reach %.6f m, %.3f deg off the target line, leg flags %u\n",
      static_cast<double>(depth), static_cast<double>(scale),
      static_cast<double>(status.state.foot_offset[leg_l]),
      static_cast<double>(status.state.pelvis_offset),
      static_cast<double>(glm::length(ankle - hip)), static_cast<double>(reach),
      static_cast<double>(off_line / kDegree), s.chains[leg_l].flags);
  CHECK(status.state.foot_offset[leg_l] == Approx(-depth).margin(1e-4));
  CHECK(status.state.pelvis_offset == -(base.info.max_pelvis_drop * scale));
  CHECK(PoseOf(s, 0, 0).position_ws.y == f.humanoids[0].root_position_ws.y + status.state.pelvis_offset);
  // SoftenReach pulls the target in to just short of the reach: flagged, solved toward it.
  CHECK((status.flags & CROWDIK_HUMANOID_FOOT_UNREACHED) != 0);
  const float start = rig.info.soft_reach * reach, w = reach - start;
  const float soft = reach - w * w / (w + (glm::length(grounded - hip) - start));
  INFO("softened hip-target distance " << soft << " m");
  CHECK((s.chains[leg_l].flags & CROWDIK_STATUS_UNREACHABLE) == 0);
  // The stretched leg keeps its bones (the knee hinge's 3 degree minimum bends it slightly).
  const float shin = glm::length(ankle - PoseOf(s, 0, JointId("calf_l")).position_ws);
  const float rest_shin = glm::length(base.joints[JointId("foot_l")].offset_ls) * scale;
  INFO("shin " << shin << " m, rest " << rest_shin << " m");
  CHECK(shin == Approx(rest_shin).epsilon(1e-4));
  // Nearly straight, toward the softened target: FABRIK closes in slowly on a leg this
  // straight, within 0.5 % of its reach in the 32 iterations.
  CHECK(glm::length(ankle - hip) >= reach * 0.995f);
  CHECK(glm::length(ankle - hip) <= soft + rig.chains[leg_l].tolerance * scale);
  CHECK(off_line < 2.0f * kDegree);
  CHECK((s.chains[leg_r].flags & CROWDIK_STATUS_UNREACHABLE) == 0);
  CHECK((s.chains[leg_r].flags & CROWDIK_STATUS_REACHED) != 0);
}

TEST_CASE("A humanoid off the terrain's edge is flagged, finite, on the edge height",
          "[humanoid][grounding]") {
  const Terrain t = SlopeTerrain(2.0f, 2.0f, 0.05f, 0.5f, 8.0f);
  const Rig rig = RigFor(t);
  const std::vector<Walker> walkers{StandingWalker({1.0f, 0.0f}), StandingWalker({2.6f, 0.0f}),
                                    StandingWalker({40.0f, -30.0f}), StandingWalker({1.0f, 1.05f})};
  const Frame f = Animate(rig, t, walkers, 0.0f, 0.0f);
  const Solved s = Solve(rig, t, f);
  CHECK((s.statuses[0].flags & CROWDIK_HUMANOID_OFF_TERRAIN) == 0);
  for (std::size_t h = 1; h < walkers.size(); ++h) {
    INFO("walker " << h);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_OFF_TERRAIN) != 0);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_INVALID) == 0);
  }
  for (std::size_t h = 0; h < walkers.size(); ++h)
    for (std::uint32_t leg = 0; leg < 2; ++leg) {
      INFO("walker " << h << " leg " << leg);
      // Both feet planted at time 0: on the (edge-extended) ground.
      CHECK(SoleClearance(rig, t, s, h, leg, 1.0f) == Approx(0.0).margin(1e-3));
    }
  for (const JointPose& p : s.poses) {
    CHECK(Finite(p.position_ws));
    CHECK(Finite(p.rotation_ws));
  }
  for (const HumanoidStatus& st : s.statuses) {
    CHECK(std::isfinite(st.state.pelvis_offset));
    for (float o : st.state.foot_offset) CHECK(std::isfinite(o));
  }
}

TEST_CASE("A heightfield of one cell grounds feet on its plane", "[humanoid][grounding]") {
  Terrain t;
  t.origin_ws = glm::vec3(-2.0f, 0.3f, -2.0f);
  t.cell = 6.0f;
  t.heights = {0.0f, 0.6f, 0.0f, 0.6f};  // a 0.1 slope along x
  const Rig rig = RigFor(t);
  const Frame f = Animate(rig, t, {StandingWalker({1.0f, 0.0f})}, 0.0f, 0.0f);
  const Solved s = Solve(rig, t, f);
  CHECK(s.statuses[0].flags == 0);
  const double a = std::atan(0.1);
  const glm::vec3 normal(static_cast<float>(-std::sin(a)), static_cast<float>(std::cos(a)), 0.0f);
  for (std::uint32_t leg = 0; leg < 2; ++leg) {
    const float clearance = SoleClearance(rig, t, s, 0, leg, 1.0f);
    const RigChain& chain = rig.chains[leg];
    const glm::vec3 sole_up = PoseOf(s, 0, chain.joint[chain.effector]).rotation_ws * glm::vec3(0, 1, 0);
    const float tilt = std::acos(std::clamp(glm::dot(sole_up, normal), -1.0f, 1.0f)) / kDegree;
    std::printf("one-cell terrain, leg %u: sole clearance %.6f m, sole normal %.4f deg off the ground's\n",
                leg, static_cast<double>(clearance), static_cast<double>(tilt));
    CHECK(clearance == Approx(0.0).margin(1e-3));
    CHECK(tilt < 0.5f);
    CHECK((s.chains[leg].flags & CROWDIK_STATUS_REACHED) != 0);
  }
}

TEST_CASE("An invalid humanoid is flagged and leaves its neighbours bit for bit",
          "[humanoid][invalid]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = RigFor(t);
  CrowdDesc desc;
  desc.count = 7;
  desc.seed = 4242;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  Frame f = Animate(rig, t, walkers, 1.3f, 1.0f / 60.0f);
  for (std::size_t h = 0; h < walkers.size(); ++h)
    f.states[h] = {-0.01f * static_cast<float>(h), {0.02f, -0.01f, 0.0f, 0.0f}};
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  const std::size_t bad = 3;
  const std::string kind = GENERATE(as<std::string>{}, "NaN root", "non-unit local", "scale 0",
                                    "NaN target", "NaN state", "tilt off the unit disc",
                                    "negative dt", "NaN floor");
  Frame corrupt = f;
  if (kind == "NaN root") corrupt.humanoids[bad].root_position_ws.y = kNaN;
  if (kind == "non-unit local") corrupt.locals[bad * joints + JointId("calf_r")] = glm::quat(1.2f, 0, 0, 0);
  if (kind == "scale 0") corrupt.humanoids[bad].scale = 0.0f;
  if (kind == "NaN target") corrupt.targets[bad * chains + ChainOf("arm_r")].position_ws.z = kNaN;
  if (kind == "NaN state") corrupt.states[bad].foot_offset[1] = kNaN;
  if (kind == "tilt off the unit disc") corrupt.states[bad].foot_tilt_x[0] = corrupt.states[bad].foot_tilt_z[0] = 0.75f;
  if (kind == "negative dt") corrupt.humanoids[bad].dt = -0.01f;
  if (kind == "NaN floor") corrupt.humanoids[bad].floor_y[ChainOf("leg_r")] = kNaN;
  INFO(kind);
  const Solved s = Solve(rig, t, corrupt);
  CHECK(s.statuses[bad].flags == CROWDIK_HUMANOID_INVALID);
  CHECK(SameBits(s.statuses[bad].state, corrupt.states[bad]));
  for (std::size_t c = 0; c < chains; ++c) CHECK(s.chains[bad * chains + c].flags == CROWDIK_STATUS_INVALID);
  for (std::size_t j = 0; j < joints; ++j) {
    CHECK(s.poses[bad * joints + j].position_ws == glm::vec3(0.0f));
    CHECK(s.poses[bad * joints + j].rotation_ws == glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  }
  // The batch without the invalid humanoid.
  Frame without = f;
  without.humanoids.erase(without.humanoids.begin() + static_cast<std::ptrdiff_t>(bad));
  without.states.erase(without.states.begin() + static_cast<std::ptrdiff_t>(bad));
  without.locals.erase(without.locals.begin() + static_cast<std::ptrdiff_t>(bad * joints),
                       without.locals.begin() + static_cast<std::ptrdiff_t>((bad + 1) * joints));
  without.targets.erase(without.targets.begin() + static_cast<std::ptrdiff_t>(bad * chains),
                        without.targets.begin() + static_cast<std::ptrdiff_t>((bad + 1) * chains));
  const Solved ref = Solve(rig, t, without, 3);
  std::size_t differing = 0;
  for (std::size_t h = 0, r = 0; h < walkers.size(); ++h) {
    if (h == bad) continue;
    differing += std::memcmp(&s.poses[h * joints], &ref.poses[r * joints], joints * sizeof(JointPose)) != 0;
    differing += std::memcmp(&s.chains[h * chains], &ref.chains[r * chains], chains * sizeof(ChainStatus)) != 0;
    differing += !SameBits(s.statuses[h], ref.statuses[r]);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_INVALID) == 0);
    ++r;
  }
  CHECK(differing == 0);
}

TEST_CASE("A walker the walk cannot animate becomes an invalid humanoid; the others are unchanged",
          "[humanoid][invalid]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = RigFor(t);
  CrowdDesc desc;
  desc.count = 5;
  desc.seed = 77;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  const Frame good = Animate(rig, t, walkers, 0.7f, 1.0f / 60.0f);
  const std::string kind = GENERATE(as<std::string>{}, "stride 0", "NaN heading", "scale -1",
                                    "negative speed", "infinite start", "stride 1e8",
                                    "scale 1e4", "speed 1e3", "step height 5", "start 1e7");
  std::vector<Walker> bad_walkers = walkers;
  Walker& bad = bad_walkers[2];
  if (kind == "stride 0") bad.stride = 0.0f;
  if (kind == "NaN heading") bad.heading = kNaN;
  if (kind == "scale -1") bad.scale = -1.0f;
  if (kind == "negative speed") bad.speed = -0.5f;
  if (kind == "infinite start") bad.start_xz.x = std::numeric_limits<float>::infinity();
  // Too large to animate: a 1e8 m stride would profile 40 GB of terrain samples per swing.
  if (kind == "stride 1e8") bad.stride = 1e8f;
  if (kind == "scale 1e4") bad.scale = 1e4f;
  if (kind == "speed 1e3") bad.speed = 1e3f;
  if (kind == "step height 5") bad.step_height = 5.0f;
  if (kind == "start 1e7") bad.start_xz.y = 1e7f;
  INFO(kind);
  const Frame f = Animate(rig, t, bad_walkers, 0.7f, 1.0f / 60.0f);
  const Solved s = Solve(rig, t, f);
  CHECK(s.statuses[2].flags == CROWDIK_HUMANOID_INVALID);
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  for (std::size_t h = 0; h < walkers.size(); ++h) {
    if (h == 2) continue;
    CHECK(SameBits(f.humanoids[h], good.humanoids[h]));
    CHECK(std::memcmp(&f.locals[h * joints], &good.locals[h * joints], joints * sizeof(glm::quat)) == 0);
    CHECK(std::memcmp(&f.targets[h * chains], &good.targets[h * chains], chains * sizeof(HumanoidTarget)) == 0);
    CHECK((s.statuses[h].flags & CROWDIK_HUMANOID_INVALID) == 0);
  }
}

TEST_CASE("Ground weight 0 leaves the pelvis where the animation has it", "[humanoid][grounding]") {
  const Terrain animated_on = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Terrain lower = PlaneTerrain(4.0f, 2.0f, 0.05f, -0.1f);
  const Rig rig = RigFor(lower);
  Frame f = Animate(RigFor(animated_on), animated_on, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  const Solved weighted = Solve(rig, lower, f);
  f.humanoids[0].ground_weight = 0.0f;
  const Solved unweighted = Solve(rig, lower, f);
  std::printf("ground 0.1 m below the animation: pelvis offset %.6f m at weight 1, %.6f m at weight 0\n",
              static_cast<double>(weighted.statuses[0].state.pelvis_offset),
              static_cast<double>(unweighted.statuses[0].state.pelvis_offset));
  CHECK(weighted.statuses[0].state.pelvis_offset == Approx(-0.1).margin(1e-4));
  CHECK(unweighted.statuses[0].state.pelvis_offset == 0.0f);
  CHECK(PoseOf(unweighted, 0, 0).position_ws.y == f.humanoids[0].root_position_ws.y);
  // The feet are still grounded (offsets as with weight 1).
  for (std::uint32_t leg = 0; leg < 2; ++leg)
    CHECK(unweighted.statuses[0].state.foot_offset[leg] == weighted.statuses[0].state.foot_offset[leg]);
}

TEST_CASE("Foot and pelvis offsets change at most max_offset_speed * scale * dt per frame; a held planted foot is flagged",
          "[humanoid][grounding]") {
  const Terrain animated_on = PlaneTerrain(6.0f, 2.0f, 0.05f);
  const Terrain lower = PlaneTerrain(6.0f, 2.0f, 0.05f, -0.12f);
  const Rig rig = RigFor(lower);
  const float scale = GENERATE(1.0f, 0.85f);
  const float dt = 1.0f / 60.0f;
  const float step = rig.info.max_offset_speed * scale * dt;
  const Rig animation_rig = RigFor(animated_on);
  std::vector<GroundState> states(1, GroundState{});
  int limited_frames = 0;
  float worst_excess = -1.0f;
  for (int frame = 0; frame < 12; ++frame) {
    Frame f = Animate(animation_rig, animated_on, {StandingWalker({1.5f, 0.0f}, scale)},
                      static_cast<float>(frame) * dt, dt);
    f.states = states;
    const Solved s = Solve(rig, lower, f);
    const GroundState& in = states[0];
    const GroundState& out = s.statuses[0].state;
    // What the offsets would be without the limit: dt = 0 on the same input.
    Frame unlimited = f;
    unlimited.humanoids[0].dt = 0.0f;
    const GroundState free = Solve(rig, lower, unlimited).statuses[0].state;
    const auto check = [&](float o_in, float o_out, float o_free) {
      const float change = std::abs(o_out - o_in);
      worst_excess = std::max(worst_excess, change - step);
      CHECK(change <= step * 1.0001f);
      if (std::abs(o_free - o_in) > step) {
        ++limited_frames;
        CHECK(change == Approx(step).epsilon(1e-4));  // the limit is active: a full step
      } else {
        CHECK(o_out == o_free);
      }
    };
    // The standing walker's feet are planted: they follow the ground 0.12 m down at the limit
    // too (docs/ALGORITHM.md GroundFeet), flagged FOOT_OFF_GROUND until they are there; the
    // pelvis follows at the limit.
    bool held = false;
    for (std::uint32_t leg = 0; leg < 2; ++leg) {
      check(in.foot_offset[leg], out.foot_offset[leg], free.foot_offset[leg]);
      held = held || out.foot_offset[leg] != free.foot_offset[leg];
    }
    CHECK(((s.statuses[0].flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0) == held);
    check(in.pelvis_offset, out.pelvis_offset, free.pelvis_offset);
    states[0] = out;
  }
  std::printf("speed limit at scale %.2f: step %.6f m/frame, %d limited offsets, largest change beyond the step %.3g m\n",
              static_cast<double>(scale), static_cast<double>(step), limited_frames,
              static_cast<double>(worst_excess));
  CHECK(limited_frames >= 12);  // 0.12 m at <= 0.025 m a frame: 4+ frames of each offset
  CHECK(states[0].pelvis_offset == Approx(-0.12).margin(1e-4));
  for (std::uint32_t leg = 0; leg < 2; ++leg) CHECK(states[0].foot_offset[leg] == Approx(-0.12).margin(1e-4));
}

TEST_CASE("A sole turns to new ground at most max_tilt_speed * dt per frame; a held planted foot is flagged",
          "[humanoid][grounding]") {
  // Standing on level ground (tilt 0), then on a 20 degree slope through the same point: the
  // wanted tilt jumps by sin 20 degrees, 3.4 steps of the limit at 60 fps.
  constexpr float kSlope = 20.0f;
  const float height = 1.5f * std::tan(kSlope * kDegree);
  const Terrain level = PlaneTerrain(4.0f, 2.0f, 0.01f, height);
  const Terrain slope = SlopeTerrain(4.0f, 2.0f, 0.01f, 0.0f, kSlope);
  const Rig rig = RigFor(slope);
  const float dt = 1.0f / 60.0f;
  const float step = rig.info.max_tilt_speed * dt;
  const Walker walker = StandingWalker({1.5f, 0.0f});
  std::vector<GroundState> states = {Solve(RigFor(level), level, Animate(RigFor(level), level, {walker}, 0.0f, 0.0f))
                                         .statuses[0].state};
  int limited = 0;
  Solved last;
  for (int frame = 1; frame <= 12; ++frame) {
    Frame f = Animate(RigFor(level), level, {walker}, 0.0f, dt);
    f.states = states;
    const Solved s = Solve(rig, slope, f);
    Frame unlimited = f;
    unlimited.humanoids[0].dt = 0.0f;
    const GroundState free = Solve(rig, slope, unlimited).statuses[0].state;
    const GroundState& in = states[0];
    const GroundState& out = s.statuses[0].state;
    bool held = false;
    for (std::uint32_t leg = 0; leg < 2; ++leg) {
      const float moved = std::hypot(out.foot_tilt_x[leg] - in.foot_tilt_x[leg], out.foot_tilt_z[leg] - in.foot_tilt_z[leg]);
      const float wanted = std::hypot(free.foot_tilt_x[leg] - in.foot_tilt_x[leg], free.foot_tilt_z[leg] - in.foot_tilt_z[leg]);
      INFO("frame " << frame << " leg " << leg << ": tilt moved " << moved << ", wanted " << wanted << ", step " << step);
      CHECK(moved <= step * 1.0001f);
      if (wanted > step) {
        ++limited;
        held = true;
        CHECK(moved == Approx(step).epsilon(1e-4));
      } else {
        CHECK(out.foot_tilt_x[leg] == free.foot_tilt_x[leg]);
        CHECK(out.foot_tilt_z[leg] == free.foot_tilt_z[leg]);
      }
    }
    // The feet stand a quarter stride ahead of and behind the root, where the slope is 11 cm
    // above and below the level ground: their offsets are held by max_offset_speed too.
    bool offset_held = false;
    for (std::uint32_t leg = 0; leg < 2; ++leg) offset_held = offset_held || out.foot_offset[leg] != free.foot_offset[leg];
    CHECK(((s.statuses[0].flags & CROWDIK_HUMANOID_FOOT_OFF_GROUND) != 0) == (held || offset_held));
    states[0] = out;
    last = s;
  }
  std::printf("tilt limit: step %.4f a frame, %d limited foot-frames\n", static_cast<double>(step), limited);
  CHECK(limited == 2 * 3);  // sin 20 deg = 0.342: three full steps, then there
  const glm::vec3 n = TerrainNormal(rig.info, slope.heights, 1.5f, 0.0f);
  // Both there: soles on the slope, nothing held.
  CHECK(last.statuses[0].flags == 0u);
  for (std::uint32_t leg = 0; leg < 2; ++leg) {
    CHECK(states[0].foot_tilt_x[leg] == Approx(n.x).margin(1e-5));
    CHECK(states[0].foot_tilt_z[leg] == Approx(n.z).margin(1e-5));
    CHECK(SoleClearance(rig, slope, last, 0, leg, 1.0f) == Approx(0.0).margin(1e-3));
  }
}

TEST_CASE("Arms with target weight 0 keep the animation's forward kinematics",
          "[humanoid][arms]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = RigFor(t);
  CrowdDesc desc;
  desc.count = 16;
  desc.seed = 77;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  const std::size_t joints = rig.joints.size(), chains = rig.chains.size();
  float worst_position = 0.0f, worst_rotation = 0.0f;
  for (float time : {0.0f, 0.7f, 2.9f}) {
    const Frame f = Animate(rig, t, walkers, time, 0.0f);
    const Solved s = Solve(rig, t, f);
    for (std::size_t h = 0; h < walkers.size(); ++h) {
      for (std::uint32_t c = 0; c < chains; ++c) {
        if (rig.chains[c].role != CROWDIK_ROLE_ARM) continue;
        REQUIRE(f.targets[h * chains + c].weight == 0.0f);
        CHECK(s.chains[h * chains + c].flags == 0u);
        CHECK(s.chains[h * chains + c].iterations == 0u);
      }
      // Every joint hanging from the sub-base outside the spine: the arms and clavicles.
      for (std::uint32_t j = 1; j < joints; ++j) {
        const RigJoint& joint = rig.joints[j];
        const bool arm = joint.chain != CROWDIK_NO_CHAIN && rig.chains[joint.chain].role == CROWDIK_ROLE_ARM;
        if (!arm && j != JointId("clavicle_l") && j != JointId("clavicle_r")) continue;
        const JointPose& parent = s.poses[h * joints + joint.parent];
        const JointPose& pose = s.poses[h * joints + j];
        const glm::quat q = parent.rotation_ws * f.locals[h * joints + j];
        const glm::vec3 p = parent.position_ws + parent.rotation_ws * (joint.offset_ls * f.humanoids[h].scale);
        worst_position = std::max(worst_position, glm::length(pose.position_ws - p));
        worst_rotation = std::max(worst_rotation, QuatDifference(pose.rotation_ws, q));
      }
    }
  }
  std::printf("unweighted arms vs forward kinematics: largest position difference %.3g m, rotation %.3g\n",
              static_cast<double>(worst_position), static_cast<double>(worst_rotation));
  CHECK(worst_position <= 1e-5f);
  CHECK(worst_rotation <= 1e-5f);
}

TEST_CASE("An arm target beyond reach pulls the chest toward it, more with more weight",
          "[humanoid][arms]") {
  const Terrain t = PlaneTerrain(4.0f, 2.0f, 0.05f);
  const Rig& base = DefaultHumanoidRig();
  const std::uint32_t arm_l = ChainOf("arm_l"), chest = JointId("chest"), hand = JointId("hand_l");
  const Frame rest = Animate(RigFor(t), t, {StandingWalker({1.5f, 0.0f})}, 0.0f, 0.0f);
  const Solved unpulled = Solve(RigFor(t), t, rest);
  const glm::vec3 chest0 = PoseOf(unpulled, 0, chest).position_ws;
  // 1.2 m ahead of the left shoulder (+x forward, -z left for heading 0): out of the arm's reach.
  const glm::vec3 shoulder = PoseOf(unpulled, 0, JointId("upperarm_l")).position_ws;
  const glm::vec3 goal = shoulder + glm::vec3(1.2f, 0.0f, -0.1f);
  const glm::vec3 toward = glm::normalize(goal - chest0);
  struct Pull {
    float rig_weight, target_weight;
  };
  float previous_along = 0.0f;
  for (const Pull pull : {Pull{0.5f, 0.5f}, Pull{0.5f, 1.0f}, Pull{2.0f, 1.0f}}) {
    Rig rig = RigFor(t, base);
    rig.chains[arm_l].weight = pull.rig_weight;
    Frame f = rest;
    f.targets[arm_l].position_ws = goal;
    f.targets[arm_l].weight = pull.target_weight;
    const Solved s = Solve(rig, t, f);
    const glm::vec3 moved = PoseOf(s, 0, chest).position_ws - chest0;
    const float along = glm::dot(moved, toward);
    // The sub-base target asked for: the shortfall of the arm's reach times w / (1 + w).
    const float w = pull.rig_weight * pull.target_weight;
    const float arm_reach = glm::length(base.joints[JointId("lowerarm_l")].offset_ls) +
                            glm::length(base.joints[hand].offset_ls);
    const float shortfall = glm::length(goal - shoulder) - arm_reach;
    const float asked = shortfall * w / (1.0f + w);
    const float hand_gap = glm::length(PoseOf(s, 0, hand).position_ws - goal);
    const float hand_gap0 = glm::length(PoseOf(unpulled, 0, hand).position_ws - goal);
    std::printf(
        "arm pull weight %.2f: chest moved %.4f m toward the target (%.4f m sideways), asked "
        "%.4f m; hand %.4f m from the target (%.4f m unpulled), arm flags %u\n",
        static_cast<double>(w), static_cast<double>(along),
        static_cast<double>(glm::length(moved - toward * along)), static_cast<double>(asked),
        static_cast<double>(hand_gap), static_cast<double>(hand_gap0), s.chains[arm_l].flags);
    CHECK(along > 0.01f);
    CHECK(along > previous_along + 0.005f);
    CHECK(glm::length(moved) <= asked + 0.01f);
    CHECK(hand_gap < hand_gap0 - along * 0.5f);
    CHECK((s.chains[arm_l].flags & CROWDIK_STATUS_UNREACHABLE) != 0);
    previous_along = along;
  }
}

TEST_CASE("Every bone keeps its rest length times the scale", "[humanoid][bones]") {
  const Terrain t = CourseTerrain(0.02f);
  const Rig rig = RigFor(t);
  CrowdDesc desc;
  desc.count = 48;
  desc.seed = 5;
  const std::vector<Walker> walkers = MakeCrowd(desc);
  const std::size_t joints = rig.joints.size();
  double worst = 0.0, sum = 0.0;
  std::size_t count = 0;
  for (float time : {0.0f, 1.1f, 2.35f, 4.0f, 6.5f}) {
    const Frame f = Animate(rig, t, walkers, time, 0.0f);
    const Solved s = Solve(rig, t, f, 2);
    for (std::size_t h = 0; h < walkers.size(); ++h)
      for (std::size_t j = 1; j < joints; ++j) {
        const double rest = glm::length(rig.joints[j].offset_ls) * f.humanoids[h].scale;
        const double got = glm::length(s.poses[h * joints + j].position_ws -
                                       s.poses[h * joints + rig.joints[j].parent].position_ws);
        const double e = std::abs(got - rest) / rest;
        worst = std::max(worst, e);
        sum += e;
        ++count;
      }
  }
  std::printf("bone lengths over %zu bones: largest relative error %.3g, mean %.3g\n", count, worst,
              sum / static_cast<double>(count));
  CHECK(worst <= 1e-4);
}
